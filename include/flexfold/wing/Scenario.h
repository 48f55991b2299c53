#pragma once
/** @file
 * Folding-wing model files and scenario files (TOML), and the scenario run:
 * a Simbody System with a FoldingWing on Ground, gravity, loads, an
 * integrator driven by a TimeStepper, and reporters that record a time
 * series, track the energy balance, show progress and check the state.
 *
 * Ground frame of a scenario: Z up, X spanwise (outboard), Y forward. The
 * wing's root frame W sits at Ground's origin with x_W = X, y_W = −Y (the
 * chord runs aft from the leading edge) and z_W = −Z, i.e. X_GW = rotation
 * by π about X. With this placement a positive hinge angle folds the tip
 * UP (towards +Z), as for the right wing of an aircraft.
 *
 * Formats: docs/file-formats.md ("Folding-wing model files", "Scenario
 * files"); the model, the actuation and the outputs: docs/folding-wing.md.
 * Every problem in a file is a std::invalid_argument naming the file, line,
 * table, key, value and what is allowed (internal/TomlRead.h). Angles are in
 * degrees in files, radians in the structs.
 *
 * Run outputs (ScenarioRun::run, all written atomically: temporary name, then
 * rename): OUT/timeseries.csv and OUT/summary.json. A run that fails
 * (integrator failure, constraints that cannot be satisfied, a non-finite
 * state, energy growing without bound, an interrupt) writes what it has,
 * marked: the CSV's first line is `# partial: <reason> at t = <t> s` and the
 * summary has "complete": false and "failure": <reason>. No row holds a
 * non-finite value (docs/robustness.md).
 */
#include "flexfold/io/ModelFile.h"
#include "flexfold/wing/FoldingWing.h"

#include "SimTKsimbody.h"

#include <csignal>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** A folding-wing model file: the rigid inner panel(s) and the flexible
 * outer plate model. */
struct FoldingWingFileSpec {
    std::string description;
    std::vector<RigidPanel> innerPanels;
    PlateModelSpec outerPlate;
    /** Builds the PlateModel (the Ritz solve) and returns the geometry. */
    FoldingWingGeometry makeGeometry() const;
};

/** Reads a folding-wing model file ([inner] panel, [outer.planform],
 * [outer.material], [outer.basis]); checks that the panels meet (root chord
 * of the outer plate = tip chord of the inner panel). */
FoldingWingFileSpec loadFoldingWingFile(const std::string& path);
FoldingWingFileSpec parseFoldingWingText(const std::string& text, const std::string& fileName);

/** A scalar signal of time, as written in files:
 *   none:     0;
 *   constant: amplitude, for start ≤ t ≤ end;
 *   sine:     amplitude · sin(2π f t + phase), for start ≤ t ≤ end;
 * 0 outside [start, end]. (The paper's τ2 = 0.04 sin(2π f t) for t ≤ 30 s.) */
struct TimeSignal {
    enum class Kind { None, Constant, Sine };
    Kind kind = Kind::None;
    double amplitude = 0;     ///< unit of the quantity (N m, N, …)
    double frequency_Hz = 0;  ///< sine only, ≥ 0
    double phase_rad = 0;     ///< sine only
    double start_s = 0;
    double end_s = std::numeric_limits<double>::infinity();
    double operator()(double t) const;
    bool isNone() const { return kind == Kind::None; }
    /** Empty TimeFunction for None. */
    TimeFunction toFunction() const;
};

struct ScenarioHinge {
    std::string name;          ///< "root", "fold"
    HingeActuation actuation;  ///< its `torque` is filled from `torque` below at build time
    TimeSignal torque;         ///< N m
};

struct ScenarioFrames {
    bool enabled = true;
    int width_px = 640, height_px = 480, antialiasing = 2;
    double fps = 20;                   ///< frames per simulated second (and video rate)
    std::string camera = "isometric";  ///< isometric, front, side, top, fold
    double colorRange_mm = 0;          ///< fixed colour range ±value; 0: per frame
    std::string colorMap = "coolwarm";
    bool timeCaption = true;
};

struct ScenarioSpec {
    std::string fileName;  ///< the scenario file (for messages)
    std::string description;
    std::string modelFile;  ///< resolved path of the folding-wing model file
    FoldingWingFileSpec wing;
    Fidelity fidelity = Fidelity::Nonlinear;
    int numModes = 6;
    double dampingRatio = 0;
    double duration_s = 1;
    double reportInterval_s = 0.01;
    std::string integrator = "rk-merson";  ///< rk-merson, rk3, rk-feldberg, cpodes, verlet
    double accuracy = 1e-6;
    double constraintTolerance = 0;  ///< 0: = accuracy
    double maxStep_s = 0;            ///< 0: unlimited
    /** The run stops ("energy growing without bound") when the energy the
     * integration created, E − E0 − W_act − W_load + D_damp, exceeds this
     * fraction of the energy scale (ScenarioResult::energyScale_J). Energy
     * lost (stops, integrator dissipation) never stops a run. 0: no check. */
    double maxEnergyGrowth = 0.5;
    /** The run stops ("constraint cannot be satisfied") when the plate's
     * foreshortening constraint error exceeds this many times the constraint
     * tolerance times the outer plate's span. 0: no check. */
    double maxConstraintErrorFactor = 1000;
    std::vector<ScenarioHinge> hinges;  ///< root first
    bool gravity = false;
    SimTK::Vec3 gravity_m_s2{0, 0, -9.81};  ///< in Ground
    /** Initial plate deflection: "rest" (η = 0) or "static" (η = K⁻¹Q of the
     * gravity load normal to the plate in its initial pose). */
    std::string initialDeflection = "rest";
    // Loads on the outer plate.
    bool hasModalLoad = false;
    int modalLoadMode = 0;  ///< 0-based (the file's `mode` is 1-based)
    TimeSignal modalLoad;   ///< generalized force on that Ritz mode
    bool hasPointLoad = false;
    SimTK::Vec2 pointLoadPoint_m{0, 0};
    SimTK::Vec3 pointLoadDirection{0, 0, 1};
    bool pointLoadInGround = false;
    TimeSignal pointLoad;  ///< N
    bool writeCsv = true;
    ScenarioFrames frames;
};

/** Reads a scenario file; the model file path is relative to the scenario
 * file's folder (or absolute). */
ScenarioSpec loadScenarioFile(const std::string& path);
/** The same from text; relative model paths resolve against baseDir. */
ScenarioSpec parseScenarioText(const std::string& text, const std::string& fileName,
                               const std::string& baseDir);

/** Wing root placement of scenarios (see the file comment). */
SimTK::Transform scenarioWingPlacement();

struct ScenarioResult {
    bool complete = false;
    std::string failure;   ///< why it stopped early ("" if complete)
    double endTime_s = 0;  ///< last recorded time
    double wallTime_s = 0;
    int steps = 0;  ///< integrator steps taken
    int rows = 0;   ///< CSV rows
    double maxAbsTipDeflection_m = 0, timeOfMaxTipDeflection_s = 0;
    double finalTipDeflection_m = 0;
    std::vector<double> finalAngles_deg;
    double initialEnergy_J = 0, finalEnergy_J = 0;
    double actuatorWork_J = 0;  ///< ∫ Σ τ θ̇ dt (hinge torques, servo, Motion)
    double loadWork_J = 0;      ///< ∫ power of the plate loads dt
    double dampingLoss_J = 0;   ///< ∫ Σ 2ζω η̇² dt
    /** E_final − E_0 − W_act − W_load + D_damp (0 up to the sampling
     * quadrature and integrator error; stops' losses are in here too). */
    double energyResidual_J = 0;
    double energyScale_J = 0;  ///< for the relative residual: max(|W|, D, max KE + strain)
    /** The summary as JSON text. */
    std::string toJson(const ScenarioSpec& spec) const;
};

struct ScenarioRunOptions {
    std::string outDir;                                     ///< "" writes no files
    std::ostream* progress = nullptr;                       ///< every ~5% of the simulated time
    const volatile std::sig_atomic_t* interrupt = nullptr;  ///< non-zero: stop (SIGINT)
};

/** A scenario's System, built at construction (not yet realised), so that a
 * caller can add reporters (frames) before run(). */
class ScenarioRun {
public:
    /** Builds the system. Throws std::invalid_argument (with the scenario file
     * name) if the wing cannot be built with these settings. */
    explicit ScenarioRun(const ScenarioSpec& spec);
    ~ScenarioRun();
    ScenarioRun(const ScenarioRun&) = delete;
    ScenarioRun& operator=(const ScenarioRun&) = delete;

    const ScenarioSpec& getSpec() const;
    SimTK::MultibodySystem& updSystem();
    const SimTK::MultibodySystem& getSystem() const;
    const SimTK::SimbodyMatterSubsystem& getMatter() const;
    const FoldingWing& getWing() const;

    /** The initial state (realises the topology on first use; call after
     * adding reporters). */
    const SimTK::State& getInitialState();

    /** Runs from t = 0 to the duration. Never throws for a failure during
     * the integration: the result says complete = false and why, and the
     * files are written marked as partial. */
    ScenarioResult run(const ScenarioRunOptions& options);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace flexfold

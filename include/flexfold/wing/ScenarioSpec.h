#pragma once
/** @file
 * A scenario: one folding wing on Ground with its actuation, gravity, loads,
 * supports and springs at outer-plate points, integrator and outputs, as read from a scenario file
 * (TOML). Format: docs/file-formats.md ("Scenario files"); every problem in a file is a
 * std::invalid_argument naming the file, line, table, key, value and what
 * is allowed. Angles are in degrees in files, radians in the structs.
 *
 * Ground frame of a scenario: Z up, X spanwise (outboard), Y forward. The
 * wing's root frame W sits at Ground's origin with x_W = X, y_W = −Y (the
 * chord runs aft from the leading edge) and z_W = −Z, i.e. X_GW = rotation
 * by π about X. With this placement a positive hinge angle folds the tip
 * UP (towards +Z), as for the right wing of an aircraft.
 */
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/wing/TimeSignal.h"
#include "flexfold/wing/WingFile.h"

#include "SimTKsimbody.h"

#include <string>
#include <vector>

namespace flexfold {

struct ScenarioHinge {
    std::string name;          ///< "root", "fold"
    HingeActuation actuation;  ///< its `torque` is filled from `torque` below at build time
    TimeSignal torque;         ///< N m
};

struct ScenarioFrames {
    bool enabled = true;
    int width_px = 640, height_px = 480, antialiasing = 2;
    double fps = 20;  ///< frames per simulated second (and video rate)
    /** fold, isometric, front, side, top, on-plate, follow-plate
     * (see docs/file-formats.md and flexfold/render/PlateCameras.h) */
    std::string camera = "fold";
    /** how the automatic view carries between frames: frozen, growing, every-frame */
    std::string automaticView = "frozen";
    double colorRange_mm = 0;  ///< fixed colour range ±value; 0: per frame
    std::string colorMap = "coolwarm";
    bool timeCaption = true;
    /** drawn deformation = k × the true one (shown in the caption); > 0 */
    double deformationScale = 1;
};

/** A body of a scenario a support or spring attaches to: Ground (the
 * scenario's Ground frame, Z up) or the rigid inner panel (its panel frame
 * P_0, plate convention: origin at its root leading edge, x spanwise, y
 * along the chord, z normal; FoldingWing.h). */
enum class ScenarioBody { Ground, Inner };

/** A support of an outer-plate point ([[supports]]; PlatePointSupport). */
struct ScenarioSupport {
    double x_m = 0, y_m = 0;  ///< plate point in F [m], inside, x > 0
    bool ball = false;        ///< ball (3 eq.) or point-in-plane (1 eq.)
    ScenarioBody on = ScenarioBody::Ground;
    SimTK::Vec3 station_m{0, 0, 0};  ///< ball: station on the body [m]
    SimTK::Vec3 normal{0, 0, 1};     ///< point-in-plane: plane normal in the body (unit)
    double height_m = 0;             ///< point-in-plane: n·p = height [m]
};

/** A linear spring-damper from an outer-plate point to a body station
 * ([[springs]]; FlexiblePlate::addPointSpring). */
struct ScenarioSpring {
    double x_m = 0, y_m = 0;  ///< plate point in F [m]
    ScenarioBody to = ScenarioBody::Ground;
    SimTK::Vec3 station_m{0, 0, 0};  ///< on the body [m]
    double stiffness_N_m = 0, restLength_m = 0, damping_N_s_m = 0;
};

const char* toString(ScenarioBody b);  ///< "ground", "inner"

/** The scenario runner's default integration (ScenarioSpec::integration). */
IntegrationOptions defaultScenarioIntegration();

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
    /** The [integrator] table: method, accuracy, constraint tolerance,
     * largest step, spectral radius, interpolated reports (SystemStepper.h).
     * Default: auto (RK-Merson or generalized-alpha by measured cost,
     * SystemStepper.h), ρ∞ = 0.8, accuracy 1e-6, steps ended at
     * the report times (every CSV row a state the method computed, already
     * realized, so a sample costs no realization): the cheapest choice that
     * keeps the tip and hinge histories of the shipped scenarios within
     * 0.1 % of a converged run (docs/integration.md). */
    IntegrationOptions integration = defaultScenarioIntegration();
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
    std::vector<ScenarioSupport> supports;
    std::vector<ScenarioSpring> springs;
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

}  // namespace flexfold

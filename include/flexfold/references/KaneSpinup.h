#pragma once
/** @file
 * The Kane-Ryan-Banerjee spin-up benchmark (J. Guidance 10(2), 1987,
 * 139-151): a beam spun up about an axis normal to its bending plane, the
 * classic test of geometric stiffening. runSpinup runs it with a
 * FlexiblePlate; the direct model and the rigid-segment chain run the same
 * options (DirectModel.h, RigidSegmentPlate.h). Results: docs/spin-studies.md.
 *
 * Hub angle θ(t) = (Ωs/Ts)[t²/2 + (Ts/2π)²(cos(2πt/Ts) − 1)] for t ≤ Ts and
 * Ωs (t − Ts/2) after, prescribed exactly (position, rate, acceleration)
 * by a Motion::Custom. The tip deflection is w at the tip's mid-chord, in
 * the rotating frame, normal to the undeformed plate; the hub turns the
 * plate towards its +z side, so a lagging tip has w < 0 (Kane's sign).
 *
 * Integration: the Simbody models (FlexiblePlate here, the segment chain)
 * step with a SystemStepper of SpinupOptions::integration; the direct model
 * has its own integrator, at SpinupOptions::accuracy.
 *
 * Every option is checked; a bad one throws std::invalid_argument naming
 * the value and the allowed range. Units: SI (rad, rad/s, s, m).
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/util/Gnuplot.h"
#include "flexfold/util/RunControl.h"

#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** The Kane-Ryan-Banerjee beam as a plate with Poisson's ratio 0 and one
 * (constant) chordwise function, so that it bends exactly as an
 * Euler-Bernoulli beam: E = 12 EI/(c h³), ρ = m/(c h). With the defaults
 * (c = 0.1 m, h = 0.01 m): E = 1.68e12 Pa, ρ = 1200 kg/m³. */
struct KaneBeam {
    double length_m = 10;
    double bendingStiffness_N_m2 = 1.4e4;  ///< EI
    double massPerLength_kg_m = 1.2;       ///< m
    double chord_m = 0.1;
    double thickness_m = 0.01;
    int spanwiseFunctions = 12;  ///< polynomial basis size, 3..32
    /** Throws std::invalid_argument for non-positive values. */
    std::shared_ptr<const PlateModel> makePlateModel() const;
};

/** The smooth spin-up schedule θ(t) (see the file comment). */
struct SpinupProfile {
    double finalRate_rad_s = 6;           ///< Ωs
    double spinupTime_s = 15;             ///< Ts
    double angle(double t) const;         ///< θ [rad]
    double rate(double t) const;          ///< θ̇ [rad/s]
    double acceleration(double t) const;  ///< θ̈ [rad/s²]
};

struct SpinupOptions {
    KaneBeam beam;
    SpinupProfile profile;
    Fidelity fidelity = Fidelity::Nonlinear;  ///< linear or nonlinear
    int numModes = 4;                         ///< 1..basis (≥ 3 nonlinear)
    double duration_s = 20;                   ///< (0, 1e4]
    /** Time integration of the Simbody models: runSpinup (FlexiblePlate) and
     * runRigidSegmentSpinup (the segment chain), through a SystemStepper;
     * accuracy in (0, 0.1]. */
    IntegrationOptions integration = IntegrationOptions::forMethod("rk-merson");
    /** Accuracy of the direct model's own integrator (runDirectSpinup:
     * DormandPrince45, relative and absolute tolerance), (0, 0.1]; the
     * Simbody models ignore it. */
    double accuracy = 1e-6;
    double reportInterval_s = 0.01;  ///< (0, duration]
    /** Progress every 5% of the duration (task "spinup", simulated seconds);
     * a stop request ends the run at the next report, with interrupted =
     * true in the result. */
    RunControl control;
    /** Throws std::invalid_argument naming the bad value and its range. */
    void validate() const;
};

struct SpinupSample {
    double t_s = 0;
    double tipDeflection_m = 0;
    double hubAngle_rad = 0;
    double hubRate_rad_s = 0;
};

struct SpinupResult {
    std::vector<SpinupSample> history;  ///< every report, t = 0 first
    double minTipDeflection_m = 0, timeOfMin_s = 0;
    double maxTipDeflection_m = 0, timeOfMax_s = 0;
    /** The tip deflection at the end of the spin-up (t = Ts), if reached. */
    double tipDeflectionAtSpinupEnd_m = 0;
    /** The run stopped early: |tip| exceeded the beam length, the state
     * turned non-finite, or the integrator failed. The divergence is a
     * result of the study, not an error. */
    bool diverged = false;
    /** The run was stopped by a stop request (options.control) at endTime_s. */
    bool interrupted = false;
    double endTime_s = 0;             ///< last time reached
    std::string stopReason;           ///< empty when the run completed
    int numSteps = 0;                 ///< integrator steps taken
    double firstFrequency_rad_s = 0;  ///< ω1 of the beam model
};

/** Runs the spin-up with FlexiblePlate (options.integration, stepping to
 * each report). */
SpinupResult runSpinup(const SpinupOptions& options);

/** CSV: t_s, tip_deflection_m, hub_angle_rad, hub_rate_rad_s; a diverged
 * run holds every sample up to the stop; an interrupted one also, after a
 * first line `# partial: <stopReason>`. Written atomically. */
void writeSpinupCsv(const SpinupResult& result, const std::string& path);

/** Tip deflection against time from the CSV at csvPath, with gnuplot. */
PlotOutcome plotSpinup(const SpinupResult& result, const std::string& csvPath,
                       const std::string& pngPath, const std::string& title);

}  // namespace flexfold

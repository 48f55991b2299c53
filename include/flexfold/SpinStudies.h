#pragma once
/** @file
 * Spin studies of a FlexiblePlate on a prescribed hub rotation: the Campbell
 * diagram (natural frequencies about a steady spin) and the Kane-Ryan-
 * Banerjee spin-up benchmark (geometric stiffening of a beam spun up about
 * an axis normal to its bending plane). These are physics drivers: they
 * build the Simbody system, run it and return plain results; file output
 * (CSV, gnuplot plots) is written atomically (temporary name, then rename).
 * The `flexfold campbell` and `flexfold spinup` subcommands are thin layers
 * over them. Derivations and results: docs/spin-studies.md.
 *
 * Hub: a Pin at F's origin (the root leading edge, hub radius 0) whose axis
 * is either F's hinge line (y) or the plate normal (z).
 *
 * Campbell: Ω held constant by a Motion::Steady; the equations are
 * linearised about that steady motion (flexfold::linearize) at each Ω and
 * the frequencies are those seen in the rotating frame. A narrow plate gives
 *   ω1² = ω0² + κ Ω²,  κ = 1.193 (normal, Southwell), 0.193 (hinge line,
 *   nonlinear), −1 (hinge line, linear: the linear model loses its
 *   stiffness and diverges for Ω > ω0; the root is then real and reported as
 *   a growth rate with frequency 0).
 *
 * Spin-up (Kane, Ryan & Banerjee, J. Guidance 10(2), 1987, 139-151): hub
 * angle θ(t) = (Ωs/Ts)[t²/2 + (Ts/2π)²(cos(2πt/Ts) − 1)] for t ≤ Ts and
 * Ωs (t − Ts/2) after, prescribed exactly (position, rate, acceleration)
 * by a Motion::Custom. The tip deflection is w at the tip's mid-chord, in
 * the rotating frame, normal to the undeformed plate; the hub turns the
 * plate towards its +z side, so a lagging tip has w < 0 (Kane's sign).
 *
 * Every option is checked; a bad one throws std::invalid_argument naming
 * the value and the allowed range. Units: SI (rad, rad/s, s, m).
 */
#include "flexfold/FlexiblePlate.h"
#include "flexfold/PlateModel.h"
#include "flexfold/SpinAxis.h"

#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** "hinge" or "normal" (throws std::invalid_argument otherwise). */
SpinAxis spinAxisFromString(const std::string& name);
const char* toString(SpinAxis axis);

/** The outcome of an attempt to draw a plot with gnuplot. */
struct PlotOutcome {
    bool written = false;  ///< the PNG exists
    std::string message;   ///< what was done, or why not (gnuplot missing, ...)
};

// ------------------------------------------------------------ Campbell ----

struct CampbellOptions {
    SpinAxis axis = SpinAxis::HingeLine;
    /** Flexible fidelities to compare (linear and/or nonlinear; not empty). */
    std::vector<Fidelity> fidelities = {Fidelity::Nonlinear};
    /** Largest spin rate as a multiple of the plate's ω0; in (0, 100]. */
    double maxSpinRatio = 3;
    /** Spin rates from 0 to the largest, evenly spaced; in [2, 10000]. */
    int numPoints = 31;
    /** Ritz modes retained: 1..basis size (at least 3 for nonlinear). */
    int numModes = 6;
    /** Called after each linearisation with (done, total); may be empty. */
    std::function<void(int done, int total)> progress;
    /** Non-zero (a signal arrived): stop before the next linearisation and
     * return the points done so far, marked incomplete. May be null. */
    const volatile std::sig_atomic_t* interrupt = nullptr;
    /** Throws std::invalid_argument naming the bad value and its range. */
    void validate() const;
};

struct CampbellCurve {
    Fidelity fidelity = Fidelity::Nonlinear;
    /** Per spin rate, the rotating-frame frequencies [Hz], ascending (0 for
     * a real, non-oscillating root). */
    std::vector<std::vector<double>> frequencies_Hz;
    /** Per spin rate, the real part of each root [1/s] (> 0: unstable). */
    std::vector<std::vector<double>> growthRate_1_s;
};

struct CampbellResult {
    SpinAxis axis = SpinAxis::HingeLine;
    double omega0_rad_s = 0;              ///< the plate's first Ritz frequency
    std::vector<double> spinRate_rad_s;   ///< Ω at each point
    std::vector<CampbellCurve> curves;    ///< one per requested fidelity
    /** false: interrupted; spinRate_rad_s and every curve then hold only the
     * points done in all of them, and stopReason says where it stopped. */
    bool complete = true;
    std::string stopReason;
};

/** Linearises the spinning plate at each Ω (see the file comment). */
CampbellResult runCampbell(std::shared_ptr<const PlateModel> model, const CampbellOptions& options);

/** Least-squares slope d(ω1²)/d(Ω²) of curve `curve` over the points with
 * Ω ≤ maxRatio·ω0 (at least two). ω1 = 2π × the lowest frequency; a point
 * whose lowest root is real uses −growthRate² (ω1² < 0). */
double calcStiffeningSlope(const CampbellResult& result, int curve, double maxRatio = 0.3);

/** CSV: spin_rad_s, spin_ratio, then per fidelity and root k
 * <fidelity>_f<k>_Hz and <fidelity>_growth<k>_1_s (empty field where a root
 * is missing); an incomplete result's first line is
 * `# partial: <stopReason>`. Written atomically. Throws std::runtime_error on I/O failure. */
void writeCampbellCsv(const CampbellResult& result, const std::string& path);

/** Frequencies against Ω/ω0 (first `numRoots` roots of each fidelity) from
 * the CSV at csvPath, into pngPath, with gnuplot (pngcairo, else png). */
PlotOutcome plotCampbell(const CampbellResult& result, const std::string& csvPath,
                         const std::string& pngPath, int numRoots = 2);

// ------------------------------------------------------------- spin-up ----

/** The Kane-Ryan-Banerjee beam as a plate with Poisson's ratio 0 and one
 * (constant) chordwise function, so that it bends exactly as an
 * Euler-Bernoulli beam: E = 12 EI/(c h³), ρ = m/(c h). With the defaults
 * (c = 0.1 m, h = 0.01 m): E = 1.68e12 Pa, ρ = 1200 kg/m³. */
struct KaneBeam {
    double length_m = 10;
    double bendingStiffness_N_m2 = 1.4e4;   ///< EI
    double massPerLength_kg_m = 1.2;        ///< m
    double chord_m = 0.1;
    double thickness_m = 0.01;
    int spanwiseFunctions = 12;             ///< polynomial basis size, 3..32
    /** Throws std::invalid_argument for non-positive values. */
    std::shared_ptr<const PlateModel> makePlateModel() const;
};

/** The smooth spin-up schedule θ(t) (see the file comment). */
struct SpinupProfile {
    double finalRate_rad_s = 6;   ///< Ωs
    double spinupTime_s = 15;     ///< Ts
    double angle(double t) const;         ///< θ [rad]
    double rate(double t) const;          ///< θ̇ [rad/s]
    double acceleration(double t) const;  ///< θ̈ [rad/s²]
};

struct SpinupOptions {
    KaneBeam beam;
    SpinupProfile profile;
    Fidelity fidelity = Fidelity::Nonlinear;   ///< linear or nonlinear
    int numModes = 4;                          ///< 1..basis (≥ 3 nonlinear)
    double duration_s = 20;                    ///< (0, 1e4]
    double accuracy = 1e-6;                    ///< integrator accuracy, (0, 0.1]
    double reportInterval_s = 0.01;            ///< (0, duration]
    /** Called after each report with (t, duration); may be empty. */
    std::function<void(double t, double duration)> progress;
    /** Non-zero (a signal arrived): stop at the next report; the result has
     * interrupted = true. May be null. */
    const volatile std::sig_atomic_t* interrupt = nullptr;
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
    std::vector<SpinupSample> history;   ///< every report, t = 0 first
    double minTipDeflection_m = 0, timeOfMin_s = 0;
    double maxTipDeflection_m = 0, timeOfMax_s = 0;
    /** The tip deflection at the end of the spin-up (t = Ts), if reached. */
    double tipDeflectionAtSpinupEnd_m = 0;
    /** The run stopped early: |tip| exceeded the beam length, the state
     * turned non-finite, or the integrator failed. The divergence is a
     * result of the study, not an error. */
    bool diverged = false;
    /** The run was stopped by a signal (options.interrupt) at endTime_s. */
    bool interrupted = false;
    double endTime_s = 0;                ///< last time reached
    std::string stopReason;              ///< empty when the run completed
    int numSteps = 0;                    ///< integrator steps taken
    double firstFrequency_rad_s = 0;     ///< ω1 of the beam model
};

/** Runs the spin-up (RungeKuttaMerson, manual stepping to each report). */
SpinupResult runSpinup(const SpinupOptions& options);

/** CSV: t_s, tip_deflection_m, hub_angle_rad, hub_rate_rad_s; a diverged
 * run holds every sample up to the stop; an interrupted one also, after a
 * first line `# partial: <stopReason>`. Written atomically. */
void writeSpinupCsv(const SpinupResult& result, const std::string& path);

/** Tip deflection against time from the CSV at csvPath, with gnuplot. */
PlotOutcome plotSpinup(const SpinupResult& result, const std::string& csvPath,
                       const std::string& pngPath, const std::string& title);

}  // namespace flexfold

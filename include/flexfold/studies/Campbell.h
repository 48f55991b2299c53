#pragma once
/** @file
 * The Campbell diagram of a FlexiblePlate: its natural frequencies about a
 * steady spin Ω of its frame, for linear and nonlinear fidelity. A physics
 * driver: it builds the Simbody system, linearises it and returns plain
 * results; file output (CSV, gnuplot plot) is written atomically. The
 * `flexfold campbell` subcommand is a thin layer over it. Derivations and
 * results: docs/spin-studies.md.
 *
 * Hub: a Pin at F's origin (the root leading edge, hub radius 0) whose axis
 * is either F's hinge line (y) or the plate normal (z). Ω is held constant
 * by a Motion::Steady; the equations are linearised about that steady
 * motion (flexfold::linearize) at each Ω and the frequencies are those seen
 * in the rotating frame. A narrow plate gives
 *   ω1² = ω0² + κ Ω²,  κ = 1.193 (normal, Southwell), 0.193 (hinge line,
 *   nonlinear), −1 (hinge line, linear: the linear model loses its
 *   stiffness and diverges for Ω > ω0; the root is then real and reported as
 *   a growth rate with frequency 0).
 *
 * Every option is checked; a bad one throws std::invalid_argument naming
 * the value and the allowed range. Units: SI (rad, rad/s, s, m).
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/element/SpinAxis.h"
#include "flexfold/util/Gnuplot.h"
#include "flexfold/util/RunControl.h"

#include <memory>
#include <string>
#include <vector>

namespace flexfold {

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
    /** Progress after each linearisation (task "campbell", done and total
     * linearisations); a stop request ends the sweep before the next one and
     * returns the points done so far, marked incomplete. */
    RunControl control;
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
    double omega0_rad_s = 0;             ///< the plate's first Ritz frequency
    std::vector<double> spinRate_rad_s;  ///< Ω at each point
    std::vector<CampbellCurve> curves;   ///< one per requested fidelity
    /** false: interrupted; spinRate_rad_s and every curve then hold only the
     * points done in all of them, and stopReason says where it stopped. */
    bool complete = true;
    std::string stopReason;
};

/** Linearises the spinning plate at each Ω (see the file comment). */
CampbellResult runCampbell(std::shared_ptr<const PlateModel> model, const CampbellOptions& options);

/** The spin rates calcStiffeningSlope fits by default: Ω ≤ 0.3 ω0. */
constexpr double kStiffeningSlopeMaxRatio = 0.3;

/** Least-squares slope d(ω1²)/d(Ω²) of curve `curve` over the points with
 * Ω ≤ maxRatio·ω0 (at least two). ω1 = 2π × the lowest frequency; a point
 * whose lowest root is real uses −growthRate² (ω1² < 0). */
double calcStiffeningSlope(const CampbellResult& result, int curve,
                           double maxRatio = kStiffeningSlopeMaxRatio);

/** CSV: spin_rad_s, spin_ratio, then per fidelity and root k
 * <fidelity>_f<k>_Hz and <fidelity>_growth<k>_1_s (empty field where a root
 * is missing); an incomplete result's first line is
 * `# partial: <stopReason>`. Written atomically. Throws std::runtime_error on I/O failure. */
void writeCampbellCsv(const CampbellResult& result, const std::string& path);

/** Frequencies against Ω/ω0 (first `numRoots` roots of each fidelity) from
 * the CSV at csvPath, into pngPath, with gnuplot (pngcairo, else png). */
PlotOutcome plotCampbell(const CampbellResult& result, const std::string& csvPath,
                         const std::string& pngPath, int numRoots = 2);

/** The JSON text (two-space indent) of a Campbell diagram: model_file (as
 * the caller names it), axis, fidelity ("all" when options asks for more
 * than one), omega0_rad_s, omega_rad_s (the spin rates), curves (per
 * fidelity: fidelity, frequencies_Hz, growth_rate_1_s and, when the second
 * spin rate is within kStiffeningSlopeMaxRatio omega0, the calcStiffeningSlope), with one curve
 * also its frequencies_Hz and growth_rate_1_s at the top, and the files:
 * csv, plot (the PNG, or null when none was drawn), plot_message. Keys in
 * alphabetical order, non-finite numbers as null. */
std::string campbellResultJson(const CampbellResult& result, const CampbellOptions& options,
                               const std::string& modelFile, const CsvPlotFiles& files);

}  // namespace flexfold

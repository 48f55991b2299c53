#pragma once
/** @file
 * The compare-references study: every model of the hinged plate
 * on the same scenarios, in one run, timed, and its accuracy measured
 * against a converged reference, so that accuracy can be read against cost.
 *
 * Scenarios and references (docs/reference-models.md, section 5):
 *  - "spinup": the Kane-Ryan-Banerjee spin-up of the 10 m beam
 *    (SpinStudies.h). Reference: the Richardson extrapolation
 *    w∞ = (n2² w2 − n1² w1)/(n2² − n1²) of the two finest rigid-segment
 *    chains at every report time (the chain converges at O(1/n²)).
 *  - "swing": the torque-driven fold of the same beam: a free hinge on +y
 *    through the root, τ(t) = τ0 sin(2π f t), no gravity. Compared: the tip's
 *    location in Ground at every report (the well-conditioned quantity with a
 *    free hinge, DirectModel.h). Reference: as for the spin-up.
 *  - "frequencies": the first five clamped frequencies of a rectangular plate
 *    (1 m × 0.5 m, 2 mm aluminium, ν = 0.3). Reference: the Ritz values of a
 *    14 × 11 polynomial basis; models: smaller Ritz bases (what FlexiblePlate
 *    and the direct model use), rigid-segment grids (RigidSegmentGrid.h) and
 *    CalculiX S8R meshes when ccx is found (else skipped, with a message).
 *  - "spin-frequencies": the first five frequencies of the same plate under
 *    steady spin Ω about its hinge line (y), at Ω/ω0 = 0 … spinMaxRatio
 *    (rotating frame; ω0 the first Ritz 14 × 11 frequency). Models: the
 *    nonlinear FlexiblePlate with fibre-wise and with membrane
 *    foreshortening and the linear one (runCampbell), the direct model
 *    (central differences of its accelerations about the steady spin) and
 *    CalculiX (NLGEOM + CENTRIF static step, then a PERTURBATION frequency
 *    step). Reference: ω_ref,i(Ω)² = ω_i(0)² + Δ_i(Ω), the converged Ritz
 *    14 × 11 value at rest plus the spin shift Δ_i = ω_i²(Ω) − ω_i²(0) of
 *    the finest CalculiX mesh (the one model with the complete membrane
 *    prestress, and independent of the assumed modes; its mesh error at
 *    rest is removed by the Ritz value). Without ccx, Δ of the membrane
 *    FlexiblePlate on the largest Ritz basis (not independent: said in
 *    references). Peak column: the error of the first mode's stiffening
 *    slope k1 = (ω1²(Ωmax) − ω1²(0))/Ωmax².
 *  - "fold": the two-hinge wing: a rigid inner panel (beam-like, foldInnerSpan_m
 *    long, the Kane beam's chord, thickness and density) on a root hinge
 *    whose angle is prescribed, θ1(t) = quintic 0 → foldRootAngle_rad → 0
 *    over the run, carrying the Kane beam on a free fold hinge driven by
 *    τ(t) = τ0 sin(2π f t). Models: FoldingWing (rigid, linear, nonlinear
 *    FlexiblePlate), the two-hinge DirectModel, and rigid-segment chains on
 *    the fold hinge. Compared: the tip's location in Ground (as for the
 *    swing). Reference: Richardson of the two finest chains.
 *
 * Errors are relative: of the peak tip deflection and the largest difference
 * over the history, both divided by the reference's peak |w| (swing: the
 * difference of the tip's location in Ground); for the frequencies, the
 * largest relative error of the five. Cost is the median wall time of
 * `repeats` runs (one thread; ccx is a child process, so wall time is the
 * common measure).
 *
 * Matched accuracy: the segment chain's error is fitted as e(n) = e0 (n0/n)²
 * from its coarsest run (n0, not part of the reference) and its cost as
 * t(n) = A n^p over all its runs; the segments needed for an error E are
 * n0 √(e0/E). The named ratios compare the cost of a model with the cost of
 * the segment chain of equal accuracy (the model's own error, and the target
 * error).
 *
 * Integration (CompareReferencesOptions): the Simbody models under comparison
 * (FlexiblePlate, FoldingWing, the timed segment chains) share `integration`;
 * the direct model has its own integrator at `accuracy`; the reference
 * chains run at `referenceIntegration`.
 *
 * Throws std::invalid_argument for bad options (naming the value and the
 * allowed range). Units: SI.
 */
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/studies/Campbell.h"
#include "flexfold/util/RunControl.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

struct CompareReferencesOptions {
    // --- spin-up
    double spinupFinalRate_rad_s = 6;  ///< Ωs, (0, 1000]
    double spinupTime_s = 15;          ///< Ts, (0, 1e4]
    double spinupDuration_s = 20;      ///< (0, 1e4]
    // --- torque-driven swing
    double swingTorque_N_m = 120;     ///< τ0, finite, ≠ 0
    double swingFrequency_Hz = 0.25;  ///< f > 0
    double swingDuration_s = 5;       ///< (0, 1e4]
    // --- spin frequencies
    /** Largest Ω/ω0 of the spin-frequency scenario, (0, 2]. */
    double spinMaxRatio = 1;
    /** Spin rates Ω/ω0 = 0 … spinMaxRatio, evenly spaced; [2, 21]. */
    int spinPoints = 3;
    /** Ritz modes retained by FlexiblePlate and the direct model in the
     * spin-frequency scenario, [5, 12] (five frequencies are compared). */
    int spinModes = 8;
    // --- two-hinge fold
    double foldTorque_N_m = 120;     ///< τ0 on the fold hinge, finite, ≠ 0, |τ0| ≤ 1e6
    double foldFrequency_Hz = 0.25;  ///< f, (0, 100]
    double foldDuration_s = 4;       ///< (0, 1e4]
    double foldRootAngle_rad = 0.3;  ///< peak of the prescribed root angle, [−π/2, π/2]
    double foldInnerSpan_m = 2;      ///< span of the rigid inner panel, (0, 100]
    // --- models
    /** Modes of the assumed-mode models (FlexiblePlate, direct); each in
     * [3, 12]; not empty. */
    std::vector<int> modes = {3, 4};
    /** Rigid-segment chains of the spin-up and the swing: at least three,
     * distinct, each in [2, 512]; the two finest make the reference. */
    std::vector<int> segments = {8, 16, 32};
    /** Rigid-segment grids of the frequency scenario: chordwise strips n_y
     * (spanwise 2 n_y: square cells); each in [1, 24]; may be empty. */
    std::vector<int> gridStrips = {3, 6, 12};
    /** Ritz bases (spanwise functions; chordwise 4/5 of it) of the frequency
     * scenario; each in [3, 12]. */
    std::vector<int> ritzFunctions = {6, 8};
    /** CalculiX S8R meshes (spanwise elements; chordwise half); each in
     * [2, 64]. Ignored when calculix is false or ccx is not found. */
    std::vector<int> calculixMeshes = {8, 16};
    bool calculix = true;
    std::string calculixExecutable;  ///< empty: search PATH for ccx
    // --- common
    /** A non-empty subset of compareReferencesScenarios(). */
    std::vector<std::string> scenarios = {"spinup", "swing", "frequencies", "spin-frequencies",
                                          "fold"};
    /** Accuracy of the direct model's own integrator (DormandPrince45,
     * relative and absolute tolerance), (0, 0.01]. */
    double accuracy = 1e-6;
    /** Time integration of the Simbody models under comparison: FlexiblePlate
     * (spin-up, swing), FoldingWing (fold) and every rigid-segment chain that
     * is timed, all with the same choice so that their costs compare
     * (SystemStepper.h); accuracy in (0, 0.01]. A constraint tolerance of 0
     * is 1e-2 × the accuracy for FlexiblePlate and FoldingWing (the chains
     * have no constraint). */
    IntegrationOptions integration = IntegrationOptions::forMethod("rk-merson");
    /** Time integration of the reference runs, the two finest chains
     * (Richardson-extrapolated); accuracy in (0, 0.01]. They are run once
     * more at this setting (untimed) unless `integration` is the same method
     * at the same or a tighter accuracy. RK-Merson at 1e-6 is converged for
     * the chains: their stiff joints hold it at its stability limit, and
     * tightening it to 1e-8 moves the errors measured against the reference
     * by at most 1e-5 of the peak, against model errors of 3e-4 and more. */
    IntegrationOptions referenceIntegration = {"rk-merson", 1e-6};
    double reportInterval_s = 0.01;  ///< (0, 1], and at most the duration of each selected run
    double targetError = 0.01;       ///< the matched accuracy, (0, 0.5]
    int repeats = 1;                 ///< timed runs per model (median), [1, 50]
    /** Progress before each model run (task "compare-references": done and
     * total runs, detail: what runs next). */
    RunControl control;
    /** Throws std::invalid_argument naming the bad value and its range. */
    void validate() const;
    /** The small configuration of `compare-references --quick` (seconds, not
     * minutes: smoke runs, tests): runs of at most 8 s (spin-up) and 2 s
     * (swing, fold), chains of 4, 8 and 16 segments, 3 modes, grids of 2 and
     * 4 strips, a 6-function Ritz basis, one CalculiX mesh of 6 elements.
     * Everything else is kept. */
    CompareReferencesOptions& makeQuick();
};

/** One model on one scenario. NaN where a value does not apply. */
struct CompareRow {
    std::string scenario;  ///< one of compareReferencesScenarios()
    std::string
        model;  ///< "rigid", "linear FlexiblePlate", "nonlinear FlexiblePlate", "linear direct",
                ///< "nonlinear direct", "rigid segments", "Ritz", "segment grid", "CalculiX S8R"
    std::string resolution;    ///< "4 modes", "16 segments", "12x6", "16x8 elements"
    int size = 0;              ///< modes, segments or grid cells or elements
    int dof = 0;               ///< degrees of freedom (FE: nodes × 6)
    double time_s = 0;         ///< median wall time of one run [s]
    long steps = 0;            ///< integrator steps (0: none)
    double peakError = 0;      ///< relative error of the peak (NaN: n/a)
    double historyError = 0;   ///< relative, over the history (frequencies: max of five)
    bool diverged = false;     ///< stopped early (the linear model's instability)
    bool inReference = false;  ///< one of the runs the reference is made of
    std::string note;
};

/** A named cost ratio. */
struct CompareRatio {
    std::string
        name;  ///< e.g. "spinup: segments at FlexiblePlate's accuracy / nonlinear FlexiblePlate"
    double value = 0;    ///< the ratio (> 1: the first costs more)
    std::string detail;  ///< how it was obtained
};

struct CompareReferencesResult {
    std::vector<CompareRow> rows;
    std::vector<CompareRatio> ratios;
    std::vector<std::string> references;  ///< per scenario, what the reference is
    std::vector<std::string> messages;    ///< e.g. why CalculiX was skipped
    double referencePeak_m = 0;           ///< spin-up reference peak tip deflection
    /** Stopped at a stop request (options.control), before a run: `rows` holds
     * the runs done; the scenario in progress has no reference or ratios. */
    bool interrupted = false;
    std::string stopReason;  ///< "interrupted by SIGINT after 12 of 37 runs"
};

/** The scenario names, in the order they run: spinup, swing, frequencies,
 * spin-frequencies, fold. */
const std::vector<std::string>& compareReferencesScenarios();

/** The plate of the frequency scenarios: 1 m × 0.5 m, 2 mm aluminium
 * (E = 70 GPa, ν = 0.3, 2700 kg/m³), polynomial basis of spanwiseFunctions
 * × max(1, 4/5 of it) functions (spanwiseFunctions in [3, 32]), with the
 * given foreshortening model. */
std::shared_ptr<const PlateModel> makeCompareReferencesPlate(
    int spanwiseFunctions, ForeshorteningModel foreshortening = ForeshorteningModel::FibreWise);

/** Runs every scenario and model of `options` (see the file comment). A stop
 * request (options.control) is honoured before each run: the result is then
 * marked interrupted. */
CompareReferencesResult runCompareReferences(const CompareReferencesOptions& options);

/** CSV, one row per CompareRow (header: scenario,model,resolution,size,dof,
 * time_s,steps,peak_error,history_error,diverged,in_reference,note); an
 * interrupted result starts with a line "# partial: <stop reason>".
 * Written atomically. */
void writeCompareReferencesCsv(const CompareReferencesResult& result, const std::string& path);
/** JSON {options, rows, ratios, references, messages}. Written atomically. */
void writeCompareReferencesJson(const CompareReferencesResult& result,
                                const CompareReferencesOptions& options, const std::string& path);
/** Error against wall time (log-log), one panel per scenario, with gnuplot;
 * reads the CSV at csvPath. */
PlotOutcome plotCompareReferences(const CompareReferencesResult& result, const std::string& csvPath,
                                  const std::string& pngPath);

// ------------------------------------------- limits of the second-order model ----

/** Spin-ups of increasing severity (shorter T_s at the same Ωs) to find
 * where the second-order foreshortening models depart from the
 * geometrically exact segment chain (docs/reference-models.md, 5.1). */
struct ForeshorteningLimitsOptions {
    double finalRate_rad_s = 6;
    std::vector<double> spinupTimes_s = {15, 10, 7.5, 6,
                                         5,  4,  3};  ///< each in (0, 1e4], at least two
    std::vector<int> segments = {16, 32};  ///< two chains for the Richardson reference, in [2, 512]
    int numModes = 4;                      ///< [3, 12]
    double accuracy = 1e-7;                ///< (0, 0.01]
    double durationFraction = 0.8;         ///< run to this × T_s, (0, 2]
    RunControl control;                    ///< progress before each run (task "limits")
    void validate() const;
};

struct ForeshorteningLimitsRow {
    double spinupTime_s = 0, peakAcceleration_rad_s2 = 0;
    double reference_m = 0,
           correction_m = 0;        ///< Richardson peak, and its change from the finest chain
    double deflectionOverSpan = 0;  ///< |reference| / L
    double direct_m = 0, flexiblePlate_m = 0;          ///< peaks of the nonlinear models
    double directExcess = 0, flexiblePlateExcess = 0;  ///< relative, signed (> 0: larger |w|)
};

struct ForeshorteningLimitsResult {
    std::vector<ForeshorteningLimitsRow> rows;
    /** Least-squares a in excess = a (w/L)² (through the origin). */
    double flexiblePlateCoefficient = 0, directCoefficient = 0;
    /** w/L where the excess reaches 1 %, 5 %, 10 % (from the fit; NaN
     * beyond 1). */
    std::vector<double> levels = {0.01, 0.05, 0.10};
    std::vector<double> flexiblePlateAt, directAt;
    /** Stopped at a stop request before a run: `rows` holds the spin-up
     * times done, the fit is over them. */
    bool interrupted = false;
    std::string stopReason;  ///< "interrupted by SIGINT after 5 of 24 runs"
};

ForeshorteningLimitsResult runForeshorteningLimits(const ForeshorteningLimitsOptions& options);
/** CSV of the rows, and JSON of the whole result. Written atomically. */
void writeForeshorteningLimitsCsv(const ForeshorteningLimitsResult& result,
                                  const std::string& path);
void writeForeshorteningLimitsJson(const ForeshorteningLimitsResult& result,
                                   const std::string& path);

}  // namespace flexfold

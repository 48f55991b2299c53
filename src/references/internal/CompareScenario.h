#pragma once
// The scenarios of compare-references (flexfold/references/CompareReferences.h):
// one type per scenario over CompareScenario, each running its models and
// adding their rows, its reference and its ratios. runCompareReferences
// validates the options and runs the requested ones in the order of the
// registry (getCompareScenarios). What the scenarios share is written once
// here: the run's progress, the timing (median of the repeats), the sampled
// tracks and their errors, the rigid-segment chains and their Richardson
// reference, the rows of the assumed-mode models and the cost ratios.
// Internal to the library.
#include "flexfold/references/CompareReferences.h"

#include "SimTKcommon.h"

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexfold {
namespace internal {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/** Thrown by CompareRun::step at a stop request. */
struct RunsStopped : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/** What every scenario of one compare-references run reads, and the run's
 * progress. */
class CompareRun {
public:
    /** o must be valid and outlive this; the CalculiX models run when
     * calculixUsed (a requested scenario takes them) and ccx is found. */
    CompareRun(const CompareReferencesOptions& o, bool calculixUsed);
    const CompareReferencesOptions& options;
    std::vector<int> segments, modes;  ///< ascending
    bool calculix = false;             ///< the CalculiX models run
    const KaneBeam beam;
    const std::shared_ptr<const PlateModel> kane;  ///< the Kane beam's plate model
    int total = 0;                                 ///< the runs of every requested scenario
    /** Whether `scenario` is requested. */
    bool has(const std::string& scenario) const;
    /** Reports progress before the next run (`what`: the run); throws
     * RunsStopped when a stop was requested (options.control). */
    void step(const std::string& what);
    /** The runs begun so far. */
    int getDone() const { return done_; }
    /** Adds, once per run, the message that the CalculiX models are left out
     * when they were asked for and ccx is not found. */
    void noteCalculixSkipped(CompareReferencesResult& result);

private:
    int done_ = 0;
    bool calculixNoted_ = false;
};

/** One scenario. Stateless: the registry holds one of each. */
class CompareScenario {
public:
    virtual ~CompareScenario() = default;
    /** The name of the scenario (CompareRow::scenario, the --scenarios value). */
    virtual std::string getName() const = 0;
    /** The simulated time of a time-history scenario [s] (the report interval
     * must fit in it); 0 for none. */
    virtual double getDuration_s(const CompareReferencesOptions&) const { return 0; }
    /** Whether it runs the CalculiX models. */
    virtual bool usesCalculix() const { return false; }
    /** The runs it reports progress for (CompareRun::step calls). */
    virtual int countRuns(const CompareRun& run) const = 0;
    /** Runs the models; adds their rows, the reference and the ratios. */
    virtual void run(CompareRun& run, CompareReferencesResult& result) const = 0;
};

/** Every scenario, in the order they run. */
const std::vector<std::unique_ptr<const CompareScenario>>& getCompareScenarios();

std::unique_ptr<const CompareScenario> makeSpinupComparison();
std::unique_ptr<const CompareScenario> makeSwingComparison();
std::unique_ptr<const CompareScenario> makeFrequencyComparison();
std::unique_ptr<const CompareScenario> makeSpinFrequencyComparison();
std::unique_ptr<const CompareScenario> makeFoldComparison();

/** The median of v (not empty). */
double median(std::vector<double> v);

/** Runs f `repeats` times; returns the last result and sets time_s to the
 * median wall time. */
template <class F>
auto timed(int repeats, F f, double& time_s) {
    std::vector<double> times;
    decltype(f()) r{};
    for (int k = 0; k < repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = f();
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    time_s = median(times);
    return r;
}

/** A sampled run: time, tip deflection in F, tip location in Ground (empty
 * when the model does not give it). */
struct Track {
    std::vector<double> t, w;
    std::vector<SimTK::Vec3> p;
    long steps = 0;
    long realizations = 0;  ///< of the whole System at Stage::Acceleration (Simbody models)
    double stepping_s = 0;  ///< wall time of the stepping alone (Simbody models) [s]
    bool diverged = false;
    std::string note;
};

/** The track of a spin-up (no Ground locations). */
Track fromSpinup(const SpinupResult& r);

/** The largest |w|. */
double peakAbs(const std::vector<double>& w);

/** Sets the errors of `h` against `ref` in row, and its steps, divergence
 * and note: of the peak |w| and the largest difference (of w, or of the
 * Ground location when useGround), relative to the reference's peak |w|. A
 * run that stopped early gets NaN. */
void measure(const Track& h, const Track& ref, bool useGround, CompareRow& row);

/** Runs added for the reference of a time-history scenario: the two finest
 * chains at the reference integration, unless the timed runs serve. */
int referenceRuns(const CompareReferencesOptions& o);

/** The runs of a time-history scenario (spinup, swing, fold): the chains,
 * the reference chains, the rigid model and the assumed-mode models. */
int countTimeHistoryRuns(const CompareRun& run);

/** A chain of n rigid segments run at `integration`. */
using ChainRun = std::function<Track(int n, const IntegrationOptions& integration)>;

/** Runs the chains of run.segments at the models' integration, timed, and
 * adds their rows (dof: segments + extraDof), measured against the
 * Richardson extrapolation of the two finest chains run at the reference
 * integration, which it returns. */
Track runSegmentChains(CompareRun& run, const std::string& scenario, bool useGround, int extraDof,
                       const ChainRun& chain, std::vector<CompareRow>& rows);

/** "<scenario>: Richardson extrapolation of the n1- and n2-segment <what>
 * (<reference integration>" — the reference line up to the end of the
 * integration, without the closing parenthesis. */
std::string describeRichardson(const CompareRun& run, const std::string& scenario,
                               const std::string& what);

/** How the assumed-mode models of a time-history scenario are rowed. */
struct ModelRows {
    bool rigid = false;      ///< a rigid run (no modes) first
    int extraDof = 0;        ///< hinge degrees of freedom beside the modes
    bool useGround = false;  ///< errors of the tip location in Ground
    std::string plateNote;   ///< put first in the note of the Simbody models' rows
};

/** A model run: fidelity, modes, the direct model (else the Simbody one). */
using ModelRun = std::function<Track(Fidelity fidelity, int modes, bool direct)>;

/** Runs, timed, the models of a time-history scenario and adds their rows
 * measured against ref: the rigid one (when asked), then for the Simbody
 * model and then the direct one, linear at the largest mode count and
 * nonlinear at each. */
void addModelRows(CompareRun& run, const std::string& scenario, const Track& ref,
                  const ModelRows& how, const ModelRun& model, CompareReferencesResult& result);

/** Says when a fitted resolution n lies outside the runs [lo, hi] the fit is
 * made of (what: "chain" or "grid"; coarsest / finest: those runs' names);
 * "" inside. */
std::string extrapolationNote(double n, double lo, double hi, const char* what,
                              const std::string& coarsest, const std::string& finest);

/** The cost ratios of a time-history scenario: the segment chain of equal
 * accuracy (the model's own error and the target error) against the
 * nonlinear models, and FlexiblePlate against the direct model. */
void addRatios(CompareReferencesResult& result, const std::string& scenario, double target);

}  // namespace internal
}  // namespace flexfold

// The "swing" scenario of compare-references: the torque-driven swing of the
// Kane beam on a free hinge, the tip's location in Ground against the
// Richardson extrapolation of the two finest rigid-segment chains
// (CompareReferences.h).
#include "references/internal/CompareScenario.h"
#include "references/internal/SwingRun.h"
#include "util/Require.h"

namespace flexfold {
namespace internal {

namespace {

class SwingComparison : public CompareScenario {
public:
    std::string getName() const override { return "swing"; }
    double getDuration_s(const CompareReferencesOptions& o) const override {
        return o.swingDuration_s;
    }
    int countRuns(const CompareRun& run) const override { return countTimeHistoryRuns(run); }
    void run(CompareRun& run, CompareReferencesResult& res) const override {
        const CompareReferencesOptions& o = run.options;
        const std::string S = getName();
        const SwingSetup sw{run.beam,          o.swingTorque_N_m,  o.swingFrequency_Hz,
                            o.swingDuration_s, o.reportInterval_s, o.accuracy,
                            o.integration};
        const Track ref = runSegmentChains(
            run, S, true, 1,
            [&](int n, const IntegrationOptions& io) { return swingSegments(sw, n, io); },
            res.rows);
        res.references.push_back(describeRichardson(run, S, "tip locations in Ground") +
                                 "); peak |w| in F " + num(peakAbs(ref.w)) + " m");
        ModelRows how;
        how.rigid = true;
        how.extraDof = 1;
        how.useGround = true;
        addModelRows(
            run, S, ref, how,
            [&](Fidelity fid, int m, bool direct) {
                return direct ? swingDirect(sw, run.kane, fid, m)
                              : swingFlexiblePlate(sw, run.kane, fid, m);
            },
            res);
        addRatios(res, S, o.targetError);
    }
};

}  // namespace

std::unique_ptr<const CompareScenario> makeSwingComparison() {
    return std::make_unique<SwingComparison>();
}

}  // namespace internal
}  // namespace flexfold

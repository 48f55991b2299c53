// The "spinup" scenario of compare-references: the Kane-Ryan-Banerjee
// spin-up of the 10 m beam, every model against the Richardson extrapolation
// of the two finest rigid-segment chains (CompareReferences.h).
#include "flexfold/references/DirectModel.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/references/RigidSegmentPlate.h"
#include "references/internal/CompareScenario.h"
#include "util/Require.h"

#include <cmath>

namespace flexfold {
namespace internal {

namespace {

class SpinupComparison : public CompareScenario {
public:
    std::string getName() const override { return "spinup"; }
    double getDuration_s(const CompareReferencesOptions& o) const override {
        return o.spinupDuration_s;
    }
    int countRuns(const CompareRun& run) const override { return countTimeHistoryRuns(run); }
    void run(CompareRun& run, CompareReferencesResult& res) const override {
        const CompareReferencesOptions& o = run.options;
        const std::string S = getName();
        SpinupOptions so;
        so.beam = run.beam;
        so.profile.finalRate_rad_s = o.spinupFinalRate_rad_s;
        so.profile.spinupTime_s = o.spinupTime_s;
        so.duration_s = o.spinupDuration_s;
        so.accuracy = o.accuracy;
        so.integration = o.integration;
        so.reportInterval_s = o.reportInterval_s;
        const Track ref = runSegmentChains(
            run, S, false, 0,
            [&](int n, const IntegrationOptions& io) {
                SpinupOptions chain = so;
                chain.integration = io;
                return fromSpinup(runRigidSegmentSpinup(chain, n));
            },
            res.rows);
        double refMin = 0, tMin = 0;
        for (size_t k = 0; k < ref.t.size(); ++k)
            if (ref.w[k] < refMin) {
                refMin = ref.w[k];
                tMin = ref.t[k];
            }
        res.referencePeak_m = refMin;
        res.references.push_back(describeRichardson(run, S, "histories") + "); peak " +
                                 num(refMin) + " m at t = " + num(tMin) +
                                 " s (|w|/L = " + num(std::abs(refMin) / run.beam.length_m) + ")");
        run.step(S + ": rigid plate");
        CompareRow rigid;
        rigid.scenario = S;
        rigid.model = "rigid";
        rigid.resolution = "-";
        rigid.peakError = rigid.historyError = 1;  // w ≡ 0
        rigid.time_s = 0;
        rigid.note = "no deflection (w = 0): not run";
        res.rows.push_back(rigid);
        ModelRows how;
        addModelRows(
            run, S, ref, how,
            [&](Fidelity fid, int m, bool direct) {
                SpinupOptions mo = so;
                mo.fidelity = fid;
                mo.numModes = m;
                return fromSpinup(direct ? runDirectSpinup(mo) : runSpinup(mo));
            },
            res);
        addRatios(res, S, o.targetError);
    }
};

}  // namespace

std::unique_ptr<const CompareScenario> makeSpinupComparison() {
    return std::make_unique<SpinupComparison>();
}

}  // namespace internal
}  // namespace flexfold

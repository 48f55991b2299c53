// The "fold" scenario of compare-references: the two-hinge wing, a rigid
// inner panel on a prescribed root hinge carrying the Kane beam on a free,
// torque-driven fold hinge; the tip's location in Ground against the
// Richardson extrapolation of the two finest rigid-segment chains
// (CompareReferences.h).
#include "flexfold/references/DirectModel.h"
#include "flexfold/wing/FoldingWing.h"
#include "references/internal/CompareScenario.h"
#include "references/internal/FoldRun.h"
#include "references/internal/SwingRun.h"
#include "util/Require.h"
#include "wing/internal/ScheduleMotion.h"

namespace flexfold {
namespace internal {

using namespace SimTK;

FoldSetup makeFoldSetup(const CompareReferencesOptions& o, const KaneBeam& beam) {
    FoldSetup f{{beam, o.foldTorque_N_m, o.foldFrequency_Hz, o.foldDuration_s, o.reportInterval_s,
                 o.accuracy, o.integration},
                RigidPanel(),
                AngleSchedule()};
    f.inner.planform = Planform::rectangle(o.foldInnerSpan_m, beam.chord_m);
    f.inner.thickness_m = beam.thickness_m;
    f.inner.density_kg_m3 = beam.massPerLength_kg_m / (beam.chord_m * beam.thickness_m);
    const double T = o.foldDuration_s;
    f.root = AngleSchedule({0, 0.5 * T, T}, {0, o.foldRootAngle_rad, 0});
    return f;
}

Track foldWing(const FoldSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
               int modes) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    FoldingWingGeometry g;
    g.innerPanels = {w.inner};
    g.outerPlate = model;
    FoldingWingOptions wo;
    wo.plate.fidelity = fid;
    wo.plate.numModes = fid == Fidelity::Rigid ? 1 : modes;
    wo.decorate = false;
    wo.hinges = {HingeActuation::prescribed(w.root),
                 HingeActuation::free(sineTorque(w.run.tau0, w.run.f))};
    const FoldingWing wing(forces, matter.updGround(), Transform(), g, wo);
    const TrackSample sample = [&](const State& st, Track& h) {
        h.t.push_back(st.getTime());
        h.w.push_back(wing.calcTipDeflection(st));
        h.p.push_back(wing.findTipLocationInGround(st));
    };
    Track h;
    addTrackReporter(system, w.run, h, sample);
    State s = system.realizeTopology();
    wing.setInitialState(s);
    stepSystem(system, s, w.run, withPlateConstraintTolerance(w.run.integration), sample, h);
    return h;
}

namespace {

Track foldSegments(const FoldSetup& w, int n, const IntegrationOptions& integration) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin inner(matter.Ground(), Transform(pinOnY()),
                             Body::Rigid(w.inner.calcMassProperties()), Transform(pinOnY()));
    Motion::Custom(inner, new ScheduleMotion(w.root));
    MobilizedBody::Pin hub = addMasslessPin(inner, Vec3(w.inner.planform.span_m, 0, 0));
    return runSegmentChain(system, forces, hub, w.run, n, integration);
}

Track foldDirect(const FoldSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
                 int modes) {
    DirectModelOptions o;
    o.fidelity = fid;
    o.numModes = fid == Fidelity::Rigid ? 0 : modes;
    const MassProperties mp = w.inner.calcMassProperties();
    DirectInnerPanel in;
    in.mass_kg = mp.getMass();
    in.centerOfMass_m = mp.getMassCenter();
    in.inertiaAboutHinge_kg_m2 = mp.getInertia().getMoments()[1];
    in.foldHinge_m = Vec3(w.inner.planform.span_m, 0, 0);
    const AngleSchedule root = w.root;
    const DirectModel dm(
        model, in,
        DirectHinge::prescribed([root](double t) { return root.getAngle(t); },
                                [root](double t) { return root.getRate(t); },
                                [root](double t) { return root.getAcceleration(t); }),
        DirectHinge::freeWithTorque(sineTorque(w.run.tau0, w.run.f)), o);
    return sampleDirect(dm, w.run);
}

class FoldComparison : public CompareScenario {
public:
    std::string getName() const override { return "fold"; }
    double getDuration_s(const CompareReferencesOptions& o) const override {
        return o.foldDuration_s;
    }
    int countRuns(const CompareRun& run) const override { return countTimeHistoryRuns(run); }
    void run(CompareRun& run, CompareReferencesResult& res) const override {
        const CompareReferencesOptions& o = run.options;
        const std::string S = getName();
        const FoldSetup fw = makeFoldSetup(o, run.beam);
        const Track ref = runSegmentChains(
            run, S, true, 1,
            [&](int n, const IntegrationOptions& io) { return foldSegments(fw, n, io); }, res.rows);
        res.references.push_back(
            describeRichardson(run, S, "tip locations in Ground") + "; inner panel " +
            num(o.foldInnerSpan_m) + " m, root angle 0 -> " + num(o.foldRootAngle_rad) +
            " rad -> 0, fold torque " + num(o.foldTorque_N_m) + " sin(2 pi " +
            num(o.foldFrequency_Hz) + " t) N m); peak |w| in F " + num(peakAbs(ref.w)) + " m");
        ModelRows how;
        how.rigid = true;
        how.extraDof = 1;  // the free fold hinge (the root is prescribed)
        how.useGround = true;
        how.plateNote = "FoldingWing";
        addModelRows(
            run, S, ref, how,
            [&](Fidelity fid, int m, bool direct) {
                return direct ? foldDirect(fw, run.kane, fid, m) : foldWing(fw, run.kane, fid, m);
            },
            res);
        addRatios(res, S, o.targetError);
    }
};

}  // namespace

std::unique_ptr<const CompareScenario> makeFoldComparison() {
    return std::make_unique<FoldComparison>();
}

}  // namespace internal
}  // namespace flexfold

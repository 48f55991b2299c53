// The swing of compare-references and the Simbody pieces the fold builds on
// (references/internal/SwingRun.h).
#include "references/internal/SwingRun.h"

#include "flexfold/references/DirectModel.h"
#include "flexfold/references/RigidSegmentPlate.h"
#include "references/internal/SpinupRun.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace flexfold {
namespace internal {

using namespace SimTK;

void HingeTorque::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                            Vector& mobilityForces) const {
    body_.applyOneMobilityForce(s, MobilizerUIndex(0), tau0_ * std::sin(2 * Pi * f_ * s.getTime()),
                                mobilityForces);
}

const Rotation& pinOnY() {
    static const Rotation R(UnitVec3(0, 1, 0), ZAxis);
    return R;
}

std::function<double(double)> sineTorque(double tau0, double f) {
    return [tau0, f](double t) { return tau0 * std::sin(2 * Pi * f * t); };
}

MobilizedBody::Pin addMasslessPin(MobilizedBody& parent, const Vec3& at) {
    return MobilizedBody::Pin(parent, Transform(pinOnY(), at),
                              Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                              Transform(pinOnY()));
}

IntegrationOptions withPlateConstraintTolerance(IntegrationOptions io) {
    if (io.constraintTolerance == 0) io.constraintTolerance = 1e-2 * io.accuracy;
    return io;
}

namespace {

// The report times k dt and the end (as DirectModel::simulate: a last
// partial interval is run, not dropped).
std::vector<double> reportTimes(const SwingSetup& w) {
    const long n = std::max(1L, long(std::ceil(w.duration / w.dt - 1e-9)));
    std::vector<double> t;
    for (long k = 1; k <= n; ++k) t.push_back(std::min(w.duration, k * w.dt));
    return t;
}

}  // namespace

void addTrackReporter(MultibodySystem& system, const SwingSetup& w, Track& h,
                      const TrackSample& sample) {
    std::vector<double> times = reportTimes(w);
    h.t.reserve(times.size() + 1);
    h.w.reserve(times.size() + 1);
    h.p.reserve(times.size() + 1);
    system.addEventReporter(new ReportTimesReporter(
        std::move(times), [&h, sample](const State& st) { sample(st, h); }));
}

void stepSystem(const MultibodySystem& system, const State& s, const SwingSetup& w,
                const IntegrationOptions& integration, const TrackSample& sample, Track& h) {
    SystemStepper stepper(system, integration);
    const int before = system.getNumRealizationsOfThisStage(Stage::Acceleration);
    const auto t0 = std::chrono::steady_clock::now();
    stepper.initialize(s);
    sample(stepper.getState(), h);
    advanceSystemTo(stepper, w.duration, "swing: ");
    if (h.t.back() < w.duration * (1 - 1e-12)) sample(stepper.getState(), h);
    h.stepping_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    h.steps = stepper.getNumStepsTaken();
    h.realizations = system.getNumRealizationsOfThisStage(Stage::Acceleration) - before;
}

Track swingFlexiblePlate(const SwingSetup& w, const std::shared_ptr<const PlateModel>& model,
                         Fidelity fid, int modes) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin hub = addMasslessPin(matter.Ground(), Vec3(0));
    Force::Custom(forces, new HingeTorque(hub, w.tau0, w.f));
    FlexiblePlateOptions po;
    po.fidelity = fid;
    po.numModes = fid == Fidelity::Rigid ? 1 : modes;  // (ignored by the rigid fidelity)
    FlexiblePlate plate(forces, hub, model, po);
    const double L = w.beam.length_m, yc = 0.5 * w.beam.chord_m;
    const TrackSample sample = [&](const State& st, Track& h) {
        h.t.push_back(st.getTime());
        h.w.push_back(plate.calcDeflection(st, L, yc));
        h.p.push_back(plate.findPointLocationInGround(st, L, yc));
    };
    Track h;
    addTrackReporter(system, w, h, sample);
    const State s = system.realizeTopology();
    stepSystem(system, s, w, withPlateConstraintTolerance(w.integration), sample, h);
    return h;
}

Track runSegmentChain(MultibodySystem& system, GeneralForceSubsystem& forces, MobilizedBody& hub,
                      const SwingSetup& w, int n, const IntegrationOptions& integration) {
    Force::Custom(forces, new HingeTorque(hub, w.tau0, w.f));
    const RigidSegmentPlate chain(forces, hub, RigidSegmentBeam::fromKaneBeam(w.beam), n);
    const double L = w.beam.length_m, yc = 0.5 * w.beam.chord_m;
    const TrackSample sample = [&](const State& st, Track& h) {
        const Vec3 p_F = chain.findPointLocationInFrame(st, L, yc);
        h.t.push_back(st.getTime());
        h.w.push_back(p_F[2]);
        h.p.push_back(hub.getBodyTransform(st) * p_F);
    };
    Track h;
    addTrackReporter(system, w, h, sample);
    State s = system.realizeTopology();
    system.prescribe(s);  // the fold's prescribed root hinge; nothing in the swing
    stepSystem(system, s, w, integration, sample, h);
    return h;
}

Track swingSegments(const SwingSetup& w, int n, const IntegrationOptions& integration) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin hub = addMasslessPin(matter.Ground(), Vec3(0));
    return runSegmentChain(system, forces, hub, w, n, integration);
}

Track sampleDirect(const DirectModel& dm, const SwingSetup& w) {
    DirectState s = dm.makeState(0);
    const double L = w.beam.length_m, yc = 0.5 * w.beam.chord_m;
    Track h;
    const long n = std::lround(w.duration / w.dt);
    h.t.reserve(n + 1);
    h.w.reserve(n + 1);
    h.p.reserve(n + 1);
    const DirectRunStats st =
        dm.simulate(s, w.duration, w.accuracy, w.dt, [&](const DirectState& ds) {
            h.t.push_back(ds.time_s);
            h.w.push_back(dm.calcDeflection(ds, L, yc));
            h.p.push_back(dm.findPointLocationInGround(ds, L, yc));
            return true;
        });
    h.steps = st.numSteps;
    return h;
}

Track swingDirect(const SwingSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
                  int modes) {
    DirectModelOptions o;
    o.fidelity = fid;
    o.numModes = modes;
    return sampleDirect(DirectModel(model, DirectHinge::freeWithTorque(sineTorque(w.tau0, w.f)), o),
                        w);
}

}  // namespace internal
}  // namespace flexfold

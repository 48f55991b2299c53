#include "flexfold/wing/ScenarioRun.h"

#include "flexfold/util/AtomicWrite.h"
#include "wing/internal/RunPowers.h"
#include "wing/internal/RunSampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;
using internal::RunSampler;
using internal::RunStopped;

namespace {

/** Samples the run at every report time. */
class SampleReporter : public PeriodicEventReporter {
public:
    SampleReporter(std::shared_ptr<RunSampler> sampler, double interval)
        : PeriodicEventReporter(interval), sampler_(std::move(sampler)) {}
    void handleEvent(const State& s) const override { sampler_->sample(s); }

private:
    std::shared_ptr<RunSampler> sampler_;
};

}  // namespace

struct ScenarioRun::Impl {
    ScenarioSpec spec;
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::unique_ptr<FoldingWing> wing;
    std::vector<PlatePointSupport> supports;
    Measure_<Vec3> work;  // ∫ (P_act, P_load, D) dt, three z states (RunPowers.h)
    std::shared_ptr<RunSampler> sampler;
    bool realized = false;
    State initial;
};

ScenarioRun::ScenarioRun(const ScenarioSpec& spec) : impl_(std::make_unique<Impl>()) {
    Impl& d = *impl_;
    d.spec = spec;
    d.matter.setShowDefaultGeometry(false);
    const std::string where = spec.fileName.empty() ? std::string("scenario") : spec.fileName;
    try {
        FoldingWingGeometry geometry = spec.wing.makeGeometry();
        FoldingWingOptions o;
        o.plate.fidelity = spec.fidelity;
        o.plate.numModes = spec.numModes;
        // A rigid plate has no modes to damp (FlexiblePlate refuses the ratio).
        if (spec.dampingRatio > 0 && spec.fidelity != Fidelity::Rigid)
            o.plate.dampingRatio = {spec.dampingRatio};
        for (const ScenarioHinge& h : spec.hinges) {
            HingeActuation a = h.actuation;
            a.torque = h.torque.toFunction();
            o.hinges.push_back(a);
        }
        d.wing = std::make_unique<FoldingWing>(d.forces, d.matter.updGround(),
                                               scenarioWingPlacement(), geometry, o);
        FlexiblePlate& plate = d.wing->updOuterPlate();
        if (spec.hasModalLoad && !spec.modalLoad.isNone())
            plate.addModalForce(spec.modalLoadMode, spec.modalLoad.toFunction());
        if (spec.hasPointLoad && !spec.pointLoad.isNone())
            plate.addPointForce(spec.pointLoadPoint_m[0], spec.pointLoadPoint_m[1],
                                spec.pointLoadDirection / spec.pointLoadDirection.norm(), spec.pointLoadInGround,
                                spec.pointLoad.toFunction());
        auto body = [&](ScenarioBody b) -> const MobilizedBody& {
            return b == ScenarioBody::Inner ? d.wing->getHingeBody(0) : d.matter.getGround();
        };
        for (size_t k = 0; k < spec.supports.size(); ++k) {
            const ScenarioSupport& s = spec.supports[k];
            const std::string which = "[supports[" + std::to_string(k) + "]] ";
            try {
                d.supports.push_back(
                    s.ball ? PlatePointSupport::ball(plate, s.x_m, s.y_m, body(s.on), s.station_m)
                           : PlatePointSupport::pointInPlane(plate, s.x_m, s.y_m, body(s.on),
                                                             s.normal, s.height_m));
            } catch (const std::invalid_argument& e) {
                throw std::invalid_argument(which + e.what());
            }
        }
        for (size_t k = 0; k < spec.springs.size(); ++k) {
            const ScenarioSpring& s = spec.springs[k];
            try {
                plate.addPointSpring(s.x_m, s.y_m, body(s.to), s.station_m, s.stiffness_N_m,
                                     s.restLength_m, s.damping_N_s_m);
            } catch (const std::invalid_argument& e) {
                throw std::invalid_argument("[springs[" + std::to_string(k) + "]] " + e.what());
            }
        }
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
    }
    if (spec.gravity) Force::UniformGravity(d.forces, d.matter, spec.gravity_m_s2);

    // The work integrals are integrated with the motion; the sampler reads
    // them, and everything else, at the report times only.
    d.work = Measure_<Vec3>::Integrate(
        d.forces, internal::RunPowerMeasure(d.forces, d.spec, *d.wing), Measure_<Vec3>(), Vec3(0));
    const IntegrationOptions& io = spec.integration;
    const double ctol = io.constraintTolerance > 0 ? io.constraintTolerance : io.accuracy;
    const double maxConstraintError =
        spec.maxConstraintErrorFactor * ctol * spec.wing.outerPlate.planform.span_m;
    d.sampler = std::make_shared<RunSampler>(d.spec, d.system, *d.wing, d.work, maxConstraintError,
                                             d.supports);
    d.system.addEventReporter(new SampleReporter(d.sampler, spec.reportInterval_s));
}

ScenarioRun::~ScenarioRun() = default;

const ScenarioSpec& ScenarioRun::getSpec() const {
    return impl_->spec;
}
MultibodySystem& ScenarioRun::updSystem() {
    return impl_->system;
}
const MultibodySystem& ScenarioRun::getSystem() const {
    return impl_->system;
}
const SimbodyMatterSubsystem& ScenarioRun::getMatter() const {
    return impl_->matter;
}
const FoldingWing& ScenarioRun::getWing() const {
    return *impl_->wing;
}
const std::vector<PlatePointSupport>& ScenarioRun::getSupports() const {
    return impl_->supports;
}

const State& ScenarioRun::getInitialState() {
    Impl& d = *impl_;
    if (d.realized) return d.initial;
    State s = d.system.realizeTopology();
    d.system.realize(s, Stage::Model);
    d.wing->setInitialState(s);
    if (d.spec.initialDeflection == "static" && d.spec.gravity &&
        d.spec.fidelity != Fidelity::Rigid) {
        // η = K⁻¹ Q with Q_i = (g·z_F) ∫ m φ_i dA: the linear static deflection
        // under the gravity component normal to the plate in its initial pose.
        d.system.realize(s, Stage::Position);
        const FlexiblePlate& plate = d.wing->getOuterPlate();
        const Vec3 g_F = ~plate.getFrame().getBodyRotation(s) * d.spec.gravity_m_s2;
        const ModalData md = plate.getPlateModel().calcModalData(d.spec.numModes);
        Vector eta(d.spec.numModes, 0.0);
        for (int i = 0; i < d.spec.numModes; ++i) eta[i] = g_F[2] * md.a[i] / md.K(i, i);
        plate.setModalAmplitudes(s, eta);
    }
    d.system.realize(s, Stage::Velocity);
    d.initial = s;
    d.realized = true;
    return d.initial;
}

ScenarioResult ScenarioRun::run(const ScenarioRunOptions& options) {
    Impl& d = *impl_;
    const ScenarioSpec& sp = d.spec;
    const State& s0 = getInitialState();
    RunSampler& r = *d.sampler;
    r.begin(options.control);
    const auto wallStart = std::chrono::steady_clock::now();

    ScenarioResult res;
    double tFail = 0;
    std::unique_ptr<SystemStepper> stepper;
    try {
        try {
            stepper = std::make_unique<SystemStepper>(d.system, sp.integration);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(sp.fileName + ": [integrator]: " + e.what());
        }
        try {
            stepper->initialize(s0);
        } catch (const std::exception& e) {
            throw RunStopped(
                std::string("the initial state cannot be assembled (constraints that cannot be "
                            "satisfied?): ") +
                    e.what(),
                s0.getTime());
        }
        // Return every few hundred internal steps (and at every report) so
        // that a stop request is seen even when the step size has collapsed
        // and no report comes.
        stepper->setInternalStepLimit(200);
        while (stepper->getTime() < sp.duration_s * (1 - 1e-12) && !stepper->isSimulationOver()) {
            stepper->stepTo(sp.duration_s);
            r.checkStop(stepper->getTime());
        }
        if (stepper->getTime() < sp.duration_s * (1 - 1e-12)) {
            // The integrator ends a run early only on termination requests.
            const std::string why = stepper->isSimulationOver() ? stepper->getTerminationReason()
                                                                : std::string("unknown reason");
            throw RunStopped("the integrator stopped early (" + why + ")", stepper->getTime());
        }
        if (r.getLastTime() < sp.duration_s * (1 - 1e-12)) r.sample(stepper->getState());
        res.complete = true;
    } catch (const std::invalid_argument&) {
        throw;
    } catch (const RunStopped& e) {
        res.failure = e.what();
        tFail = e.t;
    } catch (const std::exception& e) {
        res.failure = std::string("integration failed: ") + e.what();
        tFail = stepper ? stepper->getTime() : s0.getTime();
    }
    // Trim Simbody's multi-line messages to their first meaningful lines.
    if (res.failure.size() > 600) res.failure = res.failure.substr(0, 600) + "...";
    for (char& c : res.failure)
        if (c == '\n' || c == '\r') c = ' ';

    const internal::EnergyLedger& e = r.getLedger();
    res.wallTime_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    res.steps = stepper ? int(stepper->getNumStepsTaken()) : 0;
    res.realizations = stepper ? stepper->getNumRealizations() : 0;
    if (stepper) {
        try {
            res.methodHistory = stepper->getMethodHistory();
            res.methodSwitches = stepper->getNumMethodSwitches();
            res.methodSummary = stepper->describeMethodHistory();
        } catch (const std::logic_error&) {  // never initialized
        }
    }
    res.rows = r.getRecorder().getNumRows();
    res.endTime_s = std::max(r.getLastTime(), 0.0);
    res.maxAbsTipDeflection_m = r.getMaxAbsTipDeflection();
    res.timeOfMaxTipDeflection_s = r.getTimeOfMaxTipDeflection();
    res.finalTipDeflection_m = r.getLastTipDeflection();
    res.finalAngles_deg = r.getLastAngles_deg();
    res.initialEnergy_J = e.initialEnergy();
    res.finalEnergy_J = e.energy();
    res.actuatorWork_J = e.actuatorWork();
    res.loadWork_J = e.loadWork();
    res.dampingLoss_J = e.dampingLoss();
    res.energyResidual_J = e.residual();
    res.maxAbsEnergyResidual_J = e.maxAbsResidual();
    res.energyScale_J = e.scale();
    res.plateValidity = r.getWorstValidity();
    res.timeOfWorstValidity_s = r.getTimeOfWorstValidity();
    res.supports = r.getSupportRecords();

    if (!options.outDir.empty()) {
        std::filesystem::create_directories(options.outDir);
        if (sp.writeCsv) {
            std::string partial;
            if (!res.complete) {
                char b[64];
                std::snprintf(b, sizeof b, " at t = %.6g s", tFail);
                partial = "# partial: " + res.failure + b + "\n";
            }
            const std::string header = "# flexfold run " + sp.fileName + ": fidelity " +
                                       toString(sp.fidelity) + ", " + std::to_string(sp.numModes) +
                                       " modes; angles in degrees, w_tip along the outer "
                                       "plate's z_F\n";
            writeFileAtomically(options.outDir + "/timeseries.csv",
                                r.getRecorder().csvText(partial, header));
        }
    }
    auto writeSummary = [&] {
        if (!options.outDir.empty()) res.writeSummary(options.outDir, sp);
    };
    if (options.onFinished) {
        try {
            options.onFinished(res);
        } catch (...) {
            writeSummary();
            throw;
        }
    }
    writeSummary();
    return res;
}

}  // namespace flexfold

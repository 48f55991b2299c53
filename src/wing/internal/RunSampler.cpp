#include "wing/internal/RunSampler.h"

#include "util/Require.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace flexfold {
namespace internal {

using namespace SimTK;

namespace {
const double kDeg = Pi / 180.0;
}  // namespace

// --------------------------------------------------------------- ledger ----

void EnergyLedger::add(double actuatorWork, double loadWork, double dampingLoss,
                       double kineticEnergy, double strainEnergy, double energy) {
    if (!started_) {
        started_ = true;
        E0_ = energy;
    }
    actuator_ = actuatorWork;
    load_ = loadWork;
    maxWork_ = std::max(maxWork_, std::abs(actuatorWork) + std::abs(loadWork));
    damping_ = dampingLoss;
    E_ = energy;
    maxKE_ = std::max(maxKE_, kineticEnergy);
    maxStrain_ = std::max(maxStrain_, strainEnergy);
    maxAbsResidual_ = std::max(maxAbsResidual_, std::abs(residual()));
}

double EnergyLedger::residual() const {
    return E_ - E0_ - actuatorWork() - loadWork() + dampingLoss();
}

double EnergyLedger::scale() const {
    return std::max({maxWork_, dampingLoss(), maxKE_ + maxStrain_});
}

// --------------------------------------------------------------- health ----

void RunHealth::checkState(const State& s) const {
    const double t = s.getTime();
    const Vector& q = s.getQ();
    const Vector& u = s.getU();
    for (int i = 0; i < q.size(); ++i)
        if (!std::isfinite(q[i]))
            throw RunStopped("non-finite state (generalized coordinate " + std::to_string(i) + ")",
                             t);
    for (int i = 0; i < u.size(); ++i)
        if (!std::isfinite(u[i]))
            throw RunStopped("non-finite state (generalized speed " + std::to_string(i) + ")", t);
}

void RunHealth::checkFinite(double tipDeflection_m, double energy_J, double t) const {
    if (!std::isfinite(tipDeflection_m) || !std::isfinite(energy_J))
        throw RunStopped("non-finite tip deflection or energy", t);
}

void RunHealth::checkConstraintError(double error_m, double t) const {
    if (!std::isfinite(error_m)) throw RunStopped("non-finite constraint error", t);
    if (maxConstraintError_ > 0 && error_m > maxConstraintError_)
        throw RunStopped("the plate's foreshortening constraint cannot be satisfied: its error " +
                             num(error_m) + " m exceeds " + num(maxConstraintError_) + " m (" +
                             num(factor_) + " x the constraint tolerance x the span)",
                         t);
}

void RunHealth::checkEnergyBalance(const EnergyLedger& ledger, long reportCount, double t) const {
    // Not in the first reports, where the energy that moved is still of the
    // order of the integrator's absolute error.
    if (!(maxEnergyGrowth_ > 0) || reportCount < kEnergyCheckGraceReports) return;
    // Energy created by the integration (the balance's residual), against the
    // energy that moved; a floor keeps round-off of E0 from counting.
    const double created = ledger.residual();
    const double scale = ledger.scale();
    if (created > maxEnergyGrowth_ * scale &&
        created > 1e-9 * (1 + std::abs(ledger.initialEnergy())))
        throw RunStopped(
            "energy growing without bound: the energy balance E - E0 - W + D = " + num(created) +
                " J exceeds max_energy_growth = " + num(maxEnergyGrowth_) +
                " of the energy scale " + num(scale) +
                " J (energy created by the integration; try a smaller accuracy or "
                "max_step_s)",
            t);
}

// ------------------------------------------------------------- recorder ----

void TimeSeriesRecorder::addRow(const std::vector<double>& row, double t) {
    for (size_t i = 0; i < row.size(); ++i)
        if (!std::isfinite(row[i]))
            throw RunStopped("non-finite value in CSV column " +
                                 (i < columns_.size() ? columns_[i] : std::to_string(i)),
                             t);
    // std::to_chars with a precision formats exactly as printf's %.10g.
    char b[32];
    for (size_t i = 0; i < row.size(); ++i) {
        const std::to_chars_result r =
            std::to_chars(b, b + sizeof b, row[i], std::chars_format::general, 10);
        rowsText_.append(b, r.ptr);
        rowsText_ += i + 1 < row.size() ? ',' : '\n';
    }
    ++rows_;
}

std::string TimeSeriesRecorder::csvText(const std::string& partialLine,
                                        const std::string& header) const {
    std::string text = partialLine + header;
    for (size_t i = 0; i < columns_.size(); ++i)
        text += columns_[i] + (i + 1 < columns_.size() ? "," : "\n");
    return text + rowsText_;
}

void TimeSeriesRecorder::clear() {
    rowsText_.clear();
    rows_ = 0;
}

// -------------------------------------------------------------- sampler ----

RunSampler::RunSampler(const ScenarioSpec& spec, const MultibodySystem& system,
                       const FoldingWing& wing, const Measure_<Vec3>& work,
                       double maxConstraintError_m, const std::vector<PlatePointSupport>& supports)
    : spec_(spec),
      system_(system),
      wing_(wing),
      work_(work),
      health_(maxConstraintError_m, spec.maxConstraintErrorFactor, spec.maxEnergyGrowth),
      validity_(wing.getOuterPlate(), PlateValidityLimits()),
      supports_(supports),
      supportRecords_(supports.size()) {
    // Energies need Dynamics; a prescribed hinge's torque is the motion's
    // generalized force, known at Acceleration only (FoldingWing::calcHingeTorque).
    for (const ScenarioHinge& h : spec.hinges)
        if (h.actuation.mode == HingeActuation::Mode::Prescribed) stage_ = Stage::Acceleration;
    // A support's reaction is a constraint multiplier, known at Acceleration.
    if (!supports.empty()) stage_ = Stage::Acceleration;
    const int nh = wing.getNumHinges();
    std::vector<std::string> c{"t_s"};
    for (int k = 0; k < nh; ++k) c.push_back("theta" + std::to_string(k + 1) + "_deg");
    for (int k = 0; k < nh; ++k) c.push_back("theta" + std::to_string(k + 1) + "_dot_deg_s");
    for (int k = 0; k < nh; ++k) c.push_back("tau" + std::to_string(k + 1) + "_N_m");
    for (const char* n : {"w_tip_m", "tip_x_m", "tip_y_m", "tip_z_m"}) c.push_back(n);
    for (int i = 0; i < spec.numModes; ++i) c.push_back("eta" + std::to_string(i + 1));
    for (const char* n :
         {"strain_energy_J", "kinetic_energy_J", "total_energy_J", "actuator_work_J", "load_work_J",
          "damping_loss_J", "energy_residual_J", "constraint_error_m"})
        c.push_back(n);
    recorder_.setColumns(std::move(c));
}

void RunSampler::begin(const RunControl& control) {
    control_ = control;
    ledger_ = EnergyLedger();
    recorder_.clear();
    samples_ = 0;
    lastT_ = -1;
    maxW_ = tMaxW_ = lastW_ = 0;
    lastAngles_.clear();
    nextProgress_ = 1;
    validity_.reset();
    supportRecords_.assign(supports_.size(), ScenarioSupportRecord());
}

void RunSampler::checkStop(double t) const {
    if (control_.stopRequested()) throw RunStopped(control_.stopReason(), t);
}

void RunSampler::sample(const State& s) {
    const double t = s.getTime();
    checkStop(t);
    health_.checkState(s);
    system_.realize(s, stage_);
    const FlexiblePlate& plate = wing_.getOuterPlate();
    const Vector eta = plate.getModalAmplitudes(s);
    const Vec3 work = work_.getValue(s);
    const double KE = system_.calcKineticEnergy(s);
    const double strain = plate.calcStrainEnergy(s);
    const double E = system_.calcEnergy(s);
    ledger_.add(work[0], work[1], work[2], KE, strain, E);
    lastT_ = t;
    const double w = wing_.calcTipDeflection(s);
    health_.checkFinite(w, E, t);
    const double constraintError = plate.calcConstraintError(s);
    health_.checkConstraintError(constraintError, t);
    health_.checkEnergyBalance(ledger_, samples_, t);
    validity_.update(s);
    for (size_t k = 0; k < supports_.size(); ++k) {
        ScenarioSupportRecord& rec = supportRecords_[k];
        rec.maxPositionError_m =
            std::max(rec.maxPositionError_m, supports_[k].calcPositionError(s));
        rec.finalReaction_N = supports_[k].findForceOnPlateInGround(s);
        if (rec.finalReaction_N.norm() > rec.maxReaction_N) {
            rec.maxReaction_N = rec.finalReaction_N.norm();
            rec.timeOfMaxReaction_s = t;
        }
    }
    lastW_ = w;
    if (std::abs(w) > maxW_) {
        maxW_ = std::abs(w);
        tMaxW_ = t;
    }
    const int nh = wing_.getNumHinges();
    lastAngles_.assign(size_t(nh), 0.0);
    for (int k = 0; k < nh; ++k) lastAngles_[size_t(k)] = wing_.getHingeAngle(s, k) / kDeg;

    if (spec_.writeCsv) {
        const Vec3 tip = wing_.findTipLocationInGround(s);
        std::vector<double> row;
        row.reserve(recorder_.getColumns().size());
        row.push_back(t);
        for (int k = 0; k < nh; ++k) row.push_back(wing_.getHingeAngle(s, k) / kDeg);
        for (int k = 0; k < nh; ++k) row.push_back(wing_.getHingeRate(s, k) / kDeg);
        for (int k = 0; k < nh; ++k) row.push_back(wing_.calcHingeTorque(s, k));
        row.push_back(w);
        row.push_back(tip[0]);
        row.push_back(tip[1]);
        row.push_back(tip[2]);
        for (int i = 0; i < spec_.numModes; ++i) row.push_back(i < eta.size() ? eta[i] : 0.0);
        row.push_back(strain);
        row.push_back(KE);
        row.push_back(E);
        row.push_back(ledger_.actuatorWork());
        row.push_back(ledger_.loadWork());
        row.push_back(ledger_.dampingLoss());
        row.push_back(ledger_.residual());
        row.push_back(constraintError);
        recorder_.addRow(row, t);
    }
    ++samples_;
    const double T = spec_.duration_s;
    while (nextProgress_ <= 20 && t >= T * nextProgress_ / 20.0 * (1 - 1e-12)) {
        char b[96];
        std::snprintf(b, sizeof b, "t = %.3f s of %.3f s", t, T);
        control_.progress("run", T * nextProgress_ / 20.0, T, b);
        ++nextProgress_;
    }
}

}  // namespace internal
}  // namespace flexfold

#include "flexfold/element/PlateValidity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace flexfold {

namespace {
// Fitted coefficient of the peak-deflection excess a (|w|/L)², and the grid
// over which |w| and the foreshortening are sampled (mapped coordinates, so
// the corners and the tip are included).
constexpr double kPeakErrorCoefficient = 1.03;
constexpr int kGrid = 13;
// The jump test: modes with ω Δt above this are not resolved by the checks'
// interval; a trapezoidal residual above kJumpRatio of the amplitude is a jump.
constexpr double kResolvedPhase = 0.5;
constexpr double kJumpRatio = 0.25;

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}
// Two significant digits, for the peak errors the limits stand for.
std::string num2(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2g", v);
    return b;
}
}  // namespace

const char* toString(PlateValidityVerdict v) {
    switch (v) {
        case PlateValidityVerdict::Valid:
            return "valid";
        case PlateValidityVerdict::Degraded:
            return "degraded";
        case PlateValidityVerdict::Invalid:
            return "invalid";
    }
    return "?";
}

void PlateValidityLimits::validate() const {
    auto positive = [](const char* name, double v) {
        if (!(std::isfinite(v) && v > 0))
            throw std::invalid_argument(std::string("PlateValidityLimits: ") + name + " = " +
                                        num(v) + " must be finite and > 0");
    };
    positive("validDeflectionRatio", validDeflectionRatio);
    positive("invalidDeflectionRatio", invalidDeflectionRatio);
    positive("degradedConstraintRatio", degradedConstraintRatio);
    positive("invalidConstraintRatio", invalidConstraintRatio);
    if (!(validDeflectionRatio < invalidDeflectionRatio))
        throw std::invalid_argument(
            "PlateValidityLimits: validDeflectionRatio = " + num(validDeflectionRatio) +
            " must be below invalidDeflectionRatio = " + num(invalidDeflectionRatio));
    positive("degradedLinearFrequencyError", degradedLinearFrequencyError);
    positive("invalidLinearFrequencyError", invalidLinearFrequencyError);
    if (!(degradedLinearFrequencyError < invalidLinearFrequencyError))
        throw std::invalid_argument(
            "PlateValidityLimits: degradedLinearFrequencyError = " +
            num(degradedLinearFrequencyError) +
            " must be below invalidLinearFrequencyError = " + num(invalidLinearFrequencyError));
    if (!(degradedConstraintRatio < invalidConstraintRatio))
        throw std::invalid_argument(
            "PlateValidityLimits: degradedConstraintRatio = " + num(degradedConstraintRatio) +
            " must be below invalidConstraintRatio = " + num(invalidConstraintRatio));
}

PlateValidityMonitor::PlateValidityMonitor(const FlexiblePlate& plate,
                                           const PlateValidityLimits& limits)
    : plate_(&plate), limits_(limits) {
    limits.validate();
    const PlateModel& model = plate.getPlateModel();
    const Planform& pf = model.getPlanform();
    span_ = pf.span_m;
    n_ = plate.getNumModes();
    if (n_ == 0) return;
    np_ = kGrid * kGrid;
    phi_.resize(size_t(np_) * n_);
    std::vector<FieldValue> fv(n_);
    std::vector<double> px(np_), py(np_);
    maxPhi_.assign(size_t(n_), 0.0);
    double maxPhi1 = 0;
    for (int iv = 0; iv < kGrid; ++iv)
        for (int iu = 0; iu < kGrid; ++iu) {
            const int p = iv * kGrid + iu;
            pf.mapToPlane(double(iu) / (kGrid - 1), double(iv) / (kGrid - 1), px[p], py[p]);
            model.evalModes(n_, px[p], py[p], fv.data());
            for (int i = 0; i < n_; ++i) {
                phi_[size_t(p) * n_ + i] = fv[i].w;
                maxPhi_[size_t(i)] = std::max(maxPhi_[size_t(i)], std::abs(fv[i].w));
            }
            maxPhi1 = std::max(maxPhi1, std::abs(fv[0].w));
        }
    const double w1 = model.getNaturalFrequency_rad_s(0);
    energyScale_ = 0.5 * w1 * w1 * span_ * span_ / (maxPhi1 * maxPhi1);
    omega_.resize(size_t(n_));
    for (int i = 0; i < n_; ++i) omega_[size_t(i)] = model.getNaturalFrequency_rad_s(i);
    // The first mode's integrals of the rotating-frame stiffness K_Ω
    // (docs/theory.md 1.5), for the linear fidelity's missing stiffening.
    const ModalData md = model.calcModalData(n_);
    f2_ = md.F[2](0, 0);
    f34_ = md.F[3](0, 0) + md.F[4](0, 0);
    f5_ = md.F[5](0, 0);
    m11_ = md.Mff(0, 0);
    k11_ = md.K(0, 0);
    if (plate.getFidelity() == Fidelity::Nonlinear) {
        // Mode 1 at the valid limit: η₁ max|φ₁| = validDeflectionRatio L.
        const double eta1 = limits_.validDeflectionRatio * span_ / maxPhi1;
        for (int p = 0; p < np_; ++p) {
            double h1 = 0, h2 = 0;
            model.evalH(1, px[p], py[p], &h1, &h2);
            const double ux = 0.5 * eta1 * eta1 * h1, uy = 0.5 * eta1 * eta1 * h2;
            uRef_ = std::max(uRef_, std::sqrt(ux * ux + uy * uy));
        }
    }
}

PlateValidity PlateValidityMonitor::check(const SimTK::State& state,
                                          const PlateValidity* previous) const {
    // Below Model the plate's coordinates are not known: a verdict would be
    // made up (it used to say "valid"). The rate checks need Velocity and are
    // made only when the State is realized that far.
    if (state.getSystemStage() < SimTK::Stage::Model)
        throw std::logic_error(
            std::string("PlateValidityMonitor::check: the State is realized only to ") +
            state.getSystemStage().getName() +
            " stage; realize it to Model at least (Velocity for the checks that use rates)");
    PlateValidity v;
    v.time_s = state.getTime();
    if (n_ == 0) {
        plate_->getModalAmplitudes(state);  // the same state checks as the other fidelities
        v.message = "rigid plate: no elastic coordinates";
        return v;
    }
    if (previous && previous->eta.size() != size_t(n_))
        throw std::invalid_argument("PlateValidityMonitor::check: the previous check holds " +
                                    std::to_string(previous->eta.size()) +
                                    " modal amplitudes, this plate has " + std::to_string(n_) +
                                    " modes (a check of another plate?)");
    const SimTK::Vector eta = plate_->getModalAmplitudes(state);
    v.eta.assign(&eta[0], &eta[0] + n_);
    bool finite = true;
    for (int i = 0; i < n_; ++i) finite = finite && std::isfinite(eta[i]);
    double wmax = 0;
    for (int p = 0; p < np_ && finite; ++p) {
        double w = 0;
        for (int i = 0; i < n_; ++i) w += phi_[size_t(p) * n_ + i] * eta[i];
        wmax = std::max(wmax, std::abs(w));
    }
    v.maxDeflection_m = wmax;
    v.deflectionRatio = wmax / span_;
    v.strainEnergy_J = plate_->calcStrainEnergy(state);
    v.energyDeflectionRatio = std::sqrt(std::max(0.0, v.strainEnergy_J) / energyScale_);
    if (finite && v.strainEnergy_J > 0 && n_ > 1) {
        // The first mode's own strain energy (Ritz modes: K diagonal).
        const double V1 = 0.5 * k11_ * eta[0] * eta[0];
        v.higherModeEnergyFraction = std::clamp(1 - V1 / v.strainEnergy_J, 0.0, 1.0);
    }
    v.constraintError_m = plate_->calcConstraintError(state);
    v.constraintErrorRatio = uRef_ > 0 ? v.constraintError_m / uRef_ : 0;
    const double r = std::max(v.deflectionRatio, v.energyDeflectionRatio);
    if (plate_->getFidelity() == Fidelity::Nonlinear)
        v.estimatedPeakError = kPeakErrorCoefficient * r * r;

    if (state.getSystemStage() >= SimTK::Stage::Velocity) {
        v.etaDot.resize(size_t(n_));
        plate_->getModalRates(state, v.etaDot.data());
        const SimTK::MobilizedBody& F = plate_->getFrame();
        const SimTK::Vec3 w = ~F.getBodyRotation(state) * F.getBodyAngularVelocity(state);
        v.spinChecked = true;
        v.w_FF = w;
        const double wx2 = w[0] * w[0], wy2 = w[1] * w[1], wz2 = w[2] * w[2];
        const double O2 = wx2 + wy2 + wz2;
        const double kOmegaNl = (-2 * (wy2 + wz2) * f2_ - 2 * (wx2 + wz2) * f5_ +
                                 2 * w[0] * w[1] * f34_ - (wx2 + wy2) * m11_) /
                                m11_;
        const double kOmegaLin = -(wx2 + wy2);
        const double w0sq = k11_ / m11_;
        v.spinRate_rad_s = std::sqrt(O2);
        v.firstFrequency_rad_s = std::sqrt(w0sq);
        v.spinSlopeNonlinear = O2 > 0 ? kOmegaNl / O2 : 0;
        v.spinSlopeLinear = O2 > 0 ? kOmegaLin / O2 : 0;
        const double wNl2 = w0sq + kOmegaNl, wLin2 = w0sq + kOmegaLin;
        if (wNl2 > 0)
            v.linearFrequencyError =
                std::abs(std::sqrt(std::max(0.0, wLin2)) - std::sqrt(wNl2)) / std::sqrt(wNl2);
        else
            v.linearFrequencyError = wLin2 > 0 ? 1 : 0;
        if (wLin2 <= 0 && wNl2 > 0) v.linearFrequencyError = 1;
    } else {
        v.etaDot.assign(size_t(n_), 0.0);
    }

    if (previous && previous->etaDot.size() == size_t(n_)) {
        v.previousTime_s = previous->time_s;
        const double dt = v.time_s - previous->time_s;
        for (int i = 0; i < n_ && finite; ++i) {
            const double om = omega_[size_t(i)];
            if (!(dt >= 0) || om * dt > kResolvedPhase) continue;
            const double e0 = previous->eta[size_t(i)], d0 = previous->etaDot[size_t(i)];
            const double e1 = eta[i], d1 = v.etaDot[size_t(i)];
            const double residual = std::abs(e1 - e0 - 0.5 * (d0 + d1) * dt);
            const double amp = std::max(std::hypot(e0, d0 / om), std::hypot(e1, d1 / om));
            // An absolute floor: 1e-6 of the span as a deflection of mode i.
            const double floor = 1e-6 * span_ / maxPhi_[size_t(i)];
            if (residual <= floor) continue;
            v.jumpRatio = std::max(v.jumpRatio, residual / std::max(amp, floor));
        }
        v.coordinatesJumped = v.jumpRatio > kJumpRatio;
    }
    return classify(v);
}

PlateValidity PlateValidityMonitor::classify(const PlateValidity& measured,
                                             double limitScale) const {
    if (!(std::isfinite(limitScale) && limitScale > 0))
        throw std::invalid_argument("PlateValidityMonitor::classify: limitScale = " +
                                    num(limitScale) + " must be finite and > 0");
    PlateValidity v = measured;
    v.verdict = PlateValidityVerdict::Valid;
    if (n_ == 0) {
        v.message = "rigid plate: no elastic coordinates";
        return v;
    }
    const PlateValidityLimits& L = limits_;
    const double validR = limitScale * L.validDeflectionRatio;
    const double invalidR = limitScale * L.invalidDeflectionRatio;
    const double degradedC = limitScale * L.degradedConstraintRatio;
    const double invalidC = limitScale * L.invalidConstraintRatio;
    const double degradedF = limitScale * L.degradedLinearFrequencyError;
    const double invalidF = limitScale * L.invalidLinearFrequencyError;
    const bool nonlinear = plate_->getFidelity() == Fidelity::Nonlinear;
    const bool linear = plate_->getFidelity() == Fidelity::Linear;
    const double r = std::max(v.deflectionRatio, v.energyDeflectionRatio);
    bool finite = std::isfinite(r) && std::isfinite(v.constraintError_m) &&
                  std::isfinite(v.linearFrequencyError);
    for (double e : v.eta) finite = finite && std::isfinite(e);

    const std::string scaleNote =
        limitScale == 1 ? std::string() : " (limits x " + num(limitScale) + ")";
    const std::string where = "plate deflection " + num(100 * v.deflectionRatio) +
                              " % of the span (strain energy " + num(v.strainEnergy_J) +
                              " J, as a first-mode deflection " +
                              num(100 * v.energyDeflectionRatio) + " %)";
    auto peak = [](double ratio) { return num2(100 * kPeakErrorCoefficient * ratio * ratio); };
    const std::string range =
        "the second-order foreshortening's error against the geometrically exact deflection is " +
        peak(validR) + " % at a deflection of " + num(100 * validR) + " % of the span and " +
        peak(invalidR) + " % at " + num(100 * invalidR) + " %" + scaleNote +
        " (docs/reference-models.md 5.1: an accuracy limit of the theory, not a deflection "
        "limit of the plate)" +
        (linear ? "; the linear fidelity, without foreshortening, is held to the same limits"
                : std::string());
    const std::string constraint = "foreshortening constraint error " + num(v.constraintError_m) +
                                   " m = " + num(100 * v.constraintErrorRatio) +
                                   " % of the foreshortening at the valid limit (" + num(uRef_) +
                                   " m)";
    const std::string spin =
        "linear fidelity in a frame turning at Ω = " + num(v.spinRate_rad_s) + " rad/s (w_FF = (" +
        num(v.w_FF[0]) + ", " + num(v.w_FF[1]) + ", " + num(v.w_FF[2]) +
        ") rad/s) = " + num(v.spinRate_rad_s / v.firstFrequency_rad_s) +
        " ω₁ (ω₁ = " + num(v.firstFrequency_rad_s) +
        " rad/s at rest): its first frequency, from the rotating-frame stiffness ω₁² + k Ω² "
        "(docs/theory.md 1.5), has only the centrifugal softening k_lin = " +
        num(v.spinSlopeLinear) +
        " and misses the stiffening of the nonlinear theory, k_nl = " + num(v.spinSlopeNonlinear) +
        ": " + num(100 * v.linearFrequencyError) + " % off (limit " + num(100 * degradedF) + " %" +
        scaleNote + "); use the nonlinear fidelity";
    // Why a deflection is large: what the measures tell apart.
    std::string cause;
    if (v.coordinatesJumped)
        cause = "; the plate's coordinates jumped between t = " + num(v.previousTime_s) +
                " s and " + num(v.time_s) + " s by " + num(v.jumpRatio) +
                " x their amplitude, which their rates do not explain: were the plate's q set "
                "directly? Use setModalAmplitudes, or skip the plate's coordinates "
                "(FlexiblePlate::ownsQ)";
    else if (v.higherModeEnergyFraction > 0.5 && v.energyDeflectionRatio > 1.5 * v.deflectionRatio)
        cause = "; " + num(100 * v.higherModeEnergyFraction) +
                " % of the strain energy is in the modes above the first, whose deflection it "
                "hardly shows: typically energy an integrator at too loose an accuracy put "
                "there (tighten the accuracy, or retain fewer modes)";

    if (!finite) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = "plate state is not finite (the integration diverged)";
    } else if (r > invalidR) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = where + ": far outside the theory's range; " + range + cause;
    } else if (v.constraintErrorRatio > invalidC) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = constraint + scaleNote +
                    ": the state violates the foreshortening; project it "
                    "(System::project) or tighten the integrator's constraint tolerance";
    } else if (linear && v.spinChecked && v.linearFrequencyError > invalidF) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = spin;
    } else if (r > validR) {
        v.verdict = PlateValidityVerdict::Degraded;
        v.message = where + ": " + range +
                    (nonlinear ? "; estimated peak error " + num(100 * v.estimatedPeakError) + " %"
                               : std::string()) +
                    cause;
    } else if (v.constraintErrorRatio > degradedC) {
        v.verdict = PlateValidityVerdict::Degraded;
        v.message = constraint + scaleNote + ": tighten the integrator's constraint tolerance";
    } else if (linear && v.spinChecked && v.linearFrequencyError > degradedF) {
        v.verdict = PlateValidityVerdict::Degraded;
        v.message = spin;
    } else {
        v.message = where + ": within the range where " + range;
        if (linear && v.spinChecked && v.spinRate_rad_s > 0)
            v.message += "; missing spin stiffening " + num(100 * v.linearFrequencyError) +
                         " % of the first frequency at Ω = " + num(v.spinRate_rad_s) + " rad/s";
    }
    return v;
}

const PlateValidity& PlateValidityMonitor::worse(const PlateValidity& a, const PlateValidity& b) {
    if (a.verdict != b.verdict) return int(a.verdict) > int(b.verdict) ? a : b;
    const double ra = std::max(a.deflectionRatio, a.energyDeflectionRatio);
    const double rb = std::max(b.deflectionRatio, b.energyDeflectionRatio);
    return rb > ra ? b : a;
}

}  // namespace flexfold

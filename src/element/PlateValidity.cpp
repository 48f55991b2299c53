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

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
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
    double maxPhi1 = 0;
    for (int iv = 0; iv < kGrid; ++iv)
        for (int iu = 0; iu < kGrid; ++iu) {
            const int p = iv * kGrid + iu;
            pf.mapToPlane(double(iu) / (kGrid - 1), double(iv) / (kGrid - 1), px[p], py[p]);
            model.evalModes(n_, px[p], py[p], fv.data());
            for (int i = 0; i < n_; ++i) phi_[size_t(p) * n_ + i] = fv[i].w;
            maxPhi1 = std::max(maxPhi1, std::abs(fv[0].w));
        }
    const double w1 = model.getNaturalFrequency_rad_s(0);
    energyScale_ = 0.5 * w1 * w1 * span_ * span_ / (maxPhi1 * maxPhi1);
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

PlateValidity PlateValidityMonitor::check(const SimTK::State& state) const {
    PlateValidity v;
    if (n_ == 0) {
        plate_->getModalAmplitudes(state);  // the same state checks as the other fidelities
        v.message = "rigid plate: no elastic coordinates";
        return v;
    }
    const SimTK::Vector eta = plate_->getModalAmplitudes(state);
    double wmax = 0;
    bool finite = true;
    for (int i = 0; i < n_; ++i) finite = finite && std::isfinite(eta[i]);
    for (int p = 0; p < np_ && finite; ++p) {
        double w = 0;
        for (int i = 0; i < n_; ++i) w += phi_[size_t(p) * n_ + i] * eta[i];
        wmax = std::max(wmax, std::abs(w));
    }
    v.maxDeflection_m = wmax;
    v.deflectionRatio = wmax / span_;
    v.strainEnergy_J = plate_->calcStrainEnergy(state);
    v.energyDeflectionRatio = std::sqrt(std::max(0.0, v.strainEnergy_J) / energyScale_);
    v.constraintError_m = plate_->calcConstraintError(state);
    v.constraintErrorRatio = uRef_ > 0 ? v.constraintError_m / uRef_ : 0;
    const double r = std::max(v.deflectionRatio, v.energyDeflectionRatio);
    const bool nonlinear = plate_->getFidelity() == Fidelity::Nonlinear;
    if (nonlinear) v.estimatedPeakError = kPeakErrorCoefficient * r * r;
    finite = finite && std::isfinite(r) && std::isfinite(v.constraintError_m);

    const PlateValidityLimits& L = limits_;
    const std::string where = "plate deflection " + num(100 * v.deflectionRatio) +
                              " % of the span (strain energy " + num(v.strainEnergy_J) +
                              " J, as a first-mode deflection " +
                              num(100 * v.energyDeflectionRatio) + " %)";
    const std::string range = "the second-order theory holds to 1 % up to " +
                              num(100 * L.validDeflectionRatio) + " % and to 10 % up to " +
                              num(100 * L.invalidDeflectionRatio) +
                              " % (docs/reference-models.md 5.1)";
    const std::string constraint = "foreshortening constraint error " + num(v.constraintError_m) +
                                   " m = " + num(100 * v.constraintErrorRatio) +
                                   " % of the foreshortening at the valid limit (" + num(uRef_) +
                                   " m)";
    if (!finite) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = "plate state is not finite (the integration diverged)";
    } else if (r > L.invalidDeflectionRatio) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = where + ": far outside the theory's range, " + range +
                    "; the plate's q were probably set directly (use setModalAmplitudes or "
                    "skip the plate's coordinates, FlexiblePlate::ownsQ)";
    } else if (v.constraintErrorRatio > L.invalidConstraintRatio) {
        v.verdict = PlateValidityVerdict::Invalid;
        v.message = constraint +
                    ": the state violates the foreshortening; project it "
                    "(System::project) or tighten the constraint tolerance";
    } else if (r > L.validDeflectionRatio) {
        v.verdict = PlateValidityVerdict::Degraded;
        v.message = where + ": " + range +
                    (nonlinear ? "; estimated peak error " + num(100 * v.estimatedPeakError) + " %"
                               : std::string("; the linear fidelity has no foreshortening"));
    } else if (v.constraintErrorRatio > L.degradedConstraintRatio) {
        v.verdict = PlateValidityVerdict::Degraded;
        v.message = constraint + ": tighten the integrator's constraint tolerance";
    } else {
        v.message = where + ": within the 1 % range of the second-order theory";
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

#include "flexfold/render/PlateSurface.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexfold {

PlateSurfaceSource::PlateSurfaceSource(const FlexiblePlate& plate, int nu, int nv,
                                       PlateColoring coloring, bool showUndeformedOutline)
    : plate_(plate), nu_(nu), nv_(nv), coloring_(coloring), outline_(showUndeformedOutline) {
    if (nu < 2 || nv < 2 || nu > 1000 || nv > 1000)
        throw std::invalid_argument("PlateSurfaceSource: grid " + std::to_string(nu) + " x " +
                                    std::to_string(nv) +
                                    " is outside the allowed range [2, 1000] per side");
    const PlateModel& model = plate.getPlateModel();
    const int n = plate.getNumModes();
    x_.resize(size_t(nu) * nv);
    y_.resize(size_t(nu) * nv);
    modes_.resize(size_t(nu) * nv * n);
    for (int iv = 0; iv < nv; ++iv)
        for (int iu = 0; iu < nu; ++iu) {
            const int p = iv * nu + iu;
            model.getPlanform().mapToPlane(double(iu) / (nu - 1), double(iv) / (nv - 1), x_[p],
                                           y_[p]);
            if (n > 0) model.evalModes(n, x_[p], y_[p], &modes_[size_t(p) * n]);
        }
}

void PlateSurfaceSource::appendSurfaces(const SimTK::State& state,
                                        std::vector<ShadedSurface>& surfaces) const {
    std::vector<SimTK::Vec3> points;
    std::vector<double> w;
    // calcSurfaceGrid orders points u fastest (row-major in v), as makeGridSurface expects.
    plate_.calcSurfaceGrid(state, nu_, nv_, points, w);
    const SimTK::Transform& X_GF = plate_.getFrame().getBodyTransform(state);
    if (scale_ != 1.0) {
        for (size_t p = 0; p < points.size(); ++p) {
            const SimTK::Vec3 p0 = X_GF * SimTK::Vec3(x_[p], y_[p], 0);
            points[p] = p0 + scale_ * (points[p] - p0);
        }
    }
    if (coloring_ == PlateColoring::StrainEnergyDensity) {
        const SimTK::Vector eta = plate_.getModalAmplitudes(state);
        const int n = eta.size();
        const Material& mat = plate_.getPlateModel().getMaterial();
        const double D = mat.flexuralRigidity(), nu = mat.poissonRatio;
        for (size_t p = 0; p < w.size(); ++p) {
            double kxx = 0, kyy = 0, kxy = 0;
            for (int i = 0; i < n; ++i) {
                const FieldValue& f = modes_[p * n + i];
                kxx += f.wxx * eta[i];
                kyy += f.wyy * eta[i];
                kxy += f.wxy * eta[i];
            }
            w[p] = 0.5 * D * ((kxx + kyy) * (kxx + kyy) - 2 * (1 - nu) * (kxx * kyy - kxy * kxy));
        }
    }
    surfaces.push_back(makeGridSurface(nu_, nv_, points, w));
    if (outline_) {
        // The undeformed plate's border, on the (moving) floating frame.
        ShadedSurface o;
        auto add = [&](int p) {
            o.vertices_G.push_back(X_GF * SimTK::Vec3(x_[p], y_[p], 0));
            return int(o.vertices_G.size()) - 1;
        };
        std::vector<int> border;
        for (int iu = 0; iu < nu_; ++iu) border.push_back(add(iu));
        for (int iv = 1; iv < nv_; ++iv) border.push_back(add(iv * nu_ + nu_ - 1));
        for (int iu = nu_ - 2; iu >= 0; --iu) border.push_back(add((nv_ - 1) * nu_ + iu));
        for (int iv = nv_ - 2; iv >= 1; --iv) border.push_back(add(iv * nu_));
        for (size_t k = 0; k < border.size(); ++k)
            o.outlineEdges.push_back({border[k], border[(k + 1) % border.size()]});
        surfaces.push_back(std::move(o));
    }
}

PlateSurfaceSource& PlateSurfaceSource::setDeformationScale(double k) {
    if (!(k > 0) || !std::isfinite(k)) {
        char b[64];
        std::snprintf(b, sizeof b, "%g", k);
        throw std::invalid_argument(std::string("PlateSurfaceSource::setDeformationScale: scale ") +
                                    b + " is outside the allowed range (0, inf)");
    }
    scale_ = k;
    return *this;
}

std::string PlateSurfaceSource::formatDeformationScale(double k) {
    if (k == 1.0) return "";
    char b[64];
    std::snprintf(b, sizeof b, "deformation x %g", k);
    return b;
}

}  // namespace flexfold

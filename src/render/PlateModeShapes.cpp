#include "flexfold/render/PlateModeShapes.h"

#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateSurface.h"

#include "SimTKsimbody.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace flexfold {

void checkModeImageSize(int width_px, int height_px, const std::string& what) {
    if (width_px < 16 || width_px > 8192 || height_px < 16 || height_px > 8192)
        throw std::invalid_argument(what + " " + std::to_string(width_px) + "x" +
                                    std::to_string(height_px) +
                                    " is outside the allowed range 16..8192 per side");
}

void PlateModeShapeImagesOptions::validate(const PlateModel& model) const {
    checkModeImageSize(width_px, height_px, "image size");
    const int most = std::min(12, model.getNumModes());
    if (numModes < 1 || numModes > most)
        throw std::invalid_argument("mode count " + std::to_string(numModes) +
                                    " is outside the allowed range 1.." + std::to_string(most));
    if (!(amplitudeFraction > 0 && amplitudeFraction <= 1))
        throw std::invalid_argument("mode amplitude fraction " + std::to_string(amplitudeFraction) +
                                    " is outside (0, 1]");
}

PlateModeShapeImages renderPlateModeShapes(const std::shared_ptr<const PlateModel>& model,
                                           const std::string& outDir,
                                           const PlateModeShapeImagesOptions& o,
                                           const std::function<void(const std::string&)>& written) {
    if (!model) throw std::invalid_argument("renderPlateModeShapes: no plate model");
    o.validate(*model);
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    matter.setShowDefaultGeometry(false);
    SimTK::MobilizedBody::Weld root(matter.Ground(), SimTK::Body::Rigid(SimTK::MassProperties(
                                                         1, SimTK::Vec3(0), SimTK::Inertia(1))));
    FlexiblePlateOptions po;
    po.fidelity = Fidelity::Linear;
    po.numModes = o.numModes;
    FlexiblePlate plate(forces, root, model, po);
    SimTK::State s = system.realizeTopology();
    system.realize(s, SimTK::Stage::Position);

    std::filesystem::create_directories(outDir);
    OffscreenRenderer renderer(o.width_px, o.height_px, 3);
    renderer.addSurfaceSource(std::make_shared<PlateSurfaceSource>(plate, 41, 25));
    renderer.setCamera(Camera::isometric());
    PlateModeShapeImages out;
    const double span = model->getPlanform().span_m;
    for (int i = 0; i < o.numModes; ++i) {
        double wmax = 0;
        for (int iu = 0; iu <= 20; ++iu)
            for (int iv = 0; iv <= 20; ++iv) {
                double x, y;
                model->getPlanform().mapToPlane(iu / 20.0, iv / 20.0, x, y);
                wmax = std::max(wmax, std::abs(model->evalMode(i, x, y).w));
            }
        SimTK::Vector eta(o.numModes, 0.0);
        eta[i] = o.amplitudeFraction * span / wmax;
        plate.setModalAmplitudes(s, eta);
        system.realize(s, SimTK::Stage::Position);
        char caption[128];
        std::snprintf(caption, sizeof caption, "mode %d: %.2f Hz, lambda %.3f", i + 1,
                      model->getNaturalFrequency_Hz(i), model->getLambda(i));
        renderer.setCaption(caption);
        const std::string path = outDir + "/mode_" + std::to_string(i + 1) + ".png";
        renderer.renderToPng(system, s, path);
        out.modePaths.push_back(path);
        if (written) written(path);
    }
    out.contactSheet = outDir + "/modes.png";
    makeContactSheet(out.modePaths, std::min(o.numModes, 2), o.width_px / 2, out.contactSheet);
    return out;
}

}  // namespace flexfold

// `flexfold render-modes MODEL.toml --out DIR [--modes N] [--size WxH]`: draws
// the plate's first Ritz mode shapes through the Simbody element (the plate on
// a welded root, each mode set as the modal amplitude) with the OSMesa
// renderer, one PNG per mode plus a contact sheet.
#include "cli/Commands.h"

#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/io/ModelFile.h"

#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateSurface.h"
#endif

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace flexfold {
namespace cli {
namespace {

struct RenderModesArgs {
    std::string modelFile, outDir = "renders/modes";
    int modes = 4, width = 480, height = 360;
};

void runRenderModes(const RenderModesArgs& a) {
#ifndef FLEXFOLD_HAVE_RENDER
    (void)a;
    throw std::runtime_error(
        "render-modes: this flexfold was built without the renderer (FLEXFOLD_BUILD_RENDER=OFF)");
#else
    if (a.width < 16 || a.width > 8192 || a.height < 16 || a.height > 8192)
        throw std::invalid_argument("render-modes: image size " + std::to_string(a.width) + "x" +
                                    std::to_string(a.height) +
                                    " is outside the allowed range 16..8192 per side");
    const PlateModelSpec spec = loadPlateModelFile(a.modelFile);
    auto model = std::make_shared<PlateModel>(spec.planform, spec.material, spec.options);
    if (a.modes < 1 || a.modes > std::min(12, model->getNumModes()))
        throw std::invalid_argument("render-modes: --modes " + std::to_string(a.modes) +
                                    " is outside the allowed range 1.." +
                                    std::to_string(std::min(12, model->getNumModes())));
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    matter.setShowDefaultGeometry(false);
    SimTK::MobilizedBody::Weld root(matter.Ground(), SimTK::Body::Rigid(SimTK::MassProperties(
                                                         1, SimTK::Vec3(0), SimTK::Inertia(1))));
    FlexiblePlateOptions o;
    o.fidelity = Fidelity::Linear;
    o.numModes = a.modes;
    FlexiblePlate plate(forces, root, model, o);
    SimTK::State s = system.realizeTopology();
    system.realize(s, SimTK::Stage::Position);

    std::filesystem::create_directories(a.outDir);
    OffscreenRenderer renderer(a.width, a.height, 3);
    renderer.addSurfaceSource(std::make_shared<PlateSurfaceSource>(plate, 41, 25));
    renderer.setCamera(Camera::isometric());
    std::vector<std::string> frames;
    const double span = spec.planform.span_m;
    for (int i = 0; i < a.modes; ++i) {
        // Scale the mode so that its largest deflection is 15% of the span.
        double wmax = 0;
        for (int iu = 0; iu <= 20; ++iu)
            for (int iv = 0; iv <= 20; ++iv) {
                double x, y;
                model->getPlanform().mapToPlane(iu / 20.0, iv / 20.0, x, y);
                wmax = std::max(wmax, std::abs(model->evalMode(i, x, y).w));
            }
        SimTK::Vector eta(a.modes, 0.0);
        eta[i] = 0.15 * span / wmax;
        plate.setModalAmplitudes(s, eta);
        system.realize(s, SimTK::Stage::Position);
        char caption[128];
        std::snprintf(caption, sizeof caption, "mode %d: %.2f Hz, lambda %.3f", i + 1,
                      model->getNaturalFrequency_Hz(i), model->getLambda(i));
        renderer.setCaption(caption);
        const std::string path = a.outDir + "/mode_" + std::to_string(i + 1) + ".png";
        renderer.renderToPng(system, s, path);
        frames.push_back(path);
        std::cerr << "render-modes: wrote " << path << "\n";
    }
    makeContactSheet(frames, std::min(a.modes, 2), a.width / 2, a.outDir + "/modes.png");
    std::cout << "render-modes: " << a.modes << " mode shapes and the contact sheet " << a.outDir
              << "/modes.png\n";
#endif
}

void addRenderModesCommand(CLI::App& app) {
    auto args = std::make_shared<RenderModesArgs>();
    CLI::App* sub = app.add_subcommand("render-modes",
                                       "Render the plate's Ritz mode shapes (headless, OSMesa)");
    sub->add_option("model", args->modelFile, "Plate model file (TOML)")->required();
    sub->add_option("--out", args->outDir, "Output folder")->capture_default_str();
    sub->add_option("--modes", args->modes, "Number of modes (1..12)")->capture_default_str();
    sub->add_option("--width", args->width, "Image width [px]")->capture_default_str();
    sub->add_option("--height", args->height, "Image height [px]")->capture_default_str();
    sub->callback([args] { runRenderModes(*args); });
}

const CommandRegistration registerRenderModes("render-modes", &addRenderModesCommand);

}  // namespace
}  // namespace cli
}  // namespace flexfold

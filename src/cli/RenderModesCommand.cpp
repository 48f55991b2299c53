// `flexfold render-modes MODEL.toml --out DIR [--modes N] [--width W] [--height H]`:
// the plate's first Ritz mode shapes, one PNG per mode plus a contact sheet
// (renderPlateModeShapes, flexfold/render/PlateModeShapes.h).
#include "cli/Commands.h"

#include "flexfold/io/ModelFile.h"

#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/PlateModeShapes.h"
#endif

#include <iostream>
#include <memory>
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
    PlateModeShapeImagesOptions o;
    o.numModes = a.modes;
    o.width_px = a.width;
    o.height_px = a.height;
    const PlateModelSpec spec = loadPlateModelFile(a.modelFile);
    auto model = std::make_shared<PlateModel>(spec.planform, spec.material, spec.options);
    PlateModeShapeImages images;
    try {
        images = renderPlateModeShapes(model, a.outDir, o, [](const std::string& path) {
            std::cerr << "render-modes: wrote " << path << "\n";
        });
    } catch (const std::invalid_argument& e) {  // the options, checked before anything is drawn
        throw std::invalid_argument(std::string("render-modes: ") + e.what());
    }
    std::cout << "render-modes: " << a.modes << " mode shapes and the contact sheet "
              << images.contactSheet << "\n";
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

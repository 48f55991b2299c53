#include "flexfold/scenes/ScenarioRenderer.h"

#include "flexfold/render/PlateCameras.h"
#include "flexfold/render/PlateSurface.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace flexfold {

namespace {

/** Screen text: the hinge angles and the tip deflection of the frame. */
class WingCaption : public SimTK::DecorationGenerator {
public:
    explicit WingCaption(const FoldingWing& wing) : wing_(wing) {}
    void generateDecorations(const SimTK::State& s,
                             SimTK::Array_<SimTK::DecorativeGeometry>& geometry) override {
        char b[160];
        const int n = wing_.getNumHinges();
        std::snprintf(b, sizeof b, "root %.1f deg  fold %.1f deg  tip w %+.3f mm",
                      wing_.getHingeAngle(s, 0) * 180 / SimTK::Pi,
                      wing_.getHingeAngle(s, n - 1) * 180 / SimTK::Pi,
                      1000 * wing_.calcTipDeflection(s));
        geometry.push_back(SimTK::DecorativeText(b).setIsScreenText(true));
    }

private:
    const FoldingWing& wing_;
};

// The ground grid below the wing, the colouring of w (in mm) and the
// background gradient of every scenario picture.
void setSceneStyle(OffscreenRenderer& renderer, const ScenarioFrames& f) {
    renderer.setBackgroundGradient(SimTK::Vec3(0.78, 0.83, 0.90), SimTK::Vec3(0.97, 0.97, 0.98));
    GroundGrid grid;
    grid.normalAxis = SimTK::ZAxis;
    grid.autoHeight = false;
    grid.height_m = -0.12;
    grid.spacing_m = 0.1;
    renderer.setGroundGrid(grid);
    ScalarColoring c;
    c.map = colorMapFromName(f.colorMap);
    if (f.colorRange_mm > 0) {
        c.range = ScalarColoring::Range::Fixed;
        c.fixedMin = -1e-3 * f.colorRange_mm;
        c.fixedMax = 1e-3 * f.colorRange_mm;
    }
    c.label = "w [mm]";
    c.labelScale = 1000;
    renderer.setScalarColoring(c);
    renderer.setAutomaticView(automaticViewFromName(f.automaticView));
}

}  // namespace

Camera makeScenarioCamera(const ScenarioSpec& sp, const FlexiblePlate& outerPlate) {
    if (sp.frames.camera != "fold")
        return cameraFromName(sp.frames.camera, &outerPlate, SimTK::ZAxis);
    // From behind the wing, inboard and above, looking at the wing's middle
    // (the right wing extends to the right of the image): the outer plate
    // faces the camera flat and folded. Auto-fit keeps the direction and
    // fits the distance.
    const FoldingWingFileSpec& w = sp.wing;
    const double span = w.innerPanels[0].planform.span_m + w.outerPlate.planform.span_m;
    const SimTK::Vec3 target(0.5 * span, -0.4 * w.innerPanels[0].planform.rootChord_m, 0.05 * span);
    const SimTK::Vec3 dir(-0.45, -1.25, 0.65);
    Camera cam =
        Camera::lookAt(target + dir * span, target, SimTK::Vec3(0, 0, 1), 28 * SimTK::Pi / 180);
    cam.setAutoFit(true).setFitMargin(1.15);
    return cam.setUpAxis(SimTK::ZAxis);
}

ScenarioRenderer::ScenarioRenderer(ScenarioRun& run, const std::string& framesDir,
                                   const std::string& name)
    : name_(name) {
    // The frame reporter is part of the System's topology: added after the
    // run has taken its initial state, it would invalidate that state.
    if (run.getSystem().systemTopologyHasBeenRealized())
        throw std::logic_error(
            "ScenarioRenderer: make it before the run takes its initial state "
            "(ScenarioRun::getInitialState or run), which fixes the System's reporters");
    const ScenarioSpec& spec = run.getSpec();
    const ScenarioFrames& f = spec.frames;
    fps_ = f.fps;
    width_px_ = f.width_px;
    renderer_ = std::make_shared<OffscreenRenderer>(f.width_px, f.height_px, f.antialiasing);
    const FlexiblePlate& plate = run.getWing().getOuterPlate();
    renderer_->setCamera(makeScenarioCamera(spec, plate));
    setSceneStyle(*renderer_, f);
    auto surface = std::make_shared<PlateSurfaceSource>(plate, 41, 25);
    surface->setDeformationScale(f.deformationScale);
    renderer_->addSurfaceSource(surface);
    renderer_->addDecorationGenerator(std::make_shared<WingCaption>(run.getWing()));
    auto* reporter = new FrameReporter(run.getSystem(), renderer_, framesDir, 1.0 / f.fps);
    run.updSystem().addEventReporter(reporter);  // the System adopts it
    reporter_ = reporter;
    const std::string scaleNote = PlateSurfaceSource::formatDeformationScale(f.deformationScale);
    if (f.timeCaption)
        reporter_->setTimeCaption(name + "  " + std::string(toString(spec.fidelity)) +
                                  "  t = %.2f s" + (scaleNote.empty() ? "" : "  " + scaleNote));
    else if (!scaleNote.empty())
        renderer_->setCaption(scaleNote);
}

void ScenarioRenderer::drawFrame(const SimTK::State& state) const {
    reporter_->handleEvent(state);
}

int ScenarioRenderer::getNumFrames() const {
    return reporter_->getNumFrames();
}
std::vector<std::string> ScenarioRenderer::getFramePaths() const {
    return reporter_->getFramePaths();
}
const std::string& ScenarioRenderer::getFolder() const {
    return reporter_->getFolder();
}

ScenarioRenderOutputs ScenarioRenderer::getOutputs() const {
    ScenarioRenderOutputs o;
    o.frames = getNumFrames();
    o.framesFolder = getFolder();
    return o;
}

void ScenarioRenderer::assemble(const std::string& outDir, ScenarioRenderOutputs& outputs,
                                std::ostream& log) const {
    if (getNumFrames() == 0)
        throw std::invalid_argument("ScenarioRenderer::assemble: no frame was drawn in " +
                                    getFolder());
    const std::string mp4 = outDir + "/" + name_ + ".mp4", gif = outDir + "/" + name_ + ".gif";
    if (assembleVideo(getFolder(), fps_, mp4, gif, log)) {
        outputs.videoMp4 = mp4;
        outputs.videoGif = gif;
    }
    const std::string sheet = outDir + "/contact-sheet.png";
    makeRunContactSheet(getFramePaths(), width_px_, sheet);
    outputs.contactSheet = sheet;
}

}  // namespace flexfold

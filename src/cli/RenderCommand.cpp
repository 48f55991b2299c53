// `flexfold render --scenario FILE --out renders/NAME [--fidelity F] [--camera C]
// [--deformation-scale K]`: runs a folding-wing scenario and renders it:
// frames (DIR/frames/), MP4 and GIF (ffmpeg, when installed) and a contact
// sheet, besides the run's CSV and summary. The same as `flexfold run FILE
// --out DIR`, with the frames on even when the scenario's [frames] table says
// enabled = false.
#include "cli/Commands.h"
#include "cli/ScenarioCommand.h"

#include <memory>
#include <string>

namespace flexfold {
namespace cli {

namespace {

void addRenderCommand(CLI::App& app) {
    auto args = std::make_shared<ScenarioCommandArgs>();
    args->forceRender = true;
    CLI::App* sub = app.add_subcommand(
        "render", "Render a folding-wing scenario headless (frames, MP4, GIF, contact sheet)");
    sub->add_option("--scenario", args->scenarioFile, "Scenario file (TOML)")->required();
    sub->add_option("--out", args->outDir, "Output folder, e.g. renders/NAME")->required();
    sub->add_option("--fidelity", args->fidelity,
                    "Override the file's fidelity: rigid, linear or nonlinear");
    addFrameOptions(*sub, *args);
    sub->callback([args] { runScenarioCommand(*args); });
}

const CommandRegistration registerRender("render", &addRenderCommand);

}  // namespace
}  // namespace cli
}  // namespace flexfold

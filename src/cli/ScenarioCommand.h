#pragma once
/** @file
 * The one implementation behind `flexfold run` (RunCommand.cpp) and
 * `flexfold render --scenario` (RenderCommand.cpp).
 */
#include <CLI/CLI.hpp>

#include <string>

namespace flexfold {
namespace cli {

/** Arguments shared by `run` and `render`. */
struct ScenarioCommandArgs {
    std::string scenarioFile, outDir, fidelity;  ///< fidelity "": the file's
    bool render = true;           ///< frames, video and contact sheet (if [frames] enabled)
    bool forceRender = false;     ///< `render`: frames even if [frames] enabled = false
    std::string camera;           ///< "": the file's [frames] camera
    double deformationScale = 0;  ///< 0: the file's [frames] deformation_scale
};

/** Adds --camera and --deformation-scale (the [frames] overrides) to `sub`. */
void addFrameOptions(CLI::App& sub, ScenarioCommandArgs& args);

/** Runs a scenario with its outputs; throws std::invalid_argument for bad
 * input and std::runtime_error for a failed run (after writing the partial
 * files, marked as partial). */
void runScenarioCommand(const ScenarioCommandArgs& args);

}  // namespace cli
}  // namespace flexfold

// `flexfold modes MODEL.toml [--modes N] [--json]`: the Ritz frequencies of a
// plate model file, as a table or as JSON.
#include "cli/Commands.h"

#include "flexfold/element/PlateModel.h"
#include "flexfold/io/ModelFile.h"
#include "flexfold/io/PlateModesJson.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace cli {

namespace {

struct ModesArgs {
    std::string modelFile;
    int modes = 0;  // 0: min(10, basis size)
    bool json = false;
    std::string basis;  // overrides of the file's [basis]
    int spanwise = 0, chordwise = 0;
};

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void runModes(const ModesArgs& args) {
    PlateModelSpec spec = loadPlateModelFile(args.modelFile);
    if (!args.basis.empty()) spec.options.basis = basisKindFromString(args.basis);
    if (args.spanwise > 0) spec.options.spanwiseFunctions = args.spanwise;
    if (args.chordwise > 0) spec.options.chordwiseFunctions = args.chordwise;
    if (args.spanwise > 0 || args.chordwise > 0) {
        // An explicit quadrature order in the file may be too low for the
        // new counts: fall back to the automatic order.
        spec.options.quadratureOrderSpan = spec.options.quadratureOrderChord = 0;
    }
    const PlateModel pm(spec.planform, spec.material, spec.options);
    const int available = pm.getNumModes();
    int n = args.modes > 0 ? args.modes : std::min(10, available);
    if (n < 1 || n > available)
        throw std::invalid_argument("modes: --modes " + std::to_string(args.modes) +
                                    " is out of range; allowed: 1.." + std::to_string(available) +
                                    " (the basis size)");

    if (args.json) {
        std::cout << plateModesJson(spec, pm, args.modelFile, n) << '\n';
        return;
    }

    const Planform& pf = pm.getPlanform();
    const Material& mat = pm.getMaterial();
    const Eigen::Vector2d com = pm.getCenterOfMass();
    std::printf("model: %s\n", args.modelFile.c_str());
    if (!spec.description.empty()) std::printf("  %s\n", spec.description.c_str());
    std::printf(
        "planform: span %.6g m, root chord %.6g m, tip chord %.6g m, "
        "LE sweep %.6g deg, TE sweep %.6g deg\n",
        pf.span_m, pf.rootChord_m, pf.tipChord(), pf.leadingEdgeSweep_rad * kRadToDeg,
        pf.trailingEdgeSweep_rad * kRadToDeg);
    std::printf(
        "material: E %.6g Pa, nu %.6g, rho %.6g kg/m^3, h %.6g m "
        "(D = %.6g N m, m = %.6g kg/m^2)\n",
        mat.youngsModulus_Pa, mat.poissonRatio, mat.density_kg_m3, mat.thickness_m,
        mat.flexuralRigidity(), mat.arealDensity());
    std::printf("basis: %s, %d x %d = %d functions; quadrature %d x %d Gauss points\n",
                toString(spec.options.basis), spec.options.spanwiseFunctions,
                spec.options.chordwiseFunctions, pm.getNumBasisFunctions(),
                pm.getQuadratureOrderSpan(), pm.getQuadratureOrderChord());
    std::printf("mass %.6g kg, centre of mass (x, y) = (%.6g, %.6g) m\n\n", pm.getMass_kg(), com(0),
                com(1));
    std::printf("%6s %14s %12s\n", "mode", "frequency_Hz", "lambda");
    for (int i = 0; i < n; ++i)
        std::printf("%6d %14.6f %12.6f\n", i + 1, pm.getNaturalFrequency_Hz(i), pm.getLambda(i));
    std::printf("\nlambda = omega a^2 sqrt(rho h / D), a = span\n");
}

}  // namespace

void addModesCommand(CLI::App& app) {
    auto args = std::make_shared<ModesArgs>();
    CLI::App* sub = app.add_subcommand(
        "modes", "Ritz natural frequencies of a plate model file (Hz and lambda)");
    sub->add_option("model", args->modelFile, "plate model file (TOML; docs/file-formats.md)")
        ->required();
    sub->add_option("--modes,-n", args->modes,
                    "number of modes to print (default: 10 or the basis size)");
    sub->add_flag("--json", args->json, "print JSON instead of a table");
    sub->add_option("--basis", args->basis, "override [basis] kind")
        ->check(CLI::IsMember(basisKindNames()));
    sub->add_option("--spanwise", args->spanwise, "override [basis] spanwise")
        ->check(CLI::Range(1, PlateModelOptions::kMaxFunctionsPerDirection));
    sub->add_option("--chordwise", args->chordwise, "override [basis] chordwise")
        ->check(CLI::Range(1, PlateModelOptions::kMaxFunctionsPerDirection));
    sub->callback([args] { runModes(*args); });
}

}  // namespace cli
}  // namespace flexfold

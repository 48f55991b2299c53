#include "flexfold/wing/WingFile.h"

#include "io/internal/TomlRead.h"
#include "util/Require.h"

#include <cmath>
#include <memory>
#include <string>

namespace flexfold {

using namespace SimTK;
using internal::Range;
using internal::TableReader;

namespace {

const double kDeg = SimTK::Pi / 180.0;

using internal::formatNumber;

using internal::checkKeysAndAngleUnits;
using internal::readNumberArray;

FoldingWingFileSpec readWingDocument(const toml::table& root, const std::string& file) {
    TableReader top(root, file, "");
    top.checkKeys({"description", "inner", "outer"});
    FoldingWingFileSpec w;
    w.description = top.getFreeString("description", "");
    {
        TableReader o(root, file, "outer");
        o.checkKeys({"planform", "material", "basis"});
    }
    w.outerPlate = internal::readPlateModelSpec(root, file, "outer");

    TableReader r(root, file, "inner");
    const std::vector<std::string> keys = {
        "span_m",      "root_chord_m", "leading_edge_sweep_deg", "trailing_edge_sweep_deg",
        "tip_chord_m", "thickness_m",  "density_kg_m3"};
    checkKeysAndAngleUnits(root, r, keys);
    RigidPanel p;
    p.planform.span_m = r.getDouble("span_m", Range::positive(), "m");
    p.planform.rootChord_m = r.getDouble("root_chord_m", Range::positive(), "m");
    p.planform.leadingEdgeSweep_rad =
        r.getDouble("leading_edge_sweep_deg", 0.0, Range::open(-90, 90), "deg") * kDeg;
    if (r.has("tip_chord_m") && r.has("trailing_edge_sweep_deg"))
        r.fail("tip_chord_m", "give either tip_chord_m or trailing_edge_sweep_deg, not both");
    if (r.has("tip_chord_m")) {
        const double tip = r.getDouble("tip_chord_m", Range::positive(), "m");
        p.planform = Planform::fromTipChord(p.planform.span_m, p.planform.rootChord_m, tip,
                                            p.planform.leadingEdgeSweep_rad);
    } else {
        p.planform.trailingEdgeSweep_rad =
            r.getDouble("trailing_edge_sweep_deg", 0.0, Range::open(-90, 90), "deg") * kDeg;
    }
    // The paper does not give the inner plate's thickness and density: the outer plate's by
    // default.
    p.thickness_m =
        r.getDouble("thickness_m", w.outerPlate.material.thickness_m, Range::positive(), "m");
    p.density_kg_m3 = r.getDouble("density_kg_m3", w.outerPlate.material.density_kg_m3,
                                  Range::positive(), "kg/m^3");
    try {
        p.validate();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(file + ": [inner] " + e.what());
    }
    const double tip = p.planform.tipChord(), outerRoot = w.outerPlate.planform.rootChord_m;
    if (std::abs(tip - outerRoot) > 1e-6 * tip)
        throw std::invalid_argument(
            file + ": [outer.planform] root_chord_m = " + formatNumber(outerRoot) +
            ": must equal the inner panel's tip chord " + formatNumber(tip) +
            " m (to 1e-6 relative), so that the panels meet along the whole fold hinge");
    w.innerPanels.push_back(p);
    return w;
}

}  // namespace

FoldingWingGeometry FoldingWingFileSpec::makeGeometry() const {
    FoldingWingGeometry g;
    g.innerPanels = innerPanels;
    g.outerPlate =
        std::make_shared<PlateModel>(outerPlate.planform, outerPlate.material, outerPlate.options);
    g.validate();
    return g;
}

FoldingWingFileSpec loadFoldingWingFile(const std::string& path) {
    return readWingDocument(internal::parseTomlFile(path), path);
}

FoldingWingFileSpec parseFoldingWingText(const std::string& text, const std::string& fileName) {
    return readWingDocument(internal::parseTomlString(text, fileName), fileName);
}

}  // namespace flexfold

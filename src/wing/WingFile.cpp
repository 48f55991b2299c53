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
/** At most this many [[outer.masses]] tables (a file with thousands is a mistake). */
const std::size_t kMaxCarriedMassesInFile = 64;

using internal::formatNumber;

using internal::checkKeysAndAngleUnits;
using internal::readNumberArray;

FoldingWingFileSpec readWingDocument(const toml::table& root, const std::string& file) {
    TableReader top(root, file, "");
    top.checkKeys({"description", "inner", "outer"});
    FoldingWingFileSpec w;
    w.description = top.getFreeString("description", "");
    TableReader outer(root, file, "outer");
    outer.checkKeys({"planform", "material", "basis", "masses"});
    w.outerPlate = internal::readPlateModelSpec(root, file, "outer");
    // Bodies the outer plate carries ([[outer.masses]]): part of the plate
    // model (its modes include them), so they belong to the wing file.
    for (TableReader& m : outer.getTableArray("masses", kMaxCarriedMassesInFile)) {
        checkKeysAndAngleUnits(root, m, {"x_m", "y_m", "mass_kg", "offset_m", "inertia_kg_m2"});
        CarriedMass c;
        const auto p = internal::readPlatePoint(m, w.outerPlate.planform, "");
        c.x_m = p.first;
        c.y_m = p.second;
        c.mass_kg = m.getDouble("mass_kg", Range::positive(), "kg");
        if (m.has("offset_m")) {
            const std::vector<double> d =
                readNumberArray(root, m, "offset_m", Range::any(), "m", 3, 3);
            c.centreOffset_m = {d[0], d[1], d[2]};
        }
        if (m.has("inertia_kg_m2")) {
            const std::vector<double> d =
                readNumberArray(root, m, "inertia_kg_m2", Range::any(), "kg m^2", 6, 6);
            for (int k = 0; k < 6; ++k) c.inertia_kg_m2[size_t(k)] = d[size_t(k)];
        }
        try {
            c.validate("the carried body");
        } catch (const std::invalid_argument& e) {
            // The library's physical-inertia check (moments, triangle
            // inequality, definiteness) names the value and the rule.
            m.fail("inertia_kg_m2", e.what());
        }
        w.outerPlate.options.carriedMasses.push_back(c);
    }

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

#pragma once
// The small folding wing of the study tests: a Section-3-like wing of
// rectangles (inner panel 0.4 x 0.4 m, outer plate 0.2 x 0.4 m, 2 mm,
// 1600 kg/m^3, 10 GPa) with a small polynomial basis for speed, as the text
// of a folding-wing model file.
#include <string>

namespace flexfold {
namespace test {

inline std::string smallWingModelToml(int spanwise, int chordwise) {
    return R"(
description = "test wing"
[inner]
span_m = 0.4
root_chord_m = 0.4
leading_edge_sweep_deg = 0.0
trailing_edge_sweep_deg = 0.0
thickness_m = 0.002
density_kg_m3 = 1600.0
[outer.planform]
span_m = 0.2
root_chord_m = 0.4
leading_edge_sweep_deg = 0.0
trailing_edge_sweep_deg = 0.0
[outer.material]
youngs_modulus_Pa = 10e9
poisson_ratio = 0.3
density_kg_m3 = 1600.0
thickness_m = 0.002
[outer.basis]
kind = "polynomial"
spanwise = )" +
           std::to_string(spanwise) + "\nchordwise = " + std::to_string(chordwise) + "\n";
}

}  // namespace test
}  // namespace flexfold

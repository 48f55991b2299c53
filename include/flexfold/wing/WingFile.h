#pragma once
/** @file
 * Folding-wing model files (TOML): the rigid inner panel(s) and the flexible
 * outer plate model. Format: docs/file-formats.md ("Folding-wing model
 * files"). Every problem in a file is a std::invalid_argument naming the
 * file, line, table, key, value and what is allowed.
 */
#include "flexfold/io/ModelFile.h"
#include "flexfold/wing/FoldingWing.h"

#include <string>
#include <vector>

namespace flexfold {

/** A folding-wing model file: the rigid inner panel(s) and the flexible
 * outer plate model. */
struct FoldingWingFileSpec {
    std::string description;
    std::vector<RigidPanel> innerPanels;
    PlateModelSpec outerPlate;
    /** Builds the PlateModel (the Ritz solve) and returns the geometry. */
    FoldingWingGeometry makeGeometry() const;
};

/** Reads a folding-wing model file ([inner] panel, [outer.planform],
 * [outer.material], [outer.basis], and the bodies the outer plate carries,
 * [[outer.masses]], into PlateModelOptions::carriedMasses); checks that the panels meet (root chord
 * of the outer plate = tip chord of the inner panel). */
FoldingWingFileSpec loadFoldingWingFile(const std::string& path);
FoldingWingFileSpec parseFoldingWingText(const std::string& text, const std::string& fileName);

}  // namespace flexfold

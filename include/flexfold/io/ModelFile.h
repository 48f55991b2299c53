#pragma once
/** @file
 * Reading a plate model file (TOML): the tables [planform], [material] and
 * [basis] into the inputs of PlateModel. The format is documented in
 * docs/file-formats.md; angles are in degrees in the file and in radians in
 * the returned structs.
 *
 * Every problem is reported as std::invalid_argument whose message names the
 * file (and line), the key, the value and what is allowed: a missing file, a
 * TOML syntax error, an unknown table or key (the nearest known key is
 * suggested), a wrong type, a missing required key, a value out of range,
 * inconsistent values (edges that cross, a quadrature order too low for the
 * chosen number of functions).
 */
#include "flexfold/element/PlateModel.h"

#include <string>

namespace flexfold {

/** Everything needed to build a PlateModel. */
struct PlateModelSpec {
    Planform planform;
    Material material;
    PlateModelOptions options;
    std::string description;  ///< the file's optional top-level `description`
};

/** Reads a plate model file: tables [planform] and [material] (required),
 * [basis] (optional) and an optional top-level `description` string; any
 * other top-level key or table is an error. */
PlateModelSpec loadPlateModelFile(const std::string& path);

/** The same from TOML text; fileName is used in messages only. */
PlateModelSpec parsePlateModelText(const std::string& text, const std::string& fileName);

}  // namespace flexfold

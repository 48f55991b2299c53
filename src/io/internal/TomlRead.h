#pragma once
/** @file
 * Reading flexfold's TOML files (model, scenario, study) with toml++: typed,
 * range-checked getters whose error messages name the file, the line, the
 * table, the key, the value and what is allowed; unknown-key checks that
 * suggest the nearest known key (edit distance). Every reader in the project
 * uses these, so that all files fail the same way.
 *
 * Typical use, for a table [material] of a larger document:
 *
 *     TableReader r(root, "model.toml", "material");   // throws if missing
 *     r.checkKeys({"thickness_m", "poisson_ratio"});   // anything else: unknown
 *     const double h = r.getDouble("thickness_m", Range::positive(), "m");
 *     const double nu = r.getDouble("poisson_ratio", Range::open(-1, 0.5), "");
 *
 * All errors are std::invalid_argument. Private to flexfold (namespace
 * flexfold::internal); the public API takes file names and plain structs.
 */
#include "flexfold/io/ModelFile.h"

#include <toml++/toml.h>

#include <cstddef>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace flexfold {
namespace internal {

/** An interval of allowed values, open or closed at each end. */
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool loOpen = true, hiOpen = true;

    static Range any() { return Range(); }
    static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
    static Range nonNegative() {
        return {0.0, std::numeric_limits<double>::infinity(), false, true};
    }
    static Range open(double lo, double hi) { return {lo, hi, true, true}; }
    static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
    static Range atLeast(double lo) {
        return {lo, std::numeric_limits<double>::infinity(), false, true};
    }

    bool contains(double v) const;
    /** E.g. "> 0", "-1 < value < 0.5", "1 <= value <= 32". */
    std::string describe() const;
};

/** Levenshtein distance (insertions, deletions, substitutions). */
std::size_t editDistance(const std::string& a, const std::string& b);

/** The element of `known` nearest to `key` (empty if known is empty). */
std::string nearestKey(const std::string& key, const std::vector<std::string>& known);

/** Parses a TOML file; a missing file or a syntax error throws
 * std::invalid_argument "FILE:LINE:COLUMN: ...". */
toml::table parseTomlFile(const std::string& path);

/** What is wrong with an input file named by a file or a key: "" when path
 * is a regular file, else "does not exist", "is not a regular file (a
 * directory, device or pipe)" or "cannot be used (<the OS's reason>)" (a path
 * the OS refuses, e.g. a name too long, is bad input, not a crash). */
std::string inputFileProblem(const std::string& path);

/** Parses TOML text; fileName is used in messages only. */
toml::table parseTomlString(const std::string& text, const std::string& fileName);

/** Reads the keys of one table, remembering which were asked for so that the
 * rest can be reported as unknown. Holds references: the table must outlive
 * the reader. */
class TableReader {
public:
    /** The table at the dotted path `path` under `root` ("" = root itself).
     * Throws if it does not exist or is not a table. */
    TableReader(const toml::table& root, std::string fileName, std::string path);
    /** Like the above, but an absent table reads as empty (all defaults). */
    static TableReader optional(const toml::table& root, std::string fileName, std::string path);

    bool has(const std::string& key) const;
    const std::string& getFileName() const { return fileName_; }
    const std::string& getPath() const { return path_; }

    /** A number (TOML float or integer) in range. `unit` is only for messages. */
    double getDouble(const std::string& key, const Range& range, const std::string& unit);
    double getDouble(const std::string& key, double defaultValue, const Range& range,
                     const std::string& unit);
    /** An integer in [lo, hi]. */
    int getInt(const std::string& key, int lo, int hi);
    int getInt(const std::string& key, int defaultValue, int lo, int hi);
    /** A string from a fixed set of allowed values. */
    std::string getString(const std::string& key, const std::vector<std::string>& allowed);
    std::string getString(const std::string& key, const std::string& defaultValue,
                          const std::vector<std::string>& allowed);
    /** Any string (no set of allowed values). */
    std::string getFreeString(const std::string& key, const std::string& defaultValue);
    bool getBool(const std::string& key, bool defaultValue);

    /** Marks a key as known without reading it (e.g. a sub-table read by
     * another reader). */
    void declare(const std::string& key);
    /** Throws for the first key of the table that no getter asked for (and
     * that was not declared), suggesting the nearest known one. */
    void checkKnownKeys() const;
    /** Declares `keys` and checks at once: call it before the getters, so
     * that a misspelt key is reported as unknown (with a suggestion) rather
     * than as a missing required key. */
    void checkKeys(const std::vector<std::string>& keys);

    /** The tables of the array of tables `key` of this table (TOML
     * `[[path.key]]`), at most maxCount of them, each as a reader whose path
     * is "path.key[i]" (i from 0, the form toml++'s at_path takes). Declares
     * `key`; absent: empty. Anything but an array of tables, or more than
     * maxCount, fails naming the key. */
    std::vector<TableReader> getTableArray(const std::string& key, std::size_t maxCount);

    /** "FILE:LINE: [path] key" for messages about a key. */
    std::string where(const std::string& key) const;
    /** Throws std::invalid_argument "FILE:LINE: [path] key = VALUE: message". */
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;

private:
    TableReader(const toml::table* table, std::string fileName, std::string path);
    const toml::node* node(const std::string& key) const;
    [[noreturn]] void failMissing(const std::string& key, const std::string& expected) const;
    [[noreturn]] void failType(const std::string& key, const std::string& expected) const;

    const toml::table* table_;  // null: an absent optional table
    std::string fileName_, path_;
    std::set<std::string> known_;
};

/** Reads [PREFIX.planform], [PREFIX.material] and [PREFIX.basis] (PREFIX a
 * dotted table path, "" for the document root) into a PlateModelSpec; the
 * basis table is optional. Checks only the keys inside those three tables,
 * so a caller can read them out of a larger document (a wing or scenario
 * file). Angles are in degrees in the file. Format: docs/file-formats.md. */
PlateModelSpec readPlateModelSpec(const toml::table& root, const std::string& fileName,
                                  const std::string& prefix);

/** A plate point: keys x_m and y_m of r, inside `planform` (to 1e-9 m). A
 * point outside fails on y_m with the chord range at that x. A non-empty
 * `rootEdgeUse` refuses x = 0 (the clamped root edge, where the plate does
 * not move), saying that this use ("a support") cannot be there. */
std::pair<double, double> readPlatePoint(TableReader& r, const Planform& planform,
                                         const std::string& rootEdgeUse);

/** An array of numbers under [path] key of the document `root` (declared as
 * known on r): each in range, length in [minLen, maxLen]. */
std::vector<double> readNumberArray(const toml::table& root, TableReader& r, const std::string& key,
                                    const Range& range, const std::string& unit, std::size_t minLen,
                                    std::size_t maxLen);

/** Angles are in degrees in flexfold files: a key NAME_rad (NAME_radians,
 * NAME_degrees) where NAME_deg is known, or NAME_rad_s where NAME_deg_s is
 * known, fails with "bad angle unit ... write 'NAME_deg'" (call it before
 * the generic unknown-key check). */
void checkAngleUnitKeys(const toml::table& root, const TableReader& r,
                        const std::vector<std::string>& known);

/** checkAngleUnitKeys, then r.checkKeys(known). */
void checkKeysAndAngleUnits(const toml::table& root, TableReader& r,
                            const std::vector<std::string>& known);

}  // namespace internal
}  // namespace flexfold

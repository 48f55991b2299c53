#include "io/internal/TomlRead.h"

#include "util/Require.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace flexfold {
namespace internal {

namespace {

std::string fmtNumber(double v) {
    std::ostringstream os;
    os.precision(12);
    os << v;
    return os.str();
}

// The value of a node as it would be written in the file, for messages.
// Written here rather than with toml++'s formatter: toml++ 3.3.0's formatter
// has undefined behaviour for arrays and inline tables holding floats of
// magnitude below 0.1 or the integer -2^63 (toml_formatter.inl, casts of
// negative log10 to size_t; found by tests/fuzz).
void appendNodeText(const toml::node& n, std::string& out, int depth) {
    constexpr std::size_t kEnough = 64;  // nodeText() keeps 60 characters
    if (out.size() > kEnough) return;
    if (const auto* f = n.as_floating_point()) {  // shortest faithful form, as a TOML float
        std::string t = fmtNumber(f->get());
        if (t.find_first_of(".eni") == std::string::npos) t += ".0";
        out += t;
    } else if (const auto* i = n.as_integer()) {
        out += std::to_string(i->get());
    } else if (const auto* b = n.as_boolean()) {
        out += b->get() ? "true" : "false";
    } else if (const auto* s = n.as_string()) {
        const std::string& v = s->get();
        const bool plain = std::none_of(v.begin(), v.end(), [](char c) {
            return c == '\'' || (static_cast<unsigned char>(c) < 0x20) || c == 0x7F;
        });
        if (plain) {
            out += "'" + v + "'";
        } else {
            out += '"';
            for (const char c : v) {
                if (c == '"' || c == '\\') {
                    out += '\\';
                    out += c;
                } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
                    char esc[8];
                    std::snprintf(esc, sizeof esc, "\\u%04X", static_cast<unsigned>(c));
                    out += esc;
                } else {
                    out += c;
                }
            }
            out += '"';
        }
    } else if (const auto* a = n.as_array()) {
        if (depth > 8 || a->empty()) {
            out += a->empty() ? "[]" : "[ ... ]";
            return;
        }
        out += "[ ";
        for (std::size_t k = 0; k < a->size() && out.size() <= kEnough; ++k) {
            if (k) out += ", ";
            appendNodeText(*a->get(k), out, depth + 1);
        }
        out += " ]";
    } else if (n.is_table()) {
        out += "{ ... }";
    } else {  // date, time, date-time: toml++ prints these without the formatter's column count
        std::ostringstream os;
        n.visit([&](auto&& v) { os << v; });
        out += os.str();
    }
}

std::string nodeText(const toml::node& n) {
    std::string s;
    appendNodeText(n, s, 0);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

std::string typeName(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table:
            return "a table";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a floating-point number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "an unknown type";
    }
}

std::string joinQuoted(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
    return s;
}

std::vector<std::string> splitPath(const std::string& path) {
    std::vector<std::string> parts;
    std::string cur;
    for (char ch : path) {
        if (ch == '.') {
            parts.push_back(cur);
            cur.clear();
        } else {
            cur += ch;
        }
    }
    if (!path.empty()) parts.push_back(cur);
    return parts;
}

std::string childPath(const std::string& prefix, const std::string& name) {
    return prefix.empty() ? name : prefix + "." + name;
}

// toml++ 3.3.0 (Debian 12) reaches __builtin_unreachable(), i.e. undefined
// behaviour, when it asks whether certain non-ASCII code points (U+00A1 to
// U+0499 among others) are whitespace (marzer/tomlplusplus#190, fixed
// upstream by PR #305); it asks that at token boundaries, after values, after
// backslashes in multi-line strings and elsewhere. So toml++ is given only
// ASCII text (found by tests/fuzz, docs/robustness.md):
//  - outside strings and comments a non-ASCII character is an error (TOML
//    allows them only inside strings and comments);
//  - in basic strings ("..." and the multi-line form) each one becomes the
//    equivalent \uXXXX or \UXXXXXXXX escape: the string's value is unchanged;
//  - in comments each one becomes '?';
//  - in literal strings ('...' and the multi-line form) it is refused, with
//    a message saying to use a basic string (literal strings hold no escapes).
// Bytes that are not well-formed UTF-8 are passed on unchanged: toml++'s
// decoder refuses them before it classifies anything. A UTF-8 byte-order mark
// at the start stays (toml++ skips it). Columns that toml++ reports after an
// escaped character on the same line are shifted by the escape's length.
std::string asciiForTomlpp(const std::string& text, const std::string& fileName) {
    enum class In { Normal, Comment, Basic, MultiBasic, Literal, MultiLiteral };
    In in = In::Normal;
    std::size_t line = 1, lineStart = 0;
    const std::size_t n = text.size();
    auto at = [&](std::size_t i) -> unsigned char {
        return i < n ? static_cast<unsigned char>(text[i]) : 0;
    };
    auto fail = [&](std::size_t i, const std::string& what) {
        throw std::invalid_argument(fileName + ":" + std::to_string(line) + ":" +
                                    std::to_string(i - lineStart + 1) +
                                    ": TOML syntax error: " + what);
    };
    // Length of the well-formed UTF-8 sequence at i (no overlong forms, no
    // surrogates, at most U+10FFFF) and its code point; 0 if there is none.
    auto decode = [&](std::size_t i, std::uint32_t& cp) -> std::size_t {
        const unsigned char c = at(i);
        const std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
        if (len == 0 || c >= 0xF8 || i + len > n) return 0;
        cp = c & (0x7Fu >> len);
        for (std::size_t k = 1; k < len; ++k) {
            if ((at(i + k) & 0xC0) != 0x80) return 0;
            cp = (cp << 6) | (at(i + k) & 0x3Fu);
        }
        const std::uint32_t minCp = len == 2 ? 0x80 : len == 3 ? 0x800 : 0x10000;
        if (cp < minCp || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
        return len;
    };
    auto quoteRun = [&](std::size_t i, unsigned char q) {
        std::size_t k = 0;
        while (at(i + k) == q) ++k;
        return k;
    };
    std::string out;
    out.reserve(n + n / 8);
    std::size_t i = 0;
    if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) {
        out += text.substr(0, 3);
        i = 3;
    }
    while (i < n) {
        const unsigned char c = at(i);
        if (c == '\n') {
            ++line;
            lineStart = i + 1;
            if (in == In::Comment || in == In::Basic || in == In::Literal) in = In::Normal;
            out += '\n';
            ++i;
            continue;
        }
        if (c >= 0x80) {
            std::uint32_t cp = 0;
            const std::size_t len = decode(i, cp);
            if (len == 0) {  // not UTF-8: toml++ refuses it as such
                out += static_cast<char>(c);
                ++i;
                continue;
            }
            switch (in) {
                case In::Normal:
                    fail(i,
                         "non-ASCII character outside a string or comment (TOML allows them "
                         "only inside strings and comments)");
                    break;
                case In::Literal:
                case In::MultiLiteral:
                    fail(i,
                         "non-ASCII character in a literal string ('...'); write the text as a "
                         "basic string (\"...\") instead (toml++ 3.3.0 cannot read it safely)");
                    break;
                case In::Comment:
                    out += '?';
                    break;
                case In::Basic:
                case In::MultiBasic: {
                    char esc[16];
                    std::snprintf(esc, sizeof esc, cp < 0x10000 ? "\\u%04X" : "\\U%08X",
                                  static_cast<unsigned>(cp));
                    out += esc;
                    break;
                }
            }
            i += len;
            continue;
        }
        switch (in) {
            case In::Normal:
                if (c == '#') in = In::Comment;
                if (c == '"' || c == '\'') {
                    const bool multi = quoteRun(i, c) >= 3;
                    in = c == '"' ? (multi ? In::MultiBasic : In::Basic)
                                  : (multi ? In::MultiLiteral : In::Literal);
                    if (multi) {
                        out.append(3, static_cast<char>(c));
                        i += 3;
                        continue;
                    }
                }
                break;
            case In::Comment:
                break;
            case In::Basic:
            case In::MultiBasic:
                if (c == '\\') {
                    if (at(i + 1) >= 0x80)
                        fail(i + 1,
                             "invalid escape sequence (a backslash before a non-ASCII "
                             "character)");
                    out += '\\';
                    if (i + 1 < n && at(i + 1) != '\n') {  // the escaped character
                        out += static_cast<char>(at(i + 1));
                        ++i;
                    }
                    ++i;
                    continue;
                }
                if (c == '"') {
                    const std::size_t k = in == In::Basic ? 1 : quoteRun(i, '"');
                    if (in == In::Basic || k >= 3) in = In::Normal;
                    const std::size_t take = in == In::Normal ? std::min<std::size_t>(k, 5) : k;
                    out.append(take, '"');
                    i += take;
                    continue;
                }
                break;
            case In::Literal:
                if (c == '\'') in = In::Normal;
                break;
            case In::MultiLiteral:
                if (c == '\'') {
                    const std::size_t k = quoteRun(i, '\'');
                    if (k >= 3) in = In::Normal;
                    const std::size_t take = in == In::Normal ? std::min<std::size_t>(k, 5) : k;
                    out.append(take, '\'');
                    i += take;
                    continue;
                }
                break;
        }
        out += static_cast<char>(c);
        ++i;
    }
    return out;
}

}  // namespace

// ------------------------------------------------------------------ Range ----

bool Range::contains(double v) const {
    if (std::isnan(v)) return false;
    const bool okLo = loOpen ? v > lo : v >= lo;
    const bool okHi = hiOpen ? v < hi : v <= hi;
    return okLo && okHi;
}

std::string Range::describe() const {
    const bool hasLo = std::isfinite(lo), hasHi = std::isfinite(hi);
    if (!hasLo && !hasHi) return "any finite number";
    if (hasLo && !hasHi) return std::string(loOpen ? "> " : ">= ") + fmtNumber(lo);
    if (!hasLo && hasHi) return std::string(hiOpen ? "< " : "<= ") + fmtNumber(hi);
    return fmtNumber(lo) + (loOpen ? " < value " : " <= value ") + (hiOpen ? "< " : "<= ") +
           fmtNumber(hi);
}

// ---------------------------------------------------------- key helpers ----

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            const std::size_t sub = diag + (a[i - 1] == b[j - 1] ? 0 : 1);
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, sub});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string nearestKey(const std::string& key, const std::vector<std::string>& known) {
    std::string best;
    std::size_t bestD = std::numeric_limits<std::size_t>::max();
    for (const auto& k : known) {
        const std::size_t d = editDistance(key, k);
        if (d < bestD) {
            bestD = d;
            best = k;
        }
    }
    return best;
}

toml::table parseTomlString(const std::string& text, const std::string& fileName) {
    const std::string ascii = asciiForTomlpp(text, fileName);
    try {
        return toml::parse(ascii, fileName);
    } catch (const toml::parse_error& e) {
        const auto& src = e.source();
        throw std::invalid_argument(fileName + ":" + std::to_string(src.begin.line) + ":" +
                                    std::to_string(src.begin.column) +
                                    ": TOML syntax error: " + std::string(e.description()));
    }
}

std::string inputFileProblem(const std::string& path) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
        return "cannot be used (" + ec.message() + ")";
    if (!std::filesystem::exists(st)) return "does not exist";
    if (!std::filesystem::is_regular_file(st))
        return "is not a regular file (a directory, device or pipe)";
    return "";
}

toml::table parseTomlFile(const std::string& path) {
    // Only regular files of a sane size: a path naming a directory, a device
    // (/dev/zero, /dev/stdin) or a pipe would otherwise read nothing, forever,
    // or block (found by tests/fuzz through a scenario's `model` key).
    constexpr std::uintmax_t kMaxBytes = 16u << 20;
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(st)) {
        if (!std::filesystem::is_regular_file(st))
            throw std::invalid_argument(path +
                                        ": not a regular file (a directory, device or pipe); "
                                        "expected a TOML file");
        const std::uintmax_t size = std::filesystem::file_size(path, ec);
        if (!ec && size > kMaxBytes)
            throw std::invalid_argument(path + ": " + std::to_string(size) +
                                        " bytes; a flexfold file may have at most " +
                                        std::to_string(kMaxBytes) + " bytes");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::invalid_argument(path + ": cannot open the file for reading (does it exist?)");
    std::ostringstream ss;
    ss << in.rdbuf();
    return parseTomlString(ss.str(), path);
}

// ------------------------------------------------------------ TableReader ----

TableReader::TableReader(const toml::table* table, std::string fileName, std::string path)
    : table_(table), fileName_(std::move(fileName)), path_(std::move(path)) {}

namespace {
const toml::table* findTable(const toml::table& root, const std::string& fileName,
                             const std::string& path, bool required) {
    const toml::table* t = &root;
    std::string sofar;
    for (const auto& part : splitPath(path)) {
        sofar = childPath(sofar, part);
        const toml::node* n = t->get(part);
        if (!n) {
            if (!required) return nullptr;
            throw std::invalid_argument(fileName + ": missing required table [" + sofar + "]");
        }
        if (!n->is_table())
            throw std::invalid_argument(fileName + ":" + std::to_string(n->source().begin.line) +
                                        ": [" + sofar + "] must be a table, but is " +
                                        typeName(*n));
        t = n->as_table();
    }
    return t;
}
}  // namespace

TableReader::TableReader(const toml::table& root, std::string fileName, std::string path)
    : table_(findTable(root, fileName, path, true)),
      fileName_(std::move(fileName)),
      path_(std::move(path)) {}

TableReader TableReader::optional(const toml::table& root, std::string fileName, std::string path) {
    const toml::table* t = findTable(root, fileName, path, false);
    return TableReader(t, fileName, path);
}

const toml::node* TableReader::node(const std::string& key) const {
    return table_ ? table_->get(key) : nullptr;
}

bool TableReader::has(const std::string& key) const {
    return node(key) != nullptr;
}

std::vector<TableReader> TableReader::getTableArray(const std::string& key, std::size_t maxCount) {
    declare(key);
    std::vector<TableReader> out;
    const toml::node* n = node(key);
    if (!n) return out;
    const std::string expected = "an array of tables [[" + childPath(path_, key) + "]]";
    const toml::array* a = n->as_array();
    if (!a) failType(key, expected);
    if (a->size() > maxCount)
        fail(key,
             std::to_string(a->size()) + " tables; allowed: at most " + std::to_string(maxCount));
    for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::table* t = a->get(i)->as_table();
        if (!t)
            fail(key, "element " + std::to_string(i + 1) + " is not a table; expected " + expected);
        out.push_back(
            TableReader(t, fileName_, childPath(path_, key) + "[" + std::to_string(i) + "]"));
    }
    return out;
}

std::string TableReader::where(const std::string& key) const {
    const toml::node* n = node(key);
    std::string s = fileName_;
    if (n) s += ":" + std::to_string(n->source().begin.line);
    s += ": ";
    if (!path_.empty()) s += "[" + path_ + "] ";
    return s + key;
}

void TableReader::fail(const std::string& key, const std::string& message) const {
    const toml::node* n = node(key);
    throw std::invalid_argument(where(key) + (n ? " = " + nodeText(*n) : std::string()) + ": " +
                                message);
}

void TableReader::failMissing(const std::string& key, const std::string& expected) const {
    throw std::invalid_argument(fileName_ + ": " +
                                (path_.empty() ? std::string() : "[" + path_ + "] ") +
                                "missing required key '" + key + "' (" + expected + ")");
}

void TableReader::failType(const std::string& key, const std::string& expected) const {
    fail(key, "wrong type: " + typeName(*node(key)) + "; expected " + expected);
}

double TableReader::getDouble(const std::string& key, const Range& range, const std::string& unit) {
    known_.insert(key);
    const std::string expected =
        "a number " + range.describe() + (unit.empty() ? std::string() : " [" + unit + "]");
    const toml::node* n = node(key);
    if (!n) failMissing(key, expected);
    if (!n->is_number()) failType(key, expected);
    const double v = *n->value<double>();
    if (!range.contains(v)) fail(key, "out of range; allowed: " + expected);
    return v;
}

double TableReader::getDouble(const std::string& key, double defaultValue, const Range& range,
                              const std::string& unit) {
    known_.insert(key);
    return has(key) ? getDouble(key, range, unit) : defaultValue;
}

int TableReader::getInt(const std::string& key, int lo, int hi) {
    known_.insert(key);
    const std::string expected = "an integer " + std::to_string(lo) + ".." + std::to_string(hi);
    const toml::node* n = node(key);
    if (!n) failMissing(key, expected);
    if (!n->is_integer()) failType(key, expected);
    const int64_t v = n->as_integer()->get();
    if (v < lo || v > hi) fail(key, "out of range; allowed: " + expected);
    return static_cast<int>(v);
}

int TableReader::getInt(const std::string& key, int defaultValue, int lo, int hi) {
    known_.insert(key);
    return has(key) ? getInt(key, lo, hi) : defaultValue;
}

std::string TableReader::getString(const std::string& key,
                                   const std::vector<std::string>& allowed) {
    known_.insert(key);
    const std::string expected = "one of " + joinQuoted(allowed);
    const toml::node* n = node(key);
    if (!n) failMissing(key, expected);
    if (!n->is_string()) failType(key, "a string, " + expected);
    const std::string v = n->as_string()->get();
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
        fail(key, "not allowed; allowed: " + expected + " (did you mean \"" +
                      nearestKey(v, allowed) + "\"?)");
    return v;
}

std::string TableReader::getString(const std::string& key, const std::string& defaultValue,
                                   const std::vector<std::string>& allowed) {
    known_.insert(key);
    return has(key) ? getString(key, allowed) : defaultValue;
}

std::string TableReader::getFreeString(const std::string& key, const std::string& defaultValue) {
    known_.insert(key);
    const toml::node* n = node(key);
    if (!n) return defaultValue;
    if (!n->is_string()) failType(key, "a string");
    return n->as_string()->get();
}

bool TableReader::getBool(const std::string& key, bool defaultValue) {
    known_.insert(key);
    const toml::node* n = node(key);
    if (!n) return defaultValue;
    if (!n->is_boolean()) failType(key, "true or false");
    return n->as_boolean()->get();
}

void TableReader::declare(const std::string& key) {
    known_.insert(key);
}

void TableReader::checkKeys(const std::vector<std::string>& keys) {
    for (const auto& k : keys) known_.insert(k);
    checkKnownKeys();
}

void TableReader::checkKnownKeys() const {
    if (!table_) return;
    const std::vector<std::string> known(known_.begin(), known_.end());
    for (auto&& [k, v] : *table_) {
        const std::string key(k.str());
        if (known_.count(key)) continue;
        const bool isTable = v.is_table();
        std::string msg = fileName_ + ":" + std::to_string(k.source().begin.line) + ": ";
        if (isTable)
            msg += "unknown table [" + childPath(path_, key) + "]";
        else
            msg +=
                (path_.empty() ? std::string() : "[" + path_ + "] ") + "unknown key '" + key + "'";
        if (!known.empty())
            msg += "; did you mean '" + nearestKey(key, known) + "'? Known " +
                   (isTable ? "names" : "keys") + " here: " + joinQuoted(known);
        throw std::invalid_argument(msg);
    }
}

// ------------------------------------------------------ plate model spec ----

PlateModelSpec readPlateModelSpec(const toml::table& root, const std::string& fileName,
                                  const std::string& prefix) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    PlateModelSpec spec;

    // [planform]
    TableReader pf(root, fileName, childPath(prefix, "planform"));
    pf.checkKeys({"span_m", "root_chord_m", "leading_edge_sweep_deg", "trailing_edge_sweep_deg",
                  "tip_chord_m"});
    Planform& p = spec.planform;
    p.span_m = pf.getDouble("span_m", Range::positive(), "m");
    p.rootChord_m = pf.getDouble("root_chord_m", Range::positive(), "m");
    const Range sweepRange = Range::open(-90.0, 90.0);
    const double le = pf.getDouble("leading_edge_sweep_deg", 0.0, sweepRange, "deg");
    if (pf.has("trailing_edge_sweep_deg") && pf.has("tip_chord_m"))
        pf.fail("tip_chord_m", "give either trailing_edge_sweep_deg or tip_chord_m, not both");
    p.leadingEdgeSweep_rad = le * kDeg;
    if (pf.has("tip_chord_m")) {
        const double tip = pf.getDouble("tip_chord_m", Range::positive(), "m");
        p.trailingEdgeSweep_rad =
            std::atan(std::tan(p.leadingEdgeSweep_rad) + (tip - p.rootChord_m) / p.span_m);
    } else {
        p.trailingEdgeSweep_rad =
            pf.getDouble("trailing_edge_sweep_deg", 0.0, sweepRange, "deg") * kDeg;
    }
    if (!(p.tipChord() > 0)) {
        const std::string key = pf.has("trailing_edge_sweep_deg") ? "trailing_edge_sweep_deg"
                                                                  : "leading_edge_sweep_deg";
        const double dc = std::tan(p.trailingEdgeSweep_rad) - std::tan(p.leadingEdgeSweep_rad);
        pf.fail(key, "the leading and trailing edges cross at x = " +
                         fmtNumber(-p.rootChord_m / dc) + " m, inside the span " +
                         fmtNumber(p.span_m) + " m (tip chord " + fmtNumber(p.tipChord()) +
                         " m); allowed: sweeps with root_chord_m + span_m (tan(trailing) - "
                         "tan(leading)) > 0");
    }

    // [material]
    TableReader mt(root, fileName, childPath(prefix, "material"));
    mt.checkKeys({"youngs_modulus_Pa", "poisson_ratio", "density_kg_m3", "thickness_m"});
    Material& m = spec.material;
    m.youngsModulus_Pa = mt.getDouble("youngs_modulus_Pa", Range::positive(), "Pa");
    m.poissonRatio = mt.getDouble("poisson_ratio", Range::open(-1.0, 0.5), "");
    m.density_kg_m3 = mt.getDouble("density_kg_m3", Range::positive(), "kg/m^3");
    m.thickness_m = mt.getDouble("thickness_m", Range::positive(), "m");

    // [basis] (optional)
    TableReader bs = TableReader::optional(root, fileName, childPath(prefix, "basis"));
    bs.checkKeys({"kind", "spanwise", "chordwise", "quadrature_span", "quadrature_chord",
                  "chordwise_reference", "foreshortening", "in_plane_spanwise",
                  "in_plane_chordwise", "membrane_modes"});
    PlateModelOptions& o = spec.options;
    // Defaults are those of the default-constructed options.
    o.basis = basisKindFromString(bs.getString("kind", toString(o.basis), basisKindNames()));
    const int maxFn = PlateModelOptions::kMaxFunctionsPerDirection;
    o.spanwiseFunctions = bs.getInt("spanwise", o.spanwiseFunctions, 1, maxFn);
    o.chordwiseFunctions = bs.getInt("chordwise", o.chordwiseFunctions, 1, maxFn);
    auto order = [&](const char* key, int count, const char* countKey) {
        const int maxQ = PlateModelOptions::kMaxQuadratureOrder;
        const int v = bs.getInt(key, 0, 0, maxQ);
        if (v != 0 && v < count + 2)
            bs.fail(key, "too coarse for " + std::string(countKey) + " = " + std::to_string(count) +
                             "; allowed: 0 (automatic) or " + std::to_string(count + 2) + ".." +
                             std::to_string(maxQ) + " (at least " + countKey + " + 2 points)");
        return v;
    };
    o.quadratureOrderSpan = order("quadrature_span", o.spanwiseFunctions, "spanwise");
    o.quadratureOrderChord = order("quadrature_chord", o.chordwiseFunctions, "chordwise");
    o.chordwiseReference = chordwiseReferenceFromString(bs.getString(
        "chordwise_reference", toString(o.chordwiseReference), chordwiseReferenceNames()));
    o.foreshortening = foreshorteningModelFromString(
        bs.getString("foreshortening", toString(o.foreshortening), foreshorteningModelNames()));
    o.inPlaneSpanwiseFunctions =
        bs.getInt("in_plane_spanwise", o.inPlaneSpanwiseFunctions, 1, maxFn);
    o.inPlaneChordwiseFunctions =
        bs.getInt("in_plane_chordwise", o.inPlaneChordwiseFunctions, 1, maxFn);
    const int maxMembrane =
        std::min(PlateModelOptions::kMaxMembraneModes, o.spanwiseFunctions * o.chordwiseFunctions);
    o.membraneModes = bs.getInt("membrane_modes", 0, 0, maxMembrane);

    // The library's own checks, as a last line (they should never fire here).
    try {
        spec.planform.validate();
        spec.material.validate();
        spec.options.validate();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fileName + ": " + e.what());
    }
    return spec;
}

std::pair<double, double> readPlatePoint(TableReader& r, const Planform& pf,
                                         const std::string& rootEdgeUse) {
    const double x = r.getDouble("x_m", Range::closed(0, pf.span_m), "m");
    if (!rootEdgeUse.empty() && x == 0)
        r.fail("x_m",
               "on the clamped root edge x = 0, where the plate does not move: " + rootEdgeUse +
                   " cannot be there; allowed: 0 < x_m <= " + formatNumber(pf.span_m) + " m");
    const double y = r.getDouble("y_m", Range::any(), "m");
    if (!pf.contains(x, y, 1e-9))
        r.fail("y_m", "the point (" + formatNumber(x) + ", " + formatNumber(y) +
                          ") m is outside the outer plate (at x = " + formatNumber(x) +
                          " m the chord runs from y = " + formatNumber(pf.leadingEdgeY(x)) +
                          " to " + formatNumber(pf.trailingEdgeY(x)) + " m)");
    return {x, y};
}

// ------------------------------------------------ arrays and angle units --

// An array of numbers under [path] key: each in range, length in [minLen, maxLen].
std::vector<double> readNumberArray(const toml::table& root, TableReader& r, const std::string& key,
                                    const Range& range, const std::string& unit, size_t minLen,
                                    size_t maxLen) {
    r.declare(key);
    const std::string full = r.getPath().empty() ? key : r.getPath() + "." + key;
    const toml::node* n = root.at_path(full).node();
    const std::string expected =
        "an array of " +
        (minLen == maxLen ? std::to_string(minLen)
                          : std::to_string(minLen) + ".." + std::to_string(maxLen)) +
        " numbers, each " + range.describe() + (unit.empty() ? "" : " [" + unit + "]");
    if (!n)
        throw std::invalid_argument(r.getFileName() + ": [" + r.getPath() +
                                    "] missing required key '" + key + "' (" + expected + ")");
    const toml::array* a = n->as_array();
    if (!a) r.fail(key, "wrong type; expected " + expected);
    if (a->size() < minLen || a->size() > maxLen)
        r.fail(key, std::to_string(a->size()) + " elements; expected " + expected);
    std::vector<double> v;
    for (size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        if (!e.is_number())
            r.fail(key,
                   "element " + std::to_string(i + 1) + " is not a number; expected " + expected);
        const double x = *e.value<double>();
        if (!range.contains(x))
            r.fail(key, "element " + std::to_string(i + 1) + " = " + formatNumber(x) +
                            " is out of range; expected " + expected);
        v.push_back(x);
    }
    return v;
}

void checkAngleUnitKeys(const toml::table& root, const TableReader& r,
                        const std::vector<std::string>& known) {
    const toml::node* tn = r.getPath().empty() ? &root : root.at_path(r.getPath()).node();
    if (!tn || !tn->is_table()) return;
    for (auto&& [k, v] : *tn->as_table()) {
        (void)v;
        const std::string key(k.str());
        for (const char* suffix : {"_rad", "_radians", "_degrees"}) {
            const std::string sfx(suffix);
            if (key.size() > sfx.size() &&
                key.compare(key.size() - sfx.size(), sfx.size(), sfx) == 0) {
                const std::string stem = key.substr(0, key.size() - sfx.size());
                const std::string deg = stem + "_deg";
                if (std::find(known.begin(), known.end(), deg) != known.end())
                    r.fail(key, "bad angle unit: angles in flexfold files are in degrees; write '" +
                                    deg + "'");
            }
        }
        // Rates: NAME_rad_s where NAME_deg_s is known.
        const std::string rs = "_rad_s";
        if (key.size() > rs.size() && key.compare(key.size() - rs.size(), rs.size(), rs) == 0) {
            const std::string deg = key.substr(0, key.size() - rs.size()) + "_deg_s";
            if (std::find(known.begin(), known.end(), deg) != known.end())
                r.fail(key,
                       "bad angle unit: angular rates in flexfold files are in degrees per second; "
                       "write '" +
                           deg + "'");
        }
    }
}

void checkKeysAndAngleUnits(const toml::table& root, TableReader& r,
                            const std::vector<std::string>& known) {
    checkAngleUnitKeys(root, r, known);
    r.checkKeys(known);
}

}  // namespace internal
}  // namespace flexfold

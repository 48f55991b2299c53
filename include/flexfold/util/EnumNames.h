#pragma once
/** @file
 * One table of names per enum, and the toString / fromString / names that
 * every enum of the project defines from it: the files' spelling, used by
 * the readers (allowed values in messages) and by the CLI (CLI::IsMember).
 *
 *     constexpr EnumName<BasisKind> kBasisNames[] = {
 *         {BasisKind::Polynomial, "polynomial"}, {BasisKind::BeamFunctions, "beam"}};
 *     const char* toString(BasisKind k) { return enumToString(kBasisNames, k); }
 */
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexfold {

template <class E>
struct EnumName {
    E value;
    const char* name;
};

/** The name of `value`; "unknown" for a value outside the table (an
 * integer cast to the enum). */
template <class E, std::size_t N>
const char* enumToString(const EnumName<E> (&table)[N], E value) {
    for (const EnumName<E>& e : table)
        if (e.value == value) return e.name;
    return "unknown";
}

/** Every name, in the table's order. */
template <class E, std::size_t N>
std::vector<std::string> enumNames(const EnumName<E> (&table)[N]) {
    std::vector<std::string> names;
    for (const EnumName<E>& e : table) names.emplace_back(e.name);
    return names;
}

/** The value named `name`; throws std::invalid_argument "<what> 'name' is
 * not one of: a, b, c" otherwise. */
template <class E, std::size_t N>
E enumFromString(const EnumName<E> (&table)[N], const std::string& name, const char* what) {
    for (const EnumName<E>& e : table)
        if (name == e.name) return e.value;
    std::string allowed;
    for (const EnumName<E>& e : table)
        allowed += (allowed.empty() ? "" : ", ") + std::string(e.name);
    throw std::invalid_argument(std::string(what) + " '" + name + "' is not one of: " + allowed);
}

}  // namespace flexfold

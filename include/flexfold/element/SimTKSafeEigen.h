#pragma once
/** @file
 * Includes Eigen's dense module so that it compiles after a
 * `using namespace SimTK;` (the natural first line of a Simbody example).
 *
 * SimTK declares generic comparison operators (`template <class L, class R>
 * bool operator!=(const L&, const R&)`, and >, <=, >=) in namespace SimTK.
 * After the using-directive at global scope, Eigen's unqualified comparisons
 * of its own enum constants with int (in constant expressions) find that
 * template by ordinary lookup and prefer it to the built-in operator, and the
 * header fails to compile ("call to non-constexpr function
 * SimTK::operator!="). Ordinary lookup stops at the innermost scope that
 * declares the name: one comparison operator of each kind declared in
 * namespace Eigen, on a type nobody uses, hides the global ones from Eigen's
 * code, while Eigen's own operators (members, or found through its types'
 * namespaces) and the built-in ones are untouched. The public headers of
 * flexfold that need Eigen include it through this header; a test compiles
 * every public header after the using-directive (tests/build/PublicHeaders.cmake).
 */
namespace Eigen {
namespace flexfold_detail {
struct HidesOuterComparisons;
}
bool operator!=(const flexfold_detail::HidesOuterComparisons&,
                const flexfold_detail::HidesOuterComparisons&);
bool operator>(const flexfold_detail::HidesOuterComparisons&,
               const flexfold_detail::HidesOuterComparisons&);
bool operator<=(const flexfold_detail::HidesOuterComparisons&,
                const flexfold_detail::HidesOuterComparisons&);
bool operator>=(const flexfold_detail::HidesOuterComparisons&,
                const flexfold_detail::HidesOuterComparisons&);
}  // namespace Eigen

#include <Eigen/Dense>

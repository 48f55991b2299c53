#pragma once
// The helpers of every input check in the library: a number as it is
// printed in messages (%.6g, or 10 digits for the file readers), and throwing std::invalid_argument
// with a message when a condition fails. Internal to the library.
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace internal {

/** v as "%.6g". */
inline std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

/** v with up to 10 significant digits (the file readers' messages: a value
 * is shown as the user wrote it). */
inline std::string formatNumber(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    return os.str();
}

/** Throws std::invalid_argument(message) unless ok. */
inline void require(bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
}

}  // namespace internal
}  // namespace flexfold

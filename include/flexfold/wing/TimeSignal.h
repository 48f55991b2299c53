#pragma once
/** @file
 * A scalar signal of time as written in scenario files (none, constant,
 * sine), for hinge torques and plate loads.
 */
#include "flexfold/wing/FoldingWing.h"

#include <limits>

namespace flexfold {

/** A scalar signal of time, as written in files:
 *   none:     0;
 *   constant: amplitude, for start ≤ t ≤ end;
 *   sine:     amplitude · sin(2π f t + phase), for start ≤ t ≤ end;
 * 0 outside [start, end]. (The paper's τ2 = 0.04 sin(2π f t) for t ≤ 30 s.) */
struct TimeSignal {
    enum class Kind { None, Constant, Sine };
    Kind kind = Kind::None;
    double amplitude = 0;     ///< unit of the quantity (N m, N, …)
    double frequency_Hz = 0;  ///< sine only, ≥ 0
    double phase_rad = 0;     ///< sine only
    double start_s = 0;
    double end_s = std::numeric_limits<double>::infinity();
    double operator()(double t) const;
    bool isNone() const { return kind == Kind::None; }
    /** Empty TimeFunction for None. */
    TimeFunction toFunction() const;
};

}  // namespace flexfold

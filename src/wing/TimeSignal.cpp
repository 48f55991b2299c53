#include "flexfold/wing/TimeSignal.h"

#include <cmath>

namespace flexfold {

double TimeSignal::operator()(double t) const {
    if (kind == Kind::None || t < start_s || t > end_s) return 0;
    if (kind == Kind::Constant) return amplitude;
    return amplitude * std::sin(2 * SimTK::Pi * frequency_Hz * t + phase_rad);
}

TimeFunction TimeSignal::toFunction() const {
    if (kind == Kind::None) return TimeFunction();
    const TimeSignal copy = *this;
    return [copy](double t) { return copy(t); };
}

}  // namespace flexfold

#include "flexfold/element/SpinAxis.h"

#include <stdexcept>

namespace flexfold {

SpinAxis spinAxisFromString(const std::string& name) {
    if (name == "hinge") return SpinAxis::HingeLine;
    if (name == "normal") return SpinAxis::PlateNormal;
    throw std::invalid_argument("spin axis '" + name + "' is not one of: hinge, normal");
}

const char* toString(SpinAxis axis) {
    return axis == SpinAxis::HingeLine ? "hinge" : "normal";
}

}  // namespace flexfold

#pragma once
// A number as the validation's messages and labels print it: 6 significant digits.
#include <sstream>
#include <string>

namespace thorlx::validate {

inline std::string messageNumber(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}

}  // namespace thorlx::validate

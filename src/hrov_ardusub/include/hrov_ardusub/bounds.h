// The one range check of the package's configuration: throws std::invalid_argument
// "WHAT: NAME = VALUE is outside [LO, HI]" (a NaN is outside every range).
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

namespace hrov_ardusub {

inline void checkRange(const std::string& what, const std::string& name, double v, double lo,
                       double hi) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << what << ": " << name << " = " << v << " is outside [" << lo << ", " << hi << "]";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace hrov_ardusub

#include <cmath>

#include "gyrocosim/model/types.hpp"

namespace gyrocosim::model {

double GyroParams::H() const { return 2.0 * B * std::cos(epsilon); }
double GyroParams::Xi() const { return 2.0 * B * std::sin(epsilon); }

}  // namespace gyrocosim::model

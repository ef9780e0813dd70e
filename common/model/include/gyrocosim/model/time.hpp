#pragma once
#include <cstdint>

namespace gyrocosim::model {

// The simulation clock is an integer count of nanoseconds; steps are integers.
// Every component converts step -> seconds with this one function so that all of
// them print the same bits for the same step.
inline double step_time_s(std::int64_t step, std::int64_t dt_ns) {
  return static_cast<double>(step * dt_ns) / 1e9;  // correctly rounded: 8999 steps of 0.1 s print as 899.9
}

}  // namespace gyrocosim::model

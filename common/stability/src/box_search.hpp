#pragma once
// Internal: the grid + compass-search minimiser behind box_analysis.cpp.
#include <array>
#include <functional>
#include <vector>

#include "gyrocosim/stability/box_analysis.hpp"

namespace gyrocosim::stability::detail {

[[noreturn]] void throw_nan(const BoxPoint& p);
// f(p), throwing std::runtime_error naming the point if it is NaN.
double checked(const std::function<double(const BoxPoint&)>& f, const BoxPoint& p);

// Minima over the box of each quantity. all_at_once(p) returns every quantity at p (one pass
// over the grid); quantities[j](p) is quantity j alone (for the local refinement).
// With stop_at_non_positive the grid pass stops at the first value <= 0, sets *stopped and
// returns nothing.
std::vector<Extremum> minimize_all(const std::vector<std::function<double(const BoxPoint&)>>& quantities,
                                   const std::function<std::array<double, 4>(const BoxPoint&)>& all_at_once,
                                   const Box& box, const SearchSettings& settings, bool stop_at_non_positive,
                                   bool* stopped);

}  // namespace gyrocosim::stability::detail

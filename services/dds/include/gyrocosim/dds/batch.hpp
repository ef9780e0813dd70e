#pragma once
// What the endpoints need of a sample's steps: a sample carries one step, or, for a
// batched topic (BatchTraits), the elements of consecutive steps from its header's step.
#include <cstdint>
#include <type_traits>

#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::dds {

template <class Msg, class = void>
struct is_batch : std::false_type {};
template <class Msg>
struct is_batch<Msg, std::void_t<typename BatchTraits<Msg>::Element>> : std::true_type {};

template <class Msg>
std::int64_t steps_in(const Msg& sample) {
  if constexpr (is_batch<Msg>::value) {
    return static_cast<std::int64_t>(BatchTraits<Msg>::elements(sample).size());
  } else {
    return 1;
  }
}

}  // namespace gyrocosim::dds

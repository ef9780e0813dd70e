#pragma once
// TEST ONLY fault injection, so that the receivers' checks and the exit watchdog can be
// tested with real processes (tests/integration/bad_samples.sh, exit_watchdog.sh):
//   GYROCOSIM_TEST_CORRUPT=LABEL:STEP:FIELD=VALUE
// makes the service that writes topic LABEL (vehicle, instruments, measurements, records,
// torques) send one wrong sample at step STEP, after its own checks: FIELD is one of the
// topic's data fields (VALUE nan, inf, -inf or a number), or `step` or `run_id` (VALUE an
// integer: the header stamped instead). Unset in normal use; a malformed value is an error.
//   GYROCOSIM_TEST_CORRUPT=LABEL:STEP:withhold
// makes that writer send nothing from step STEP on, as a producer stuck there while its
// process and its DDS threads live on (logger_flush.sh: the loop stops at a known step).
//   GYROCOSIM_TEST_HANG_STOP=1
// makes the way out of a service that stops on a failure hang once it has published why
// (where it waits for the peers' acknowledgements; exit.hpp's watchdog then ends it).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gyrocosim::dds {

inline constexpr const char* kCorruptVariable = "GYROCOSIM_TEST_CORRUPT";
inline constexpr const char* kHangStopVariable = "GYROCOSIM_TEST_HANG_STOP";

struct Corruption {
  std::int64_t step = 0;
  bool withhold = false;    // send nothing from `step` on (no field, no value)
  std::string field;        // a data field, "step" or "run_id"
  double value = 0.0;       // a data field's value
  std::uint64_t header = 0; // the step or run id stamped instead
};

// What GYROCOSIM_TEST_CORRUPT asks of the writer of topic `label` with these data fields;
// nothing if it is unset or names another topic. Throws std::invalid_argument naming the
// variable if it is malformed.
std::optional<Corruption> corruption_for(const char* label, const std::vector<std::string>& fields);

// Never returns when GYROCOSIM_TEST_HANG_STOP=1 (after saying so on stderr).
void hang_if_asked() noexcept;

}  // namespace gyrocosim::dds

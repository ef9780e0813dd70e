#pragma once
// TEST ONLY: every hook the tests use to make faults with real processes, in one place;
// each is inert unless its environment variable is set. Fault injection, so that the
// receivers' checks and the exit watchdog can be tested (tests/integration/bad_samples.sh,
// exit_watchdog.sh):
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
//   GYROCOSIM_TEST_DROP_PERCENT=P (0..100)   (tests/integration/packet_loss.sh)
// replaces the profile's transports by Fast DDS's test transport (test_UDPv4Transport),
// UDPv4 on 127.0.0.1, dropping P % of the datagrams that carry samples of the data and
// status topics (discovery and liveliness messages are not dropped); shared memory and
// the builtin transports are off.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "gyrocosim/dds/batch.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::dds {

inline constexpr const char* kCorruptVariable = "GYROCOSIM_TEST_CORRUPT";
inline constexpr const char* kHangStopVariable = "GYROCOSIM_TEST_HANG_STOP";
inline constexpr const char* kDropPercentVariable = "GYROCOSIM_TEST_DROP_PERCENT";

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

// GYROCOSIM_TEST_DROP_PERCENT: puts the lossy transport into `qos` (saying so on stderr)
// and returns what reports, when deleted, how many datagrams it dropped; nothing if the
// variable is unset. Throws DdsError naming the variable if it is malformed.
class LossyTransport;
std::shared_ptr<LossyTransport> use_lossy_transport_if_asked(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                                             const std::string& participant);

void report_corruption(const char* topic, const Corruption& corruption);

template <class Msg>
std::vector<std::string> data_field_names() {
  std::vector<std::string> names;
  if constexpr (is_batch<Msg>::value) {
    for (const Field& f : BatchTraits<Msg>::fields(typename BatchTraits<Msg>::Element())) names.emplace_back(f.first);
  } else {
    for (const Field& f : TopicTraits<Msg>::fields(Msg())) names.emplace_back(f.first);
  }
  return names;
}

// GYROCOSIM_TEST_CORRUPT for the writer of one topic: apply() corrupts, cuts or withholds
// the sample about to be written (after the writer's own checks) as asked.
template <class Msg>
class WriteHook {
 public:
  WriteHook() : corruption_(corruption_for(TopicTraits<Msg>::label, data_field_names<Msg>())) {}

  // False when nothing is to be sent.
  bool apply(Msg& sample, std::int64_t step) {
    if (!corruption_) return true;
    const Corruption& c = *corruption_;
    const std::int64_t end = step + steps_in(sample);  // one past the sample's last step
    const bool hit = c.step >= step && c.step < end;    // the sample holds step c.step
    if (hit) report_corruption(TopicTraits<Msg>::name, c);
    if (c.withhold && end > c.step) {
      if (step >= c.step) return false;
      keep_first_steps(sample, static_cast<std::size_t>(c.step - step));
    } else if (hit) {
      corrupt(sample, static_cast<std::size_t>(c.step - step));
    }
    return true;
  }

 private:
  // The corruption of the sample's step `index` (a header field: the sample's header).
  void corrupt(Msg& sample, std::size_t index) const {
    const Corruption& c = *corruption_;
    if (c.field == "step") {
      sample.step(static_cast<std::int64_t>(c.header));
    } else if (c.field == "run_id") {
      sample.run_id(c.header);
    } else if constexpr (is_batch<Msg>::value) {
      BatchTraits<Msg>::set(BatchTraits<Msg>::elements(sample).at(index), c.field, c.value);
    } else {
      TopicTraits<Msg>::set(sample, c.field, c.value);
    }
  }
  // Keeps the batch's first `count` elements (a single step is never cut).
  static void keep_first_steps(Msg& sample, std::size_t count) {
    if constexpr (is_batch<Msg>::value) {
      auto& elements = BatchTraits<Msg>::elements(sample);
      if (count < elements.size()) elements.resize(count);
    }
  }

  std::optional<Corruption> corruption_;
};

}  // namespace gyrocosim::dds

#pragma once
// What an observer (gyro-tap, gyro-monitor) reads a run with: a best-effort reader per topic
// (observer_reader_qos: it never holds the loop's writers back) and the checks of what it
// takes. No member of the loop uses these.
#include <cstdint>
#include <exception>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "gyrocosim/config/exit_codes.hpp"
#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::dds {

// One best-effort reader of `Msg` on `topic`; delete it before the participant.
template <class Msg, class PubSubType>
class ObserverReader {
 public:
  ObserverReader(Participant& participant, const char* topic) : participant_(participant) {
    auto* t = participant.topic(topic, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    reader_ = check_created(
        participant.subscriber()->create_datareader(t, observer_reader_qos(participant, topic), nullptr),
        std::string("the observer's reader of topic '") + topic + "'");
  }
  ~ObserverReader() {
    if (std::uncaught_exceptions() > 0) arm_exit_watchdog(kExitFailed);  // the teardown is bounded
    participant_.subscriber()->delete_datareader(reader_);
  }
  ObserverReader(const ObserverReader&) = delete;
  ObserverReader& operator=(const ObserverReader&) = delete;

  // Hands every sample taken, with its writer, to `take(sample, federation::WriterId)`.
  template <class Take>
  void drain(const Take& take) {
    Msg sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) take(sample, writer_id(info.publication_handle));
    }
  }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// What is wrong with a batch of records an observer took from a run of `steps` steps of
// `dt_ns` (0: not known yet): 1 to kBatchSteps steps inside the run, t_ns = step * dt_ns,
// every field finite. Empty when nothing is.
std::string record_batch_error(const msg::RecordBatch& batch, std::int64_t steps, std::int64_t dt_ns);

// The observers' text: printf into a string (at most 255 characters), and a run id as
// 0x followed by 16 hex digits.
std::string format(const char* spec, ...) __attribute__((format(printf, 1, 2)));
std::string hex_id(std::uint64_t id);

}  // namespace gyrocosim::dds

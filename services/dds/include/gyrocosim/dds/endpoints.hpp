#pragma once
// Writer<Msg> and Reader<Msg>: RAII owners of one data writer / reader of a data topic,
// registered with the Session so that start-up waits until they matched and the end of
// run waits until the last samples were acknowledged. Declare them after the Session
// (they are deleted first).
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "gyrocosim/dds/batch.hpp"
#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/test_hooks.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::dds {

// The readers a data writer has matched (Fast DDS 2.9.1's get_matched_subscriptions()
// returns RETCODE_UNSUPPORTED): start-up waits for the reader of the member that consumes
// the topic, not for any reader, since observers match too.
class MatchedReaders : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> handles() const;

 private:
  mutable std::mutex mutex_;
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> handles_;
};

// Non-template parts (endpoints.cpp).
eprosima::fastdds::dds::DataWriter* create_data_writer(Session& session, const char* topic,
                                                       eprosima::fastdds::dds::TypeSupport type,
                                                       MatchedReaders* matched);
eprosima::fastdds::dds::DataReader* create_data_reader(Session& session, const char* topic,
                                                       eprosima::fastdds::dds::TypeSupport type);
void delete_data_writer(Session& session, eprosima::fastdds::dds::DataWriter* writer) noexcept;
void delete_data_reader(Session& session, eprosima::fastdds::dds::DataReader* reader) noexcept;
std::string writer_unmatched(eprosima::fastdds::dds::DataWriter* writer, const char* topic,
                             const MatchedReaders& matched, const Session& session, msg::Role consumer);
std::string reader_unmatched(eprosima::fastdds::dds::DataReader* reader, const char* topic);
// Throw BadSample naming topic, expected and received step/run, or the field.
void check_header(const char* topic, std::uint64_t run_id, std::int64_t step, std::int64_t t_ns,
                  const SessionConfig& config, std::int64_t expected_step);
void check_fields(const char* topic, std::int64_t step, const Field* fields, std::size_t count, bool sending);
void report_discarded(const char* topic, msg::Role producer);
// The first endpoint deleted marks the way out: arms the exit watchdog (exit.hpp).
void on_endpoint_deleted() noexcept;

// On receipt: throws BadSample unless 1 <= count <= kBatchSteps, naming the topic and the step.
void check_batch_size(const char* topic, std::size_t count, std::int64_t step);

// Throws naming the topic, the step and the first field of a batch's element i (of step
// step + i) that is not finite.
template <class Msg>
void check_element(const Msg& batch, std::size_t i, std::int64_t step, bool sending) {
  const auto fields = BatchTraits<Msg>::fields(BatchTraits<Msg>::elements(batch)[i]);
  check_fields(TopicTraits<Msg>::name, step + static_cast<std::int64_t>(i), fields.data(), fields.size(), sending);
}
// Throws naming the topic, the step and the first field that is not finite (a batch: of
// each element).
template <class Msg>
void check_data(const Msg& sample, std::int64_t step, bool sending) {
  if constexpr (is_batch<Msg>::value) {
    const std::size_t n = BatchTraits<Msg>::elements(sample).size();
    for (std::size_t i = 0; i < n; ++i) check_element(sample, i, step, sending);
  } else {
    const auto fields = TopicTraits<Msg>::fields(sample);
    check_fields(TopicTraits<Msg>::name, step, fields.data(), fields.size(), sending);
  }
}
// On receipt: check_data, except that a batch whose element i > 0 is bad is cut to its
// first i elements and the error returned (Reader throws it at the next take, as if that
// element had come alone): the elements before it are valid and get used.
template <class Msg>
std::exception_ptr check_received(Msg& sample, std::int64_t step) {
  if constexpr (is_batch<Msg>::value) {
    auto& elements = BatchTraits<Msg>::elements(sample);
    check_batch_size(TopicTraits<Msg>::name, elements.size(), step);
    for (std::size_t i = 0; i < elements.size(); ++i) {
      try {
        check_element(sample, i, step, false);
      } catch (const std::runtime_error&) {
        if (i == 0) throw;
        elements.resize(i);
        return std::current_exception();
      }
    }
  } else {
    check_data(sample, step, false);
  }
  return nullptr;
}
template <class Msg>
class Writer : public Endpoint {
 public:
  using Traits = TopicTraits<Msg>;

  // `consumer`: the member whose reader start-up waits for.
  Writer(Session& session, msg::Role consumer)
      : session_(session),
        consumer_(consumer),
        writer_(create_data_writer(session, Traits::name,
                                   eprosima::fastdds::dds::TypeSupport(new typename Traits::PubSubType()), &matched_)) {
    session_.add(this);
  }
  ~Writer() override {
    on_endpoint_deleted();
    if (std::uncaught_exceptions() > 0) session_.deliver_before_teardown(writer_);
    session_.remove(this);
    delete_data_writer(session_, writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Stamps run id, step (a batch: its first) and time, checks the values are finite,
  // writes; throws on failure.
  void write(Msg& sample, std::int64_t step) {
    const SessionConfig& config = session_.config();
    sample.run_id(config.run_id);
    sample.step(step);
    sample.t_ns(step * config.dt_ns);
    check_data(sample, step, true);
    if (!test_hook_.apply(sample, step)) return;
    session_.keep_alive();
    if (!writer_->write(&sample)) {
      throw DdsError(std::string("writing step ") + std::to_string(step) + " on topic '" + Traits::name +
                     "' failed: the history stayed full for max_blocking_time (a reader stopped acknowledging?)");
    }
  }

  std::string unmatched() const override {
    return writer_unmatched(writer_, Traits::name, matched_, session_, consumer_);
  }
  void wait_acknowledged() override {
    session_.wait_acknowledged(writer_, std::string("topic '") + Traits::name + "'");
  }

 private:
  Session& session_;
  msg::Role consumer_;
  MatchedReaders matched_;  // before writer_: the writer is deleted before it
  WriteHook<Msg> test_hook_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

template <class Msg>
class Reader : public Endpoint {
 public:
  using Traits = TopicTraits<Msg>;

  explicit Reader(Session& session)
      : session_(session),
        reader_(create_data_reader(session, Traits::name, eprosima::fastdds::dds::TypeSupport(
                                                              new typename Traits::PubSubType()))) {
    session_.add(this);
  }
  ~Reader() override {
    on_endpoint_deleted();
    session_.remove(this);
    delete_data_reader(session_, reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The lockstep wait: blocks until the sample of `step` arrived (it must be the next
  // one of this topic), watching for faults and signals meanwhile.
  Msg take(std::int64_t step) {
    for (;;) {
      if (std::optional<Msg> sample = try_take(step)) {
        session_.keep_alive();
        return *sample;
      }
      session_.on_idle();  // first: poll() may block in a send (a hung peer's shared-memory port)
      session_.poll();
      reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(
          0, static_cast<std::uint32_t>(std::chrono::nanoseconds(kWaitSlice).count())));
    }
  }

  // Without waiting: the sample of `step` (a batch: whose first step is `step`) if it has
  // arrived (checked as by take()).
  std::optional<Msg> try_take(std::int64_t step) {
    if (deferred_error_) std::rethrow_exception(deferred_error_);
    Msg sample;
    eprosima::fastdds::dds::SampleInfo info;
    for (;;) {
      ReturnCode rc = reader_->take_next_sample(&sample, &info);
      if (rc == ReturnCode::RETCODE_NO_DATA) return std::nullopt;
      check(rc, std::string("taking a sample of topic '") + Traits::name + "'");
      if (!info.valid_data) continue;
      if (!session_.from_member(Traits::producer, info.publication_handle)) {
        if (discarded_++ == 0) report_discarded(Traits::name, Traits::producer);
        continue;
      }
      check_header(Traits::name, sample.run_id(), sample.step(), sample.t_ns(), session_.config(), step);
      deferred_error_ = check_received(sample, step);
      const std::int64_t steps = steps_in(sample);
      received_ += steps;
      session_.note_received(Traits::producer, step + steps - 1);
      return sample;
    }
  }

  // Calls listener->on_data_available() on each arrival (StepLoop::watch).
  void set_arrival_listener(eprosima::fastdds::dds::DataReaderListener* listener) {
    check(reader_->set_listener(listener, eprosima::fastdds::dds::StatusMask::data_available()),
          std::string("setting the listener of topic '") + Traits::name + "'");
  }
  // Steps received (a batch counts its steps).
  std::int64_t received() const { return received_; }
  // Samples that arrived and were not taken yet.
  std::uint64_t unread() const { return reader_->get_unread_count(); }
  std::string unmatched() const override { return reader_unmatched(reader_, Traits::name); }

 private:
  Session& session_;
  eprosima::fastdds::dds::DataReader* reader_;
  std::int64_t received_ = 0;
  std::int64_t discarded_ = 0;  // samples of a writer that is not a member of the run
  std::exception_ptr deferred_error_;  // a bad element after the valid ones of a batch
};

// A batched topic's reader, one step at a time: the element of step k from the batch at
// hand, or from the next batch, which must start at step k (Reader checks it).
template <class Batch>
class BatchReader {
 public:
  using Element = typename BatchTraits<Batch>::Element;

  explicit BatchReader(Session& session) : reader_(session) {}

  // Without waiting: step's element if it is at hand or its batch has arrived.
  std::optional<Element> try_take(std::int64_t step) {
    if (!at_hand()) {
      std::optional<Batch> batch = reader_.try_take(step);
      if (!batch) return std::nullopt;
      hold(std::move(*batch));
    }
    return next(step);
  }
  // Blocks until step's element is there (Reader::take).
  Element take(std::int64_t step) {
    if (!at_hand()) hold(reader_.take(step));
    return next(step);
  }
  // Whether the batch at hand still has elements.
  bool at_hand() const { return next_ < BatchTraits<Batch>::elements(batch_).size(); }
  // Batches that arrived and were not taken yet.
  std::uint64_t unread() const { return reader_.unread(); }
  // Steps received.
  std::int64_t received() const { return reader_.received(); }
  void set_arrival_listener(eprosima::fastdds::dds::DataReaderListener* listener) {
    reader_.set_arrival_listener(listener);
  }

 private:
  void hold(Batch batch) {
    batch_ = std::move(batch);
    next_ = 0;
  }
  Element next(std::int64_t step) {
    if (step != batch_.step() + static_cast<std::int64_t>(next_)) {
      throw std::logic_error(std::string("topic '") + TopicTraits<Batch>::name + "': step " + std::to_string(step) +
                             " asked for, the batch at hand has step " +
                             std::to_string(batch_.step() + static_cast<std::int64_t>(next_)) + " next");
    }
    return BatchTraits<Batch>::elements(batch_)[next_++];
  }

  Reader<Batch> reader_;
  Batch batch_;
  std::size_t next_ = 0;
};

// A batched topic's writer, one step at a time: add() keeps the element of the next step;
// send() writes what it keeps as one batch. The caller decides when (full(), before it
// waits, at the end), since a batch held back can hold up its readers.
template <class Batch>
class BatchWriter {
 public:
  using Element = typename BatchTraits<Batch>::Element;

  BatchWriter(Session& session, msg::Role consumer) : writer_(session, consumer) {
    BatchTraits<Batch>::elements(pending_).reserve(kBatchSteps);
    BatchTraits<Batch>::elements(sending_).reserve(kBatchSteps);
  }

  // Keeps step's element; steps must be consecutive and the batch not full.
  void add(const Element& element, std::int64_t step) {
    auto& elements = BatchTraits<Batch>::elements(pending_);
    if (elements.empty()) {
      first_ = step;
    } else if (step != first_ + static_cast<std::int64_t>(elements.size()) || elements.size() >= kBatchSteps) {
      throw std::logic_error(std::string("topic '") + TopicTraits<Batch>::name + "': step " + std::to_string(step) +
                             " added to a batch of " + std::to_string(elements.size()) + " from step " +
                             std::to_string(first_));
    }
    elements.push_back(element);
  }
  bool full() const { return BatchTraits<Batch>::elements(pending_).size() >= kBatchSteps; }
  bool empty() const { return BatchTraits<Batch>::elements(pending_).empty(); }
  // Writes the batch kept, if any (Writer::write: checked, throws on failure). Two
  // batches take turns, so that neither allocates once both have been used.
  void send() {
    if (empty()) return;
    std::swap(pending_, sending_);
    BatchTraits<Batch>::elements(pending_).clear();  // first: a failed write is not tried again
    writer_.write(sending_, first_);
  }

 private:
  Writer<Batch> writer_;
  Batch pending_;
  Batch sending_;
  std::int64_t first_ = 0;
};

}  // namespace gyrocosim::dds

#pragma once
// Writer<Msg> and Reader<Msg>: RAII owners of one data writer / reader of a data topic,
// registered with the Session so that start-up waits until they matched and the end of
// run waits until the last samples were acknowledged. Declare them after the Session
// (they are deleted first).
#include <cmath>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/test_hooks.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace gyrocosim::dds {

// Non-template parts (endpoints.cpp).
eprosima::fastdds::dds::DataWriter* create_data_writer(Session& session, const char* topic,
                                                       eprosima::fastdds::dds::TypeSupport type);
eprosima::fastdds::dds::DataReader* create_data_reader(Session& session, const char* topic,
                                                       eprosima::fastdds::dds::TypeSupport type);
void delete_data_writer(Session& session, eprosima::fastdds::dds::DataWriter* writer) noexcept;
void delete_data_reader(Session& session, eprosima::fastdds::dds::DataReader* reader) noexcept;
std::string writer_unmatched(eprosima::fastdds::dds::DataWriter* writer, const char* topic, int expected_readers);
std::string reader_unmatched(eprosima::fastdds::dds::DataReader* reader, const char* topic);
// Throw std::runtime_error naming topic, expected and received step/run, or the field.
void check_header(const char* topic, std::uint64_t run_id, std::int64_t step, std::int64_t t_ns,
                  const SessionConfig& config, std::int64_t expected_step);
void check_fields(const char* topic, std::int64_t step, const Field* fields, std::size_t count, bool sending);
void report_corruption(const char* topic, const Corruption& corruption);
void report_discarded(const char* topic, msg::Role producer);
// The first endpoint deleted marks the way out: arms the exit watchdog (exit.hpp).
void on_endpoint_deleted() noexcept;

// What Writer and Reader need of a sample's steps. A sample carries one step, except a
// RecordBatch (the non-template overloads, endpoints.cpp), whose header is its first step.
template <class Msg>
std::int64_t steps_in(const Msg& /*sample*/) {
  return 1;
}
std::int64_t steps_in(const msg::RecordBatch& batch);
// Throws naming the topic, the step and the first field that is not finite.
template <class Msg>
void check_data(const Msg& sample, std::int64_t step, bool sending) {
  const auto fields = TopicTraits<Msg>::fields(sample);
  check_fields(TopicTraits<Msg>::name, step, fields.data(), fields.size(), sending);
}
void check_data(const msg::RecordBatch& batch, std::int64_t step, bool sending);
// On receipt: check_data, except that a batch whose record i > 0 is bad is cut to its
// first i records and the error returned (Reader throws it at the next take, as if that
// record had come alone): the records before it are valid and get recorded.
template <class Msg>
std::exception_ptr check_received(const Msg& sample, std::int64_t step) {
  check_data(sample, step, false);
  return nullptr;
}
std::exception_ptr check_received(msg::RecordBatch& batch, std::int64_t step);
template <class Msg>
std::vector<std::string> data_field_names(const Msg& sample) {
  std::vector<std::string> names;
  for (const Field& f : TopicTraits<Msg>::fields(sample)) names.emplace_back(f.first);
  return names;
}
std::vector<std::string> data_field_names(const msg::RecordBatch& batch);
// Test only: sets a data field of the sample's step `index` (0 but in a batch); keeps only
// the sample's first `count` steps (a batch; never called with a single step).
template <class Msg>
void set_data(Msg& sample, std::size_t /*index*/, const std::string& field, double value) {
  TopicTraits<Msg>::set(sample, field, value);
}
void set_data(msg::RecordBatch& batch, std::size_t index, const std::string& field, double value);
template <class Msg>
void keep_first_steps(Msg& /*sample*/, std::size_t /*count*/) {}
void keep_first_steps(msg::RecordBatch& batch, std::size_t count);

template <class Msg>
class Writer : public Endpoint {
 public:
  using Traits = TopicTraits<Msg>;

  // `expected_readers`: how many readers start-up waits for (the protocol's consumers).
  Writer(Session& session, int expected_readers)
      : session_(session),
        expected_readers_(expected_readers),
        corruption_(corruption_for(Traits::label, field_names())),
        writer_(create_data_writer(session, Traits::name, eprosima::fastdds::dds::TypeSupport(
                                                              new typename Traits::PubSubType()))) {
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
    const std::int64_t end = step + steps_in(sample);  // one past the sample's last step
    if (corruption_ && corruption_->step >= step && corruption_->step < end) {
      report_corruption(Traits::name, *corruption_);
    }
    if (corruption_ && corruption_->withhold && end > corruption_->step) {
      if (step >= corruption_->step) return;
      keep_first_steps(sample, static_cast<std::size_t>(corruption_->step - step));
    } else if (corruption_ && corruption_->step >= step && corruption_->step < end) {
      corrupt(sample, static_cast<std::size_t>(corruption_->step - step));
    }
    session_.keep_alive();
    if (!writer_->write(&sample)) {
      throw DdsError(std::string("writing step ") + std::to_string(step) + " on topic '" + Traits::name +
                     "' failed: the history stayed full for max_blocking_time (a reader stopped acknowledging?)");
    }
  }

  std::string unmatched() const override { return writer_unmatched(writer_, Traits::name, expected_readers_); }
  void wait_acknowledged() override {
    session_.wait_acknowledged(writer_, std::string("topic '") + Traits::name + "'");
  }

 private:
  static std::vector<std::string> field_names() { return data_field_names(Msg()); }
  // TEST ONLY (GYROCOSIM_TEST_CORRUPT, test_hooks.hpp): the corruption of the sample's
  // step `index` (a header field: the sample's header).
  void corrupt(Msg& sample, std::size_t index) {
    const Corruption& c = *corruption_;
    if (c.field == "step") {
      sample.step(static_cast<std::int64_t>(c.header));
    } else if (c.field == "run_id") {
      sample.run_id(c.header);
    } else {
      set_data(sample, index, c.field, c.value);
    }
  }

  Session& session_;
  int expected_readers_;
  std::optional<Corruption> corruption_;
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
  std::exception_ptr deferred_error_;  // a bad record after the valid ones of a batch
};

}  // namespace gyrocosim::dds

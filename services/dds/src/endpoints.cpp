#include "gyrocosim/dds/endpoints.hpp"

#include <algorithm>
#include <exception>
#include <iostream>
#include <sstream>

#include "gyrocosim/dds/exit.hpp"

namespace gyrocosim::dds {

namespace fdds = eprosima::fastdds::dds;

void MatchedReaders::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& handle = status.last_subscription_handle;
  if (status.current_count_change > 0) {
    handles_.push_back(handle);
  } else if (status.current_count_change < 0) {
    handles_.erase(std::remove(handles_.begin(), handles_.end(), handle), handles_.end());
  }
}

std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> MatchedReaders::handles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return handles_;
}

fdds::DataWriter* create_data_writer(Session& session, const char* topic, fdds::TypeSupport type,
                                     MatchedReaders* matched) {
  Participant& participant = session.participant();
  fdds::Topic* t = participant.topic(topic, type);
  fdds::DataWriterQos qos = data_writer_qos(participant, topic);
  return check_created(participant.publisher()->create_datawriter(t, qos, matched,
                                                                  fdds::StatusMask::publication_matched()),
                       std::string("the writer of topic '") + topic + "'");
}

fdds::DataReader* create_data_reader(Session& session, const char* topic, fdds::TypeSupport type) {
  Participant& participant = session.participant();
  fdds::Topic* t = participant.topic(topic, type);
  fdds::DataReaderQos qos = data_reader_qos(participant, topic);
  return check_created(participant.subscriber()->create_datareader(t, qos, nullptr),
                       std::string("the reader of topic '") + topic + "'");
}

void delete_data_writer(Session& session, fdds::DataWriter* writer) noexcept {
  ReturnCode rc = session.participant().publisher()->delete_datawriter(writer);
  if (rc != ReturnCode::RETCODE_OK) std::cerr << "warning: deleting a data writer: " << return_code_name(rc) << "\n";
}

void delete_data_reader(Session& session, fdds::DataReader* reader) noexcept {
  ReturnCode rc = session.participant().subscriber()->delete_datareader(reader);
  if (rc != ReturnCode::RETCODE_OK) std::cerr << "warning: deleting a data reader: " << return_code_name(rc) << "\n";
}

void on_endpoint_deleted() noexcept {
  // Unwinding: this service's own failure, unless a peer's or a signal armed it first.
  arm_exit_watchdog(std::uncaught_exceptions() > 0 ? kExitFailed : 0);
}

std::string writer_unmatched(fdds::DataWriter* writer, const char* topic, const MatchedReaders& matched,
                             const Session& session, msg::Role consumer) {
  const auto handles = matched.handles();
  for (const auto& h : handles) {
    if (session.from_member(consumer, h)) return {};
  }
  std::ostringstream text;
  text << "writer '" << topic << "' has not matched the reader of the " << role_name(consumer) << " (matched "
       << handles.size() << " other reader" << (handles.size() == 1 ? "" : "s") << ")";
  fdds::OfferedIncompatibleQosStatus incompatible;
  if (writer->get_offered_incompatible_qos_status(incompatible) == ReturnCode::RETCODE_OK &&
      incompatible.total_count > 0) {
    text << " (a reader with incompatible QoS was refused, policy id " << incompatible.last_policy_id << ")";
  }
  return text.str();
}

std::string reader_unmatched(fdds::DataReader* reader, const char* topic) {
  fdds::SubscriptionMatchedStatus matched;
  check(reader->get_subscription_matched_status(matched), std::string("reading the match status of '") + topic + "'");
  if (matched.current_count > 1) {
    throw Refused(std::string("topic '") + topic + "' has " + std::to_string(matched.current_count) +
                             " writers: a second instance of its service is running on this domain");
  }
  if (matched.current_count == 1) return {};
  std::ostringstream text;
  text << "reader '" << topic << "' has no writer";
  fdds::RequestedIncompatibleQosStatus incompatible;
  if (reader->get_requested_incompatible_qos_status(incompatible) == ReturnCode::RETCODE_OK &&
      incompatible.total_count > 0) {
    text << " (a writer with incompatible QoS was refused, policy id " << incompatible.last_policy_id << ")";
  }
  return text.str();
}

void check_header(const char* topic, std::uint64_t run_id, std::int64_t step, std::int64_t t_ns,
                  const SessionConfig& config, std::int64_t expected_step) {
  if (run_id != config.run_id) {
    std::ostringstream text;
    text << "topic '" << topic << "': refused a sample of run 0x" << std::hex << run_id << " (this run is 0x"
         << config.run_id << std::dec << "): another co-simulation publishes on domain " << config.domain;
    throw BadSample(text.str());
  }
  if (step != expected_step) {
    std::ostringstream text;
    text << "topic '" << topic << "': expected step " << expected_step << ", received step " << step
         << (step > expected_step ? " (steps went missing)" : " (a step went back or came twice)");
    if (expected_step == 0) text << "; this service joined a run already under way?";
    throw BadSample(text.str());
  }
  if (t_ns != step * config.dt_ns) {
    std::ostringstream text;
    text << "topic '" << topic << "', step " << step << ": t_ns = " << t_ns << " but step * dt_ns = "
         << step * config.dt_ns << " (the services disagree on cosim.dt)";
    throw BadSample(text.str());
  }
}

void check_batch_size(const char* topic, std::size_t count, std::int64_t step) {
  if (count >= 1 && count <= kBatchSteps) return;
  std::ostringstream text;
  text << "topic '" << topic << "', step " << step << ": a batch of " << count << " steps (1 to " << kBatchSteps
       << " allowed) (received)";
  throw BadSample(text.str());
}

void check_fields(const char* topic, std::int64_t step, const Field* fields, std::size_t count, bool sending) {
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(fields[i].second)) {
      std::ostringstream text;
      text << "topic '" << topic << "', step " << step << ": field '" << fields[i].first << "' is "
           << fields[i].second << (sending ? " (refused to publish it)" : " (received)");
      throw BadSample(text.str());
    }
  }
}

void report_discarded(const char* topic, msg::Role producer) {
  std::cerr << "warning: topic '" << topic << "': discarding the samples of a writer that is not this run's "
            << role_name(producer) << " (a second instance?)\n";
}

}  // namespace gyrocosim::dds

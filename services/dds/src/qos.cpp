#include "gyrocosim/dds/qos.hpp"

#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/session.hpp"

namespace gyrocosim::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

void require_reliable(const fdds::ReliabilityQosPolicy& reliability, const std::string& profile) {
  if (reliability.kind != fdds::RELIABLE_RELIABILITY_QOS) {
    throw DdsError("QoS profile '" + profile + "': reliability must be RELIABLE (a lockstep loop that must "
                   "lose nothing cannot use BEST_EFFORT)");
  }
}

void require_durability(const fdds::DurabilityQosPolicy& durability, fdds::DurabilityQosPolicyKind kind,
                        const std::string& profile) {
  if (durability.kind != kind) {
    throw DdsError("QoS profile '" + profile + "': durability must be " +
                   (kind == fdds::VOLATILE_DURABILITY_QOS ? "VOLATILE" : "TRANSIENT_LOCAL"));
  }
}

// Every data history must hold the largest number of samples the flow control lets be
// in flight; a shorter KEEP_LAST would overwrite, a smaller KEEP_ALL limit would block.
void require_depth(const fdds::HistoryQosPolicy& history, const fdds::ResourceLimitsQosPolicy& limits,
                   const std::string& profile) {
  const std::int32_t need = kMinHistoryDepth;
  if (history.kind == fdds::KEEP_LAST_HISTORY_QOS && history.depth < need) {
    throw DdsError("QoS profile '" + profile + "': KEEP_LAST depth " + std::to_string(history.depth) +
                   " is below the " + std::to_string(need) + " samples the flow control may have in flight");
  }
  if (limits.max_samples > 0 && limits.max_samples < need) {
    throw DdsError("QoS profile '" + profile + "': resource_limits.max_samples " +
                   std::to_string(limits.max_samples) + " is below the " + std::to_string(need) +
                   " samples the flow control may have in flight");
  }
  if (limits.max_samples_per_instance > 0 && limits.max_samples_per_instance < need) {
    throw DdsError("QoS profile '" + profile + "': resource_limits.max_samples_per_instance " +
                   std::to_string(limits.max_samples_per_instance) + " is below " + std::to_string(need));
  }
}

// MANUAL_BY_TOPIC, asserted by the service's main thread (Session::keep_alive): it detects
// a hung main thread, not only a dead process, and Fast DDS 2.9 tracks it per writer
// (its AUTOMATIC liveliness is not participant-aware: any live participant keeps every
// automatic writer alive, eProsima/Fast-DDS#4373, fixed only in later versions).
void set_liveliness(fdds::LivelinessQosPolicy& liveliness, double lease_s) {
  liveliness.kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  liveliness.lease_duration = eprosima::fastrtps::Duration_t(static_cast<long double>(lease_s));
}

}  // namespace

fdds::DataWriterQos data_writer_qos(Participant& participant, const std::string& topic) {
  fdds::DataWriterQos qos;
  check(participant.publisher()->get_datawriter_qos_from_profile(kDataWriterProfile, qos),
        std::string("reading the QoS profile '") + kDataWriterProfile + "' for topic '" + topic + "'");
  require_reliable(qos.reliability(), kDataWriterProfile);
  require_depth(qos.history(), qos.resource_limits(), kDataWriterProfile);
  return qos;
}

fdds::DataReaderQos data_reader_qos(Participant& participant, const std::string& topic) {
  fdds::DataReaderQos qos;
  check(participant.subscriber()->get_datareader_qos_from_profile(kDataReaderProfile, qos),
        std::string("reading the QoS profile '") + kDataReaderProfile + "' for topic '" + topic + "'");
  require_reliable(qos.reliability(), kDataReaderProfile);
  require_depth(qos.history(), qos.resource_limits(), kDataReaderProfile);
  return qos;
}

fdds::DataWriterQos status_writer_qos(Participant& participant, double liveliness_timeout_s) {
  fdds::DataWriterQos qos;
  check(participant.publisher()->get_datawriter_qos_from_profile(kStatusWriterProfile, qos),
        std::string("reading the QoS profile '") + kStatusWriterProfile + "'");
  require_reliable(qos.reliability(), kStatusWriterProfile);
  require_durability(qos.durability(), fdds::TRANSIENT_LOCAL_DURABILITY_QOS, kStatusWriterProfile);
  set_liveliness(qos.liveliness(), liveliness_timeout_s);
  return qos;
}

fdds::DataReaderQos status_reader_qos(Participant& participant, double liveliness_timeout_s) {
  fdds::DataReaderQos qos;
  check(participant.subscriber()->get_datareader_qos_from_profile(kStatusReaderProfile, qos),
        std::string("reading the QoS profile '") + kStatusReaderProfile + "'");
  require_reliable(qos.reliability(), kStatusReaderProfile);
  require_durability(qos.durability(), fdds::TRANSIENT_LOCAL_DURABILITY_QOS, kStatusReaderProfile);
  set_liveliness(qos.liveliness(), liveliness_timeout_s);
  return qos;
}

fdds::DataReaderQos observer_reader_qos(Participant& participant, const std::string& topic) {
  const char* profile = topic == kStatusTopic ? kStatusReaderProfile : kDataReaderProfile;
  fdds::DataReaderQos qos;
  check(participant.subscriber()->get_datareader_qos_from_profile(profile, qos),
        std::string("reading the QoS profile '") + profile + "' for an observer of topic '" + topic + "'");
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = kObserverDepth;
  // Only the latest samples matter to an observer: a small bounded history, preallocated.
  fdds::ResourceLimitsQosPolicy& limits = qos.resource_limits();
  limits.max_instances = 1;
  limits.max_samples = kObserverDepth;
  limits.max_samples_per_instance = kObserverDepth;
  limits.allocated_samples = kObserverDepth;
  return qos;
}

}  // namespace gyrocosim::dds

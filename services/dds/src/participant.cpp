#include "gyrocosim/dds/participant.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include "gyrocosim/dds/error.hpp"

namespace gyrocosim::dds {

namespace fdds = eprosima::fastdds::dds;

// Counts the DATA submessages the lossy test transport let through (it drops every
// (100 / P)-th deterministically, before this filter is asked).
struct LossyTransportStats {
  int percent = 0;
  std::atomic<std::uint64_t> passed{0};
};

namespace {

// -1 when the variable is not set; else the percentage, or DdsError naming it.
int drop_percent_from_environment() {
  const char* text = std::getenv(kDropPercentVariable);
  if (text == nullptr) return -1;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*text == '\0' || *end != '\0' || value < 0 || value > 100) {
    throw DdsError(std::string(kDropPercentVariable) + "=" + text + ": expected an integer in [0, 100] (test only)");
  }
  return static_cast<int>(value);
}

// TEST ONLY: the lossy UDPv4 test transport on loopback instead of the profile's transports.
std::shared_ptr<LossyTransportStats> use_lossy_transport(fdds::DomainParticipantQos& qos, int percent) {
  auto stats = std::make_shared<LossyTransportStats>();
  stats->percent = percent;
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->dropDataMessagesPercentage = static_cast<std::uint8_t>(percent);
  udp->drop_data_messages_filter_ = [stats](eprosima::fastrtps::rtps::CDRMessage_t&) {
    stats->passed.fetch_add(1, std::memory_order_relaxed);
    return false;
  };
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);
  qos.transport().use_builtin_transports = false;
  return stats;
}

}  // namespace

void load_profiles(const std::string& profile_file) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // The file named by FASTRTPS_DEFAULT_PROFILES_FILE (or DEFAULT_FASTRTPS_PROFILES.xml in
  // the current directory) is only read on demand: read it now, before looking up profiles.
  check(factory->load_profiles(), "loading the default Fast DDS profiles");
  if (!profile_file.empty()) {
    check(factory->load_XML_profiles_file(profile_file),
          "loading the Fast DDS profile file '" + profile_file + "'");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) != ReturnCode::RETCODE_OK) {
    const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    std::string where = !profile_file.empty() ? "in '" + profile_file + "'"
                        : env != nullptr      ? "in '" + std::string(env) + "' (FASTRTPS_DEFAULT_PROFILES_FILE)"
                                              : "(no --profile given and FASTRTPS_DEFAULT_PROFILES_FILE not set)";
    throw DdsError(std::string("Fast DDS participant profile '") + kParticipantProfile + "' not found " + where +
                   ": pass --profile deploy/profiles/local.xml or start the service through "
                   "deploy/launch/<service>.sh");
  }
}

Participant::Participant(int domain, const std::string& name) : domain_(domain), name_(name) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  check(factory->get_participant_qos_from_profile(kParticipantProfile, qos),
        std::string("reading the participant profile '") + kParticipantProfile + "'");
  qos.name(name);
  const int drop_percent = drop_percent_from_environment();
  if (drop_percent >= 0) {
    lossy_ = use_lossy_transport(qos, drop_percent);
    std::cerr << name << ": TEST ONLY (" << kDropPercentVariable << "): UDPv4 on 127.0.0.1 dropping "
              << drop_percent << " % of the DATA submessages, shared memory off\n";
  }
  participant_ = check_created(factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos),
                               "the DDS participant on domain " + std::to_string(domain));
  try {
    publisher_ = check_created(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT), "the publisher");
    subscriber_ = check_created(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT), "the subscriber");
  } catch (...) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw;
  }
}

Participant::~Participant() {
  // A destructor cannot throw: a failure to clean up is reported, not hidden.
  auto report = [](const ReturnCode& rc, const char* what) {
    if (rc != ReturnCode::RETCODE_OK) std::cerr << "warning: " << what << ": " << return_code_name(rc) << "\n";
  };
  if (publisher_ != nullptr) report(participant_->delete_publisher(publisher_), "deleting the publisher");
  if (subscriber_ != nullptr) report(participant_->delete_subscriber(subscriber_), "deleting the subscriber");
  for (auto& [name, topic] : topics_) report(participant_->delete_topic(topic), "deleting a topic");
  report(participant_->delete_contained_entities(), "deleting the participant's remaining entities");
  report(fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_),
         "deleting the participant");
  if (lossy_) {
    // Each drop is decided before the filter counts: passed = (100 - P) % of the total.
    const auto passed = lossy_->passed.load();
    const auto dropped = lossy_->percent >= 100 ? 0 : passed * static_cast<unsigned>(lossy_->percent) /
                                                          static_cast<unsigned>(100 - lossy_->percent);
    std::cerr << name_ << ": TEST ONLY (" << kDropPercentVariable << "): " << passed
              << " DATA submessages sent, about " << dropped << " dropped\n";
  }
}

fdds::Topic* Participant::topic(const std::string& name, fdds::TypeSupport type) {
  auto found = topics_.find(name);
  if (found != topics_.end()) return found->second;
  check(type.register_type(participant_), "registering type '" + type.get_type_name() + "'");
  fdds::Topic* topic = check_created(
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT), "topic '" + name + "'");
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace gyrocosim::dds

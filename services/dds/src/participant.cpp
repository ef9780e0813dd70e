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

// What the lossy test transport did: datagrams carrying user data, and how many it dropped.
struct LossyTransportStats {
  unsigned percent = 0;
  std::atomic<std::uint64_t> datagrams{0};
  std::atomic<std::uint64_t> dropped{0};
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

// True if the RTPS message holds a DATA submessage of a user-defined writer (the data and
// status topics); discovery and liveliness writers are builtin entities (kind 0xC_).
bool carries_user_data(const unsigned char* b, std::uint32_t length) {
  constexpr unsigned char kData = 0x15, kPad = 0x01, kInfoTs = 0x09;
  if (length < 20 || b[0] != 'R' || b[1] != 'T' || b[2] != 'P' || b[3] != 'S') return false;
  std::uint32_t pos = 20;  // after the RTPS header
  while (pos + 4 <= length) {
    const unsigned char id = b[pos];
    const bool little = (b[pos + 1] & 1) != 0;
    const std::uint32_t size = little ? (b[pos + 2] | (b[pos + 3] << 8)) : ((b[pos + 2] << 8) | b[pos + 3]);
    const std::uint32_t body = pos + 4;
    // DATA: extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4); the kind is writerId's last octet.
    if (id == kData && body + 12 <= length && (b[body + 11] & 0xC0) == 0) return true;
    if (size == 0 && id != kPad && id != kInfoTs) break;  // the last submessage
    pos = body + size;
  }
  return false;
}

// TEST ONLY: the lossy UDPv4 test transport on loopback instead of the profile's transports.
// It drops every (100 / P)-th datagram that carries user data, whatever else it carries.
// Not dropDataMessagesPercentage: that one drops the whole datagram as soon as one of its
// DATA submessages comes up, so at 30 % every datagram with 4 or more samples (the
// repairs after a loss) is dropped, and a reliable writer can never catch up - an
// artefact of the shim; a network loses datagrams whatever they hold.
std::shared_ptr<LossyTransportStats> use_lossy_transport(fdds::DomainParticipantQos& qos, int percent) {
  auto stats = std::make_shared<LossyTransportStats>();
  stats->percent = static_cast<unsigned>(percent);
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->messages_filter_ = [stats](eprosima::fastrtps::rtps::CDRMessage_t& message) {
    if (!carries_user_data(message.buffer, message.length)) return false;
    const std::uint64_t n = stats->datagrams.fetch_add(1) + 1;
    const bool drop = n * stats->percent / 100 != (n - 1) * stats->percent / 100;
    if (drop) stats->dropped.fetch_add(1);
    return drop;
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

std::string run_partition(std::uint64_t run_id) {
  char text[32];
  std::snprintf(text, sizeof text, "gyrocosim.run.%016llx", static_cast<unsigned long long>(run_id));
  return text;
}

Participant::Participant(int domain, const std::string& name, const std::string& partition) : name_(name) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  check(factory->get_participant_qos_from_profile(kParticipantProfile, qos),
        std::string("reading the participant profile '") + kParticipantProfile + "'");
  qos.name(name);
  const int drop_percent = drop_percent_from_environment();
  if (drop_percent >= 0) {
    lossy_ = use_lossy_transport(qos, drop_percent);
    std::cerr << name << ": TEST ONLY (" << kDropPercentVariable << "): UDPv4 on 127.0.0.1 dropping "
              << drop_percent << " % of the datagrams with user data, shared memory off\n";
  }
  participant_ = check_created(factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos),
                               "the DDS participant on domain " + std::to_string(domain));
  try {
    fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
    publisher_qos.partition().push_back(partition.c_str());
    publisher_ = check_created(participant_->create_publisher(publisher_qos), "the publisher");
    fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    subscriber_qos.partition().push_back(partition.c_str());
    subscriber_ = check_created(participant_->create_subscriber(subscriber_qos), "the subscriber in partition '" + partition + "'");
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
    std::cerr << name_ << ": TEST ONLY (" << kDropPercentVariable << "): dropped " << lossy_->dropped.load()
              << " of " << lossy_->datagrams.load() << " datagrams with user data\n";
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

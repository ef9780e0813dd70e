#include "gyrocosim/dds/participant.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/test_hooks.hpp"

namespace gyrocosim::dds {

namespace fdds = eprosima::fastdds::dds;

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

std::string role_partition(const std::string& role_name) { return "gyrocosim.from." + role_name; }

// The partitions of every remote writer discovered, by GUID (a Fast DDS thread writes, the
// main thread reads). Fast DDS 2.9.1's DataReader::get_matched_publication_data() is not
// implemented, so this is where a reader learns who a writer is.
class Participant::DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    // Kept when the writer leaves: its last samples (a FAILED, say) may be taken after that.
    // A run discovers a handful of writers, so the map stays small.
    std::lock_guard<std::mutex> lock(mutex_);
    writers_[eprosima::fastrtps::rtps::InstanceHandle_t(info.info.guid())] = info.info.m_qos.m_partition.names();
  }
  std::optional<std::vector<std::string>> find(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto found = writers_.find(handle);
    if (found == writers_.end()) return std::nullopt;
    return found->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::vector<std::string>> writers_;
};

Participant::Participant(int domain, const std::string& name, const std::string& partition,
                         const std::string& writer_partition)
    : name_(name), discovery_(std::make_unique<DiscoveryListener>()) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  check(factory->get_participant_qos_from_profile(kParticipantProfile, qos),
        std::string("reading the participant profile '") + kParticipantProfile + "'");
  qos.name(name);
  for (const auto& property : qos.properties().properties()) {
    if (property.name() == "dds.sec.access.plugin" && !property.value().empty()) secure_ = true;
  }
  lossy_ = use_lossy_transport_if_asked(qos, name);
  // StatusMask none: discovery is reported all the same, and no entity's status (above
  // all data_on_readers, which would replace the readers' on_data_available) comes here.
  participant_ = check_created(factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos,
                                                           discovery_.get(), fdds::StatusMask::none()),
                               "the DDS participant on domain " + std::to_string(domain));
  try {
    fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
    publisher_qos.partition().push_back(partition.c_str());
    if (!writer_partition.empty()) publisher_qos.partition().push_back(writer_partition.c_str());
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
}

std::optional<std::vector<std::string>> Participant::writer_partitions(
    const eprosima::fastrtps::rtps::InstanceHandle_t& publication) const {
  return discovery_->find(publication);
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

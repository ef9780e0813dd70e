#pragma once
// RAII owner of a DomainParticipant, its one Publisher and one Subscriber, and its
// topics. Writers and readers are owned by Writer<>/Reader<> (endpoints.hpp), which are
// declared after the participant and so deleted before it; the destructor deletes what
// is left (topics, publisher, subscriber) and then the participant, in that order.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace gyrocosim::dds {

// The names of the profiles every service looks up in the XML file (deploy/profiles/).
inline constexpr const char* kParticipantProfile = "gyrocosim_participant";
inline constexpr const char* kDataWriterProfile = "gyrocosim_data_writer";
inline constexpr const char* kDataReaderProfile = "gyrocosim_data_reader";
inline constexpr const char* kStatusWriterProfile = "gyrocosim_status_writer";
inline constexpr const char* kStatusReaderProfile = "gyrocosim_status_reader";


// Loads `profile_file` (if not empty) into the participant factory and checks that the
// participant profile exists; otherwise the profiles must come from the file named by
// FASTRTPS_DEFAULT_PROFILES_FILE (set by deploy/launch/*.sh). Throws DdsError.
void load_profiles(const std::string& profile_file);

class LossyTransport;

// Runs share a domain: every endpoint of a run lives in the DDS partition of its run id,
// so that samples of another run never reach its readers (a partition is matched before
// any sample is sent). An observer that lists the runs subscribes to kAnyRunPartition.
std::string run_partition(std::uint64_t run_id);  // "gyrocosim.run.<16 hex digits>"
inline constexpr const char* kAnyRunPartition = "gyrocosim.run.*";
// Identity: each member's writers are also in "gyrocosim.from.<role>", a partition that only
// that role's identity is granted to publish in (deploy/security/make-certs.sh). With DDS
// Security on, Fast DDS refuses a writer in a partition its grant does not allow, locally
// and in every peer (the permissions are signed by the CA and tied to the authenticated
// certificate), so a writer's partitions say which identity it speaks for.
std::string role_partition(const std::string& role_name);  // "gyrocosim.from.<role>"

class Participant {
 public:
  // The publisher and the subscriber are in `partition` (run_partition or kAnyRunPartition);
  // the publisher also in `writer_partition` if not empty (role_partition).
  Participant(int domain, const std::string& name, const std::string& partition,
              const std::string& writer_partition = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

  // The topic of that name, created (and its type registered) on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  // Whether the profile turns DDS Security on (an access control plugin is set).
  bool secure() const { return secure_; }
  // The partitions of a remote writer as its discovery announced them (the publication
  // handle of a sample), or nothing if it has not been discovered (yet).
  std::optional<std::vector<std::string>> writer_partitions(
      const eprosima::fastrtps::rtps::InstanceHandle_t& publication) const;

 private:
  class DiscoveryListener;
  std::string name_;
  bool secure_ = false;
  std::unique_ptr<DiscoveryListener> discovery_;  // outlives participant_
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::shared_ptr<LossyTransport> lossy_;  // TEST ONLY (test_hooks.hpp): GYROCOSIM_TEST_DROP_PERCENT
};

}  // namespace gyrocosim::dds

// gyro-intruder: a participant that tries to take over the gyrocompass loop. It joins the
// domain with whatever Fast DDS profile FASTRTPS_DEFAULT_PROFILES_FILE names (no
// security, a forged identity, or a valid identity without the permission), publishes
// torques stamped with the run's id and steps as fast as it can, and listens on the
// measurements and status topics (not on torques: its own writer would match it). On exit (SIGTERM/SIGINT or --duration) it
// prints what it achieved, one "key=value" per line, for tests/security to judge:
//   participant=created|refused   writer=created|refused   writes=N
//   writer_matched=N (readers its torques writer ever matched)
//   reader_matched=N (writers its readers ever matched)   samples=N (samples received)
//   participants=N (remote participants it discovered)
//   authorized=N / unauthorized=N (DDS Security authentication results it was told of)
//   gyro-intruder --domain N --run-id ID --steps N --dt-ns N [--duration S]
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "gyrocosim_topics.h"
#include "gyrocosim_topicsPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::atomic<int> g_stop{0};
extern "C" void on_signal(int signal_number) { g_stop.store(signal_number); }

struct Options {
  int domain = -1;
  std::uint64_t run_id = 0;
  std::int64_t steps = -1;
  std::int64_t dt_ns = 0;
  double duration_s = 600.0;
};

Options parse(int argc, char** argv) {
  Options o;
  bool have_run_id = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value (or is unknown)");
    const std::string value = argv[++i];
    if (arg == "--domain") {
      o.domain = std::stoi(value);
    } else if (arg == "--run-id") {
      o.run_id = std::stoull(value, nullptr, 0);
      have_run_id = true;
    } else if (arg == "--steps") {
      o.steps = std::stoll(value);
    } else if (arg == "--dt-ns") {
      o.dt_ns = std::stoll(value);
    } else if (arg == "--duration") {
      o.duration_s = std::stod(value);
    } else {
      throw std::invalid_argument("unknown option " + arg);
    }
  }
  if (o.domain < 0 || o.domain > 232) throw std::invalid_argument("--domain in [0, 232] is required");
  if (!have_run_id) throw std::invalid_argument("--run-id is required");
  if (o.steps < 0) throw std::invalid_argument("--steps N (>= 0) is required");
  if (o.dt_ns <= 0) throw std::invalid_argument("--dt-ns N (> 0) is required");
  if (!(o.duration_s > 0.0)) throw std::invalid_argument("--duration must be positive");
  return o;
}

void check(const ReturnCode& rc, const std::string& what) {
  if (rc != ReturnCode::RETCODE_OK) throw std::runtime_error(what + " failed (return code " +
                                                             std::to_string(rc()) + ")");
}

// Runs in Fast DDS threads: only counts.
class Listener : public fdds::DomainParticipantListener {
 public:
  std::atomic<int> participants{0}, authorized{0}, unauthorized{0};

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++participants;
  }
#if HAVE_SECURITY
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      ++authorized;
    } else {
      ++unauthorized;
    }
  }
#endif
};

template <class Msg>
std::int64_t drain(fdds::DataReader* reader) {
  std::int64_t n = 0;
  Msg sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
    if (info.valid_data) ++n;
  }
  return n;
}

int run(const Options& o) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  check(factory->load_profiles(), "loading the Fast DDS profiles (FASTRTPS_DEFAULT_PROFILES_FILE)");
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("gyrocosim_participant", pqos) != ReturnCode::RETCODE_OK) {
    pqos = fdds::PARTICIPANT_QOS_DEFAULT;
  }
  pqos.name("gyro-intruder");
  Listener listener;
  fdds::DomainParticipant* participant =
      factory->create_participant(static_cast<fdds::DomainId_t>(o.domain), pqos, &listener);
  if (participant == nullptr) {
    std::cout << "participant=refused" << std::endl;
    return 0;
  }
  std::cout << "participant=created" << std::endl;

  fdds::TypeSupport torques_type(new gyrocosim::msg::TorquesPubSubType());
  fdds::TypeSupport measurement_type(new gyrocosim::msg::MeasurementPubSubType());
  fdds::TypeSupport status_type(new gyrocosim::msg::StatusPubSubType());
  check(torques_type.register_type(participant), "registering the torques type");
  check(measurement_type.register_type(participant), "registering the measurement type");
  check(status_type.register_type(participant), "registering the status type");
  auto topic = [&](const char* name, const fdds::TypeSupport& type) {
    fdds::Topic* t = participant->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error(std::string("creating topic ") + name + " failed");
    return t;
  };
  fdds::Topic* torques_topic = topic("gyrocosim/torques", torques_type);
  fdds::Topic* measurement_topic = topic("gyrocosim/measurements", measurement_type);
  fdds::Topic* status_topic = topic("gyrocosim/status", status_type);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher == nullptr || subscriber == nullptr) throw std::runtime_error("creating publisher/subscriber failed");

  // Reliable, as the plant's reader asks; only the newest sample kept, so that it never blocks.
  fdds::DataWriterQos wqos = fdds::DATAWRITER_QOS_DEFAULT;
  wqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wqos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10000000);
  wqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wqos.history().depth = 1;
  wqos.data_sharing().off();
  fdds::DataWriter* writer = publisher->create_datawriter(torques_topic, wqos);
  std::cout << "writer=" << (writer != nullptr ? "created" : "refused") << std::endl;

  // Best-effort readers (the default): they never acknowledge, so they never slow the loop.
  fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
  rqos.data_sharing().off();
  fdds::DataReader* readers[2] = {subscriber->create_datareader(measurement_topic, rqos),
                                  subscriber->create_datareader(status_topic, rqos)};
  int readers_refused = 0;
  for (auto* r : readers) readers_refused += r == nullptr ? 1 : 0;
  // Flushed: the test waits for this line to know that the intruder is on the domain.
  std::cout << "readers_refused=" << readers_refused << std::endl;

  std::int64_t writes = 0, samples = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(o.duration_s));
  std::int64_t step = 0;
  while (g_stop.load() == 0 && std::chrono::steady_clock::now() < end) {
    if (writer != nullptr) {
      gyrocosim::msg::Torques forged;
      forged.run_id(o.run_id);
      forged.step(step);
      forged.t_ns(step * o.dt_ns);
      forged.m_zeta(1.0e3);  // a torque that would tip the gyrosphere over within a step
      forged.m_xstar(-1.0e3);
      forged.m_z(1.0e3);
      forged.m_y1(-1.0e3);
      if (writer->write(&forged)) ++writes;
      step = step >= o.steps ? 0 : step + 1;
    }
    if (readers[0] != nullptr) samples += drain<gyrocosim::msg::Measurement>(readers[0]);
    if (readers[1] != nullptr) samples += drain<gyrocosim::msg::Status>(readers[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  int writer_matched = 0, reader_matched = 0;
  if (writer != nullptr) {
    fdds::PublicationMatchedStatus status;
    check(writer->get_publication_matched_status(status), "reading the writer's match status");
    writer_matched = status.total_count;
  }
  for (auto* r : readers) {
    if (r == nullptr) continue;
    fdds::SubscriptionMatchedStatus status;
    check(r->get_subscription_matched_status(status), "reading a reader's match status");
    reader_matched += status.total_count;
  }
  std::cout << "writes=" << writes << "\nwriter_matched=" << writer_matched << "\nreader_matched=" << reader_matched
            << "\nsamples=" << samples << "\nparticipants=" << listener.participants.load()
            << "\nauthorized=" << listener.authorized.load() << "\nunauthorized=" << listener.unauthorized.load()
            << std::endl;

  check(participant->delete_contained_entities(), "deleting the intruder's entities");
  check(factory->delete_participant(participant), "deleting the intruder's participant");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gyro-intruder: " << e.what() << "\nusage: gyro-intruder --domain N --run-id ID --steps N"
              << " --dt-ns N [--duration S]\n";
    return 2;
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "gyro-intruder: " << e.what() << "\n";
    return 1;
  }
}

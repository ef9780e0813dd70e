// gyro-intruder: a participant that attacks a running co-simulation from inside its DDS
// partition (gyrocosim.run.<16 hex digits of the run id>, as every service's endpoints;
// --partition NAME puts it elsewhere, "" in the default partition). It joins the domain
// with whatever Fast DDS profile FASTRTPS_DEFAULT_PROFILES_FILE names (no security, a
// forged identity, or a valid identity without the permission). Two modes:
//
// Torques (tests/security): publishes torques stamped with the run's id and steps as fast
// as it can, and listens on the measurements and status topics (not on torques: its own
// writer would match it). On exit (SIGTERM/SIGINT or --duration) it prints what it
// achieved, one "key=value" per line:
//   participant=created|refused   writer=created|refused   writes=N
//   writer_matched=N (readers its torques writer ever matched)
//   reader_matched=N (writers its readers ever matched)   samples=N (samples received)
//   participants=N (remote participants it discovered)
//   authorized=N / unauthorized=N (DDS Security authentication results it was told of)
//   gyro-intruder --domain N --run-id ID --steps N --dt-ns N [--duration S] [--partition NAME]
//
// Malformed Status (tests/integration/malformed_status.sh): copies the run's own logger's
// Status (so that protocol version, scenario hash and steps are the run's) and publishes
// it with one field made malformed per KIND, each KIND from a writer of its own (a new
// sender each time), once the writer matched --readers status readers (default 4, the
// run's members); it waits for their acknowledgement, prints one line per KIND
//   sent KIND: WHAT acknowledged=0|1
// and deletes the writer. The instance is gyro-intruder@host:pid/KIND, or with --spoof the
// copied member's own. --role R copies the Status of role R instead of the logger's;
// --writer-partition NAME puts the writers in that partition too (the identity partitions
// gyrocosim.from.<role> of tests/security/impersonation.sh). Exit 1 if the run's Status
// is not seen or the readers do not match within --duration; exit 3, after printing
// "writer=refused", if Fast DDS refuses to create the writer (access control).
//   gyro-intruder --domain N --run-id ID --status-malformed KIND[,KIND...] [--spoof]
//                 [--role R] [--writer-partition NAME] [--readers N] [--duration S] [--partition NAME]
//   KIND: role (7), state (42), step-negative (-5), step-huge (10^12), instance-empty,
//         instance-control (escape sequences and control characters), run-id (run id + 1),
//         version-control (protocol version 99 and an instance of escape sequences: a refusal
//         naming it), failed (state FAILED, a valid sample: a forged failure of that member),
//         failed-control (the same with a message of escape sequences and control characters)
// (An over-long instance cannot be sent: the IDL's string<63> is a fixed_string in C++.)
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gyrocosim_topics.h"
#include "gyrocosim_topicsPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<int> g_stop{0};
extern "C" void on_signal(int signal_number) { g_stop.store(signal_number); }

struct Options {
  int domain = -1;
  std::uint64_t run_id = 0;
  std::int64_t steps = -1;
  std::int64_t dt_ns = 0;
  double duration_s = 600.0;
  bool have_partition = false;
  std::string partition;
  std::vector<std::string> malformed;  // the KINDs of --status-malformed; empty: torques mode
  bool spoof = false;
  int readers = 4;
  std::uint32_t role = gyrocosim::msg::ROLE_LOGGER;  // whose Status the malformed ones copy
  std::string writer_partition;
};

std::string run_partition(std::uint64_t run_id) {  // as services/dds participant.cpp
  char text[32];
  std::snprintf(text, sizeof text, "gyrocosim.run.%016llx", static_cast<unsigned long long>(run_id));
  return text;
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  return items;
}

Options parse(int argc, char** argv) {
  Options o;
  bool have_run_id = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--spoof") {
      o.spoof = true;
      continue;
    }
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
    } else if (arg == "--partition") {
      o.partition = value;
      o.have_partition = true;
    } else if (arg == "--status-malformed") {
      o.malformed = split(value);
      if (o.malformed.empty()) throw std::invalid_argument("--status-malformed needs at least one KIND");
    } else if (arg == "--readers") {
      o.readers = std::stoi(value);
    } else if (arg == "--role") {
      const char* names[] = {"trajectory", "plant", "correction", "logger"};
      bool found = false;
      for (std::uint32_t r = 0; r < 4; ++r) {
        if (value == names[r]) o.role = r, found = true;
      }
      if (!found) throw std::invalid_argument("--role " + value + ": expected trajectory, plant, correction or logger");
    } else if (arg == "--writer-partition") {
      o.writer_partition = value;
    } else {
      throw std::invalid_argument("unknown option " + arg);
    }
  }
  if (o.domain < 0 || o.domain > 232) throw std::invalid_argument("--domain in [0, 232] is required");
  if (!have_run_id) throw std::invalid_argument("--run-id is required");
  if (o.malformed.empty()) {
    if (o.steps < 0) throw std::invalid_argument("--steps N (>= 0) is required");
    if (o.dt_ns <= 0) throw std::invalid_argument("--dt-ns N (> 0) is required");
  }
  if (o.readers < 1) throw std::invalid_argument("--readers must be at least 1");
  if (!(o.duration_s > 0.0)) throw std::invalid_argument("--duration must be positive");
  if (!o.have_partition) o.partition = run_partition(o.run_id);
  return o;
}

void check(const ReturnCode& rc, const std::string& what) {
  if (rc != ReturnCode::RETCODE_OK)
    throw std::runtime_error(what + " failed (return code " + std::to_string(rc()) + ")");
}

// What this program prints of a string read from or sent to the wire: control bytes as \xNN.
std::string printable(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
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

struct Dds {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::Topic* topic(const char* name, fdds::TypeSupport type) {
    check(type.register_type(participant), std::string("registering the type of ") + name);
    fdds::Topic* t = participant->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error(std::string("creating topic ") + name + " failed");
    return t;
  }
};

int torques_mode(const Options& o, Dds& dds, Listener& listener) {
  fdds::Topic* torques_topic =
      dds.topic("gyrocosim/torques", fdds::TypeSupport(new gyrocosim::msg::TorquesPubSubType()));
  fdds::Topic* measurement_topic =
      dds.topic("gyrocosim/measurements", fdds::TypeSupport(new gyrocosim::msg::MeasurementPubSubType()));
  fdds::Topic* status_topic = dds.topic("gyrocosim/status", fdds::TypeSupport(new gyrocosim::msg::StatusPubSubType()));

  // Reliable, as the plant's reader asks; only the newest sample kept, so that it never blocks.
  fdds::DataWriterQos wqos = fdds::DATAWRITER_QOS_DEFAULT;
  wqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wqos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10000000);
  wqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wqos.history().depth = 1;
  wqos.data_sharing().off();
  fdds::DataWriter* writer = dds.publisher->create_datawriter(torques_topic, wqos);
  std::cout << "writer=" << (writer != nullptr ? "created" : "refused") << std::endl;

  // Best-effort readers (the default): they never acknowledge, so they never slow the loop.
  fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
  rqos.data_sharing().off();
  fdds::DataReader* readers[2] = {dds.subscriber->create_datareader(measurement_topic, rqos),
                                  dds.subscriber->create_datareader(status_topic, rqos)};
  int readers_refused = 0;
  for (auto* r : readers) readers_refused += r == nullptr ? 1 : 0;
  // Flushed: the test waits for this line to know that the intruder is on the domain.
  std::cout << "readers_refused=" << readers_refused << std::endl;

  std::int64_t writes = 0, samples = 0;
  const auto end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  std::int64_t step = 0;
  while (g_stop.load() == 0 && Clock::now() < end) {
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
  return 0;
}

// KIND -> what it does to a copy of the logger's Status, and says so.
std::string malform(const std::string& kind, gyrocosim::msg::Status& s) {
  if (kind == "role") {
    s.role(static_cast<gyrocosim::msg::Role>(7));  // Role : uint32_t, so any value is defined
    return "role 7";
  }
  if (kind == "state") {
    s.state(static_cast<gyrocosim::msg::State>(42));
    return "state 42";
  }
  if (kind == "step-negative") {
    s.step(-5);
    return "step -5";
  }
  if (kind == "step-huge") {
    s.step(1000000000000LL);
    return "step 1000000000000";
  }
  if (kind == "instance-empty") {
    s.instance("");
    return "an empty instance";
  }
  if (kind == "instance-control") {
    // Clear screen, a terminal title, bell, a fake new log line, delete: what a terminal or a
    // log reader would act on if a service printed the instance raw.
    s.instance("gyro-\x1b[2J\x1b]0;owned\x07\r\nFAKE: ok\x7f\x01\x1b[31m@evil:1");
    return "an instance with escape sequences and control characters";
  }
  // What a terminal would act on if a service printed it raw (see instance-control).
  const char* hostile = "gyro-\x1b[2J\x1b]0;owned\x07\r\nFAKE: ok\x7f\x01\x1b[31m@evil:1";
  if (kind == "version-control") {
    s.protocol_version(99);
    s.instance(hostile);
    return "protocol version 99 and an instance with escape sequences and control characters";
  }
  if (kind == "failed" || kind == "failed-control") {
    s.state(gyrocosim::msg::STATE_FAILED);
    s.message(kind == "failed" ? "forged failure" : std::string("forged \x1b[2J\x1b]0;owned\x07\r\nFAKE: ok") + hostile);
    return kind == "failed" ? "state FAILED (a forged failure)" : "state FAILED with a message of escape sequences";
  }
  if (kind == "run-id") {
    s.run_id(s.run_id() + 1);
    return "run id of another run (this run's + 1) in this run's partition";
  }
  throw std::invalid_argument("unknown --status-malformed KIND '" + kind +
                              "' (role, state, step-negative, step-huge, instance-empty, instance-control, run-id,"
                              " version-control, failed, failed-control)");
}

// The newest Status of the run's member with --role (the logger by default), read from the
// run's status topic (TRANSIENT_LOCAL: there at once when it is up).
gyrocosim::msg::Status member_status(const Options& o, Dds& dds, fdds::Topic* topic, Clock::time_point deadline) {
  fdds::DataReaderQos rqos;
  check(dds.subscriber->get_datareader_qos_from_profile("gyrocosim_status_reader", rqos),
        "reading the QoS profile 'gyrocosim_status_reader'");
  fdds::DataReader* reader = dds.subscriber->create_datareader(topic, rqos);
  if (reader == nullptr) throw std::runtime_error("creating a reader of gyrocosim/status failed");
  gyrocosim::msg::Status sample, found;
  bool have = false;
  while (!have && g_stop.load() == 0 && Clock::now() < deadline) {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data && sample.run_id() == o.run_id && static_cast<std::uint32_t>(sample.role()) == o.role) {
        found = sample;
        have = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Deleted before the writers are made: in one participant it would match them too.
  check(dds.subscriber->delete_datareader(reader), "deleting the status reader");
  if (!have) {
    throw std::runtime_error("no Status of role " + std::to_string(o.role) + " of run " + std::to_string(o.run_id) + " seen in partition '" +
                             o.partition + "' within " + std::to_string(o.duration_s) + " s");
  }
  return found;
}

int status_mode(const Options& o, Dds& dds) {
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  for (const auto& kind : o.malformed) {
    gyrocosim::msg::Status probe;
    malform(kind, probe);  // an unknown KIND is refused before anything is sent
  }
  fdds::Topic* topic = dds.topic("gyrocosim/status", fdds::TypeSupport(new gyrocosim::msg::StatusPubSubType()));
  const gyrocosim::msg::Status base = member_status(o, dds, topic, deadline);
  std::cout << "copied: " << printable(base.instance().to_string()) << " protocol " << base.protocol_version()
            << " step " << base.step() << std::endl;
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';

  // The services' status writer profile (reliable, TRANSIENT_LOCAL), with a liveliness that
  // every status reader accepts: MANUAL_BY_TOPIC and a lease (1 s) shorter than theirs.
  fdds::DataWriterQos wqos;
  check(dds.publisher->get_datawriter_qos_from_profile("gyrocosim_status_writer", wqos),
        "reading the QoS profile 'gyrocosim_status_writer'");
  wqos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  wqos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(1, 0);
  wqos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 250000000);
  // Kept until every kind is sent, then each sample is written again every 100 ms for 1.5 s:
  // a best-effort reader (an observer) drops a sample of a writer it has not matched yet
  // (discovery is matched on each side on its own), and the samples of a writer that has
  // left before it took them. The services warn once per writer, whatever it repeats.
  std::vector<std::pair<fdds::DataWriter*, gyrocosim::msg::Status>> writers;
  for (const auto& kind : o.malformed) {
    gyrocosim::msg::Status sample = base;
    if (!o.spoof)
      sample.instance(
          ("gyro-intruder@" + std::string(host) + ":" + std::to_string(getpid()) + "/" + kind).substr(0, 63));
    const std::string what = malform(kind, sample);
    fdds::DataWriter* writer = dds.publisher->create_datawriter(topic, wqos);
    if (writer == nullptr) {
      std::cout << "writer=refused" << std::endl;
      for (auto& [w, unused] : writers) dds.publisher->delete_datawriter(w);
      return 3;
    }
    writers.emplace_back(writer, sample);
    fdds::PublicationMatchedStatus matched;
    do {
      check(writer->get_publication_matched_status(matched), "reading the writer's match status");
      if (matched.current_count >= o.readers) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    } while (g_stop.load() == 0 && Clock::now() < deadline);
    if (matched.current_count < o.readers) {
      throw std::runtime_error("the writer for " + kind + " matched " + std::to_string(matched.current_count) +
                               " status readers, expected " + std::to_string(o.readers));
    }
    check(writer->write(&sample) ? ReturnCode::RETCODE_OK : ReturnCode::RETCODE_ERROR,
          "writing the " + kind + " sample");
    const bool acknowledged =
        writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) == ReturnCode::RETCODE_OK;
    std::cout << "sent " << kind << ": " << what << " (instance '" << printable(sample.instance().to_string())
              << "') acknowledged=" << (acknowledged ? 1 : 0) << std::endl;
  }
  for (int again = 0; again < 15 && g_stop.load() == 0; ++again) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (auto& [writer, sample] : writers) writer->write(&sample);
  }
  for (auto& [writer, sample] : writers) check(dds.publisher->delete_datawriter(writer), "deleting a writer");
  return 0;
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
  Dds dds;
  dds.participant = factory->create_participant(static_cast<fdds::DomainId_t>(o.domain), pqos, &listener);
  if (dds.participant == nullptr) {
    std::cout << "participant=refused" << std::endl;
    return o.malformed.empty() ? 0 : 1;
  }
  std::cout << "participant=created" << std::endl;
  int code = 1;
  try {
    fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
    fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (!o.partition.empty()) {
      publisher_qos.partition().push_back(o.partition.c_str());
      subscriber_qos.partition().push_back(o.partition.c_str());
    }
    if (!o.writer_partition.empty()) publisher_qos.partition().push_back(o.writer_partition.c_str());
    dds.publisher = dds.participant->create_publisher(publisher_qos);
    dds.subscriber = dds.participant->create_subscriber(subscriber_qos);
    if (dds.publisher == nullptr || dds.subscriber == nullptr)
      throw std::runtime_error("creating publisher/subscriber failed");
    code = o.malformed.empty() ? torques_mode(o, dds, listener) : status_mode(o, dds);
  } catch (...) {
    dds.participant->delete_contained_entities();
    factory->delete_participant(dds.participant);
    throw;
  }
  check(dds.participant->delete_contained_entities(), "deleting the intruder's entities");
  check(factory->delete_participant(dds.participant), "deleting the intruder's participant");
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gyro-intruder: " << e.what() << "\nusage: gyro-intruder --domain N --run-id ID --steps N"
              << " --dt-ns N [--duration S] [--partition NAME]\n"
              << "       gyro-intruder --domain N --run-id ID --status-malformed KIND[,KIND...] [--spoof]"
              << " [--role R] [--writer-partition NAME] [--readers N] [--duration S] [--partition NAME]\n";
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

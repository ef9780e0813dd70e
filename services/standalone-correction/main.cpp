// gyro-standalone-correction: a correction computer written only from the README's
// replacement contract (IDL types, topic names, partition, QoS profiles, lockstep protocol).
//   gyro-standalone-correction SCENARIO.yaml [--domain N] [--run-id ID] [--peer-timeout S]
// QoS comes from the Fast DDS XML file in FASTRTPS_DEFAULT_PROFILES_FILE (the launch
// scripts set it). Exit codes: the README's table (written here as numbers: this program
// includes no project header but the generated IDL types).
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include "gyrocosim_topicsPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::Duration_t;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
namespace msg = gyrocosim::msg;

struct PeerFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The README's exit codes.
constexpr int kExitFailed = 1, kExitPeerFailed = 2, kExitUsage = 1;
constexpr int kProtocolVersion = 4;
constexpr std::size_t kRoles = msg::ROLE_LOGGER + 1;

// A string from the wire, printable: control and non-ASCII bytes, quote and backslash
// escaped, so that a sender cannot write to our terminal.
std::string escaped(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c >= 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", c);
      out += code;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

std::string hex(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// Why a Status from the wire cannot be used (empty: it can). Every value that is used
// later is range-checked here first.
std::string status_fault(const msg::Status& st, std::int64_t steps) {
  const auto role = static_cast<std::uint32_t>(st.role());
  const auto state = static_cast<std::uint32_t>(st.state());
  if (role >= kRoles) return "role " + std::to_string(role) + " is not one of 0..3 (trajectory, plant, correction, logger)";
  if (state > msg::STATE_STOPPED) {
    return "state " + std::to_string(state) + " is not one of 0..6 (starting, ready, running, done, finished, failed, stopped)";
  }
  const std::string instance = st.instance().to_string();
  if (instance.empty() || instance.size() > 63) {
    return "instance of " + std::to_string(instance.size()) + " characters (1 to 63 allowed)";
  }
  for (unsigned char c : instance) {
    if (c < 0x20 || c >= 0x7f) return "instance has characters outside printable ASCII";
  }
  if (st.steps() != steps) return "steps " + std::to_string(st.steps()) + " (this run's last step is " + std::to_string(steps) + ")";
  if (st.step() < -1 || st.step() > steps) {
    return "step " + std::to_string(st.step()) + " is outside [-1, " + std::to_string(steps) + "]";
  }
  return {};
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) { g_signal = s; }

void check(ReturnCode rc, const std::string& what) {
  if (rc != ReturnCode::RETCODE_OK) {
    throw std::runtime_error(what + " failed (ReturnCode " + std::to_string(rc()) + ")");
  }
}
template <class T>
T* created(T* entity, const std::string& what) {
  if (entity == nullptr) throw std::runtime_error("could not create " + what);
  return entity;
}

// What the scenario file says that this program needs.
struct Setup {
  double B = 0, epsilon = 0, K = 0, mu = 0, sigma = 0;
  double U = 7.292115e-5, R = 6.371e6;
  std::int64_t dt_ns = 0, steps = 0;
  double peer_timeout = 30, lease = 5;
  std::uint64_t hash = 0;
};

Setup read_setup(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  Setup s;
  // The scenario hash of the protocol: FNV-1a 64 of the file's bytes.
  s.hash = 14695981039346656037ull;
  for (unsigned char c : text.str()) s.hash = (s.hash ^ c) * 1099511628211ull;
  const YAML::Node root = YAML::Load(text.str());
  const auto num = [&](const YAML::Node& section, const char* sec, const char* key) {
    if (!section[key]) throw std::runtime_error(path + ": " + sec + "." + key + ": missing");
    return section[key].as<double>();
  };
  const double deg = 3.14159265358979323846 / 180.0;
  if (root["earth"]) {
    if (root["earth"]["rotation_rate"]) s.U = root["earth"]["rotation_rate"].as<double>();
    if (root["earth"]["radius"]) s.R = root["earth"]["radius"].as<double>();
  }
  const YAML::Node g = root["gyrosphere"], c = root["correction"], co = root["cosim"];
  if (!g["model"] || g["model"].as<std::string>() != "two_rotor") {
    throw std::runtime_error(path + ": gyrosphere.model: this correction computer implements two_rotor only");
  }
  if (c["law"] && c["law"].as<std::string>() != "roitenberg1965") {
    throw std::runtime_error(path + ": correction.law: this correction computer implements roitenberg1965 only");
  }
  s.B = num(g, "gyrosphere", "B");
  s.epsilon = num(g, "gyrosphere", "epsilon_deg") * deg;
  s.K = num(c, "correction", "K");
  s.mu = c["mu"] ? c["mu"].as<double>() : 0.005;
  s.sigma = c["sigma"] ? c["sigma"].as<double>() : 0.04;
  s.dt_ns = std::llround(num(co, "cosim", "dt") * 1e9);
  s.steps = std::llround(num(co, "cosim", "duration") * 1e9) / s.dt_ns;
  if (co["peer_timeout"]) s.peer_timeout = co["peer_timeout"].as<double>();
  if (co["liveliness_timeout"]) s.lease = co["liveliness_timeout"].as<double>();
  return s;
}

// Roitenberg's law (1.2)-(1.3), from MODEL.md. It stands in three places on purpose: here,
// common/laws/src/roitenberg1965.cpp (the built-in law) and deploy/plugins/example-law (C);
// the tests require all three to give the same files bit for bit (same operations in the
// same order), so change them together.
msg::Torques law(const Setup& s, const msg::Measurement& m, double v, double phi) {
  const double H = 2.0 * s.B * std::cos(s.epsilon), Xi = 2.0 * s.B * std::sin(s.epsilon);
  const double v_r = v / s.R;
  const double cb = std::cos(m.beta()), sb = std::sin(m.beta()), sg = std::sin(m.gamma());
  const double cos_pa = std::cos(m.psi_plus_alpha()), sin_pa = std::sin(m.psi_plus_alpha());
  const double tan_phi = std::tan(phi);
  const double u_cos = s.U * std::cos(phi), u_sin = s.U * std::sin(phi);
  const double vertical = u_sin + v_r * sin_pa * tan_phi;
  msg::Torques t;
  t.m_zeta(-H * v_r * cos_pa * cb - s.mu * s.K * sb);
  t.m_z(-s.K * sg);
  t.m_xstar(-H * v_r * sin_pa * sb + H * vertical * cb + s.K * sb);
  t.m_y1(-Xi * (u_cos + v_r * sin_pa) * cb - Xi * vertical * sb + s.sigma * s.K * sg);
  return t;
}

class Computer {
 public:
  Computer(const Setup& s, int domain, std::uint64_t run_id) : s_(s), run_id_(run_id) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    check(factory->load_profiles(), "loading the XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE)");
    fdds::DomainParticipantQos pqos;
    check(factory->get_participant_qos_from_profile("gyrocosim_participant", pqos), "profile gyrocosim_participant");
    pqos.name("gyro-standalone-correction");
    participant_ = created(factory->create_participant(static_cast<fdds::DomainId_t>(domain), pqos), "the participant");
    // Runs share a domain: every endpoint of a run is in the partition named from its run id.
    char partition[40];
    std::snprintf(partition, sizeof partition, "gyrocosim.run.%016llx", static_cast<unsigned long long>(run_id));
    fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(partition);
    // Its writers also in its role's identity partition: with DDS Security the others take a
    // correction Status only from a writer there (only the correction's identity may publish in it).
    pub_qos.partition().push_back("gyrocosim.from.correction");
    fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(partition);
    pub_ = created(participant_->create_publisher(pub_qos), "the publisher");
    sub_ = created(participant_->create_subscriber(sub_qos), "the subscriber");

    fdds::DataWriterQos sw;
    check(pub_->get_datawriter_qos_from_profile("gyrocosim_status_writer", sw), "profile gyrocosim_status_writer");
    fdds::DataReaderQos sr;
    check(sub_->get_datareader_qos_from_profile("gyrocosim_status_reader", sr), "profile gyrocosim_status_reader");
    // The protocol's liveliness: MANUAL_BY_TOPIC on the status topic, lease cosim.liveliness_timeout.
    sw.liveliness().kind = sr.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    sw.liveliness().lease_duration = sr.liveliness().lease_duration = Duration_t(static_cast<long double>(s.lease));
    status_w_ = created(pub_->create_datawriter(topic<msg::StatusPubSubType>("gyrocosim/status"), sw), "status writer");
    status_r_ = created(sub_->create_datareader(topic<msg::StatusPubSubType>("gyrocosim/status"), sr), "status reader");

    fdds::DataWriterQos dw;
    check(pub_->get_datawriter_qos_from_profile("gyrocosim_data_writer", dw), "profile gyrocosim_data_writer");
    fdds::DataReaderQos dr;
    check(sub_->get_datareader_qos_from_profile("gyrocosim_data_reader", dr), "profile gyrocosim_data_reader");
    torques_ = created(pub_->create_datawriter(topic<msg::TorquesPubSubType>("gyrocosim/torques"), dw), "torques writer");
    instruments_ = created(sub_->create_datareader(topic<msg::InstrumentsBatchPubSubType>("gyrocosim/instruments"), dr),
                           "instruments reader");
    measurements_ = created(sub_->create_datareader(topic<msg::MeasurementPubSubType>("gyrocosim/measurements"), dr),
                            "measurements reader");
  }

  ~Computer() {
    // Readers and writers first, then publisher/subscriber, topics, participant.
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  void run() {
    announce(msg::STATE_STARTING, -1);
    const auto deadline = Clock::now() + std::chrono::duration<double>(s_.peer_timeout);
    bool ready = false;
    while (!(ready && peers_ready())) {
      poll();
      fdds::PublicationMatchedStatus pm;
      fdds::SubscriptionMatchedStatus a, b;
      check(torques_->get_publication_matched_status(pm), "publication matched status");
      check(instruments_->get_subscription_matched_status(a), "subscription matched status");
      check(measurements_->get_subscription_matched_status(b), "subscription matched status");
      if (!ready && pm.current_count >= 1 && a.current_count == 1 && b.current_count == 1) {  // the plant reads the torques
        announce(msg::STATE_READY, -1);
        ready = true;
      }
      if (Clock::now() > deadline) throw std::runtime_error("start-up: peers missing after the peer timeout: " + missing());
      status_r_->wait_for_unread_message(Duration_t(0, 20000000));
    }
    under_way_ = true;
    msg::InstrumentsBatch batch;  // the instruments of steps batch.step() on (1 to 32 of them)
    std::size_t next = 0;         // batch's element of step k
    for (std::int64_t k = 0; k <= s_.steps; ++k) {
      if (next == batch.readings().size()) {
        batch = take<msg::InstrumentsBatch>(instruments_, "gyrocosim/instruments", k);  // starts at step k
        next = 0;
        if (batch.readings().empty()) throw std::runtime_error("gyrocosim/instruments: an empty batch at step " + std::to_string(k));
      }
      const msg::Instruments ins = batch.readings()[next++];
      keep_alive();
      const msg::Measurement m = take<msg::Measurement>(measurements_, "gyrocosim/measurements", k);
      msg::Torques t = law(s_, m, ins.speed(), ins.lat());
      for (double x : {t.m_zeta(), t.m_xstar(), t.m_z(), t.m_y1()}) {
        if (!std::isfinite(x)) throw std::runtime_error("non-finite torque at step " + std::to_string(k));
      }
      t.run_id(run_id_);
      t.step(k);
      t.t_ns(k * s_.dt_ns);
      if (!torques_->write(&t)) throw std::runtime_error("writing torques of step " + std::to_string(k) + " failed");
      last_ = k;
    }
    // End of run: the last torques acknowledged, DONE, then the logger's FINISHED.
    while (torques_->wait_for_acknowledgments(Duration_t(0, 50000000)) != ReturnCode::RETCODE_OK) poll();
    announce(msg::STATE_DONE, last_);
    while (!finished_) {
      status_r_->wait_for_unread_message(Duration_t(0, 50000000));
      poll();
    }
  }

  void fail(const std::string& why, bool peer) {
    try {
      announce(peer ? msg::STATE_STOPPED : msg::STATE_FAILED, last_, why);
      status_w_->wait_for_acknowledgments(Duration_t(1, 0));
    } catch (const std::exception&) {
    }
  }

 private:
  template <class PubSub>
  fdds::Topic* topic(const std::string& name) {
    if (fdds::Topic* t = participant_->find_topic(name, Duration_t(0, 0))) return t;
    fdds::TypeSupport type(new PubSub());
    check(type.register_type(participant_), "registering " + type.get_type_name());
    return created(participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT), name);
  }

  void announce(msg::State state, std::int64_t step, const std::string& message = {}) {
    msg::Status& st = status_;
    st.protocol_version(kProtocolVersion);  // README: the lockstep protocol
    st.run_id(run_id_);
    st.scenario_hash(s_.hash);
    st.role(msg::ROLE_CORRECTION);
    st.state(state);
    st.step(step);
    st.steps(s_.steps);
    st.instance(("gyro-standalone-correction:" + std::to_string(getpid())).substr(0, 63));
    st.message(message.substr(0, 255));
    write_status();
  }

  // Writing the status also asserts the liveliness (MANUAL_BY_TOPIC).
  void write_status() {
    if (!status_w_->write(&status_)) throw std::runtime_error("writing the status failed");
    next_announce_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s_.lease / 4));
  }

  // The contract: the current status again at least every liveliness_timeout / 4, so that
  // an observer that joins late sees it, and the lease is kept; once the run is under way,
  // RUNNING with the last step done.
  void keep_alive() {
    if (Clock::now() < next_announce_) return;
    if (under_way_ && (status_.state() == msg::STATE_READY || status_.state() == msg::STATE_RUNNING)) {
      status_.state(msg::STATE_RUNNING);
      status_.step(last_);
    }
    write_status();
  }

  // Liveliness, signals, and the peers' states.
  void poll() {
    keep_alive();
    if (g_signal) throw std::runtime_error("interrupted by signal " + std::to_string(g_signal));
    msg::Status st;
    fdds::SampleInfo info;
    while (status_r_->take_next_sample(&st, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      // Another protocol, run (in this run's partition: misconfigured or forged) or
      // scenario: refused, as the contract says.
      if (st.protocol_version() != kProtocolVersion || st.run_id() != run_id_ || st.scenario_hash() != s_.hash) {
        throw std::runtime_error("refused " + escaped(st.instance().to_string()) + ": protocol version " +
                                 std::to_string(st.protocol_version()) + ", run " + hex(st.run_id()) +
                                 ", scenario hash " + hex(st.scenario_hash()) + "; this program's " +
                                 std::to_string(kProtocolVersion) + ", " + hex(run_id_) + ", " + hex(s_.hash));
      }
      if (const std::string fault = status_fault(st, s_.steps); !fault.empty()) {
        ignore(info, st, fault);
        continue;
      }
      if (st.role() == msg::ROLE_CORRECTION) continue;  // this program (a second one is not its business)
      seen_[st.role()] = st.state() != msg::STATE_STARTING;
      if (st.state() == msg::STATE_FAILED || st.state() == msg::STATE_STOPPED) {
        throw PeerFailed("peer failed: " + escaped(st.message().to_string()));
      }
      if (st.role() == msg::ROLE_LOGGER && st.state() == msg::STATE_FINISHED) finished_ = true;
    }
    fdds::LivelinessChangedStatus lc;
    check(status_r_->get_liveliness_changed_status(lc), "liveliness status");
    if (lc.not_alive_count > 0 && !finished_) throw PeerFailed("a peer lost its liveliness");
  }

  // A bad Status is ignored, with one warning per sender (its writer's GUID).
  void ignore(const fdds::SampleInfo& info, const msg::Status& st, const std::string& fault) {
    std::ostringstream writer;
    writer << eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle);
    if (!warned_.insert(writer.str()).second) return;
    std::cerr << "gyro-standalone-correction: warning: gyrocosim/status: ignoring the statuses of writer " << writer.str()
              << " (instance " << escaped(st.instance().to_string()) << "): " << fault << "\n";
  }

  bool peers_ready() const { return seen_[msg::ROLE_TRAJECTORY] && seen_[msg::ROLE_PLANT] && seen_[msg::ROLE_LOGGER]; }
  std::string missing() const {
    std::string names;
    const char* role_names[kRoles] = {"trajectory", "plant", "correction", "logger"};
    for (std::size_t r = 0; r < kRoles; ++r) {
      if (r != msg::ROLE_CORRECTION && !seen_[r]) names += std::string(names.empty() ? "" : ", ") + role_names[r];
    }
    return names;
  }

  template <class Msg>
  Msg take(fdds::DataReader* reader, const char* name, std::int64_t step) {
    Msg sample;
    fdds::SampleInfo info;
    for (;;) {
      if (reader->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (sample.run_id() != run_id_ || sample.step() != step) {
          throw std::runtime_error(std::string(name) + ": expected step " + std::to_string(step) + " of this run, got step " +
                                   std::to_string(sample.step()));
        }
        return sample;
      }
      poll();
      reader->wait_for_unread_message(Duration_t(0, 50000000));
    }
  }

  Setup s_;
  std::uint64_t run_id_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* pub_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  fdds::DataWriter *status_w_ = nullptr, *torques_ = nullptr;
  fdds::DataReader *status_r_ = nullptr, *instruments_ = nullptr, *measurements_ = nullptr;
  bool seen_[kRoles] = {};  // indexed by a role checked by status_fault
  std::set<std::string> warned_;
  msg::Status status_;
  bool finished_ = false, under_way_ = false;
  std::int64_t last_ = -1;
  Clock::time_point next_announce_{};
};

}  // namespace

int main(int argc, char** argv) {
  std::string scenario;
  int domain = 0;
  std::optional<std::uint64_t> run_id;
  double peer_timeout = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--domain") domain = std::stoi(value());
      else if (a == "--run-id") run_id = std::stoull(value(), nullptr, 0);
      else if (a == "--peer-timeout") peer_timeout = std::stod(value());
      else if (a[0] == '-') throw std::invalid_argument("unknown option " + a);
      else scenario = a;
    }
    if (scenario.empty()) throw std::invalid_argument("no scenario file");
  } catch (const std::exception& e) {
    std::cerr << "gyro-standalone-correction: " << e.what()
              << "\nusage: gyro-standalone-correction SCENARIO.yaml [--domain N] [--run-id ID] [--peer-timeout S]\n";
    return kExitUsage;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    Setup setup = read_setup(scenario);
    if (peer_timeout > 0) setup.peer_timeout = peer_timeout;
    Computer computer(setup, domain, run_id.value_or(setup.hash));
    try {
      computer.run();
      return 0;
    } catch (const PeerFailed& e) {
      std::cerr << "gyro-standalone-correction: stopped: " << e.what() << "\n";
      computer.fail(e.what(), true);
      return kExitPeerFailed;
    } catch (const std::exception& e) {
      std::cerr << "gyro-standalone-correction: " << e.what() << "\n";
      computer.fail(e.what(), false);
      return kExitFailed;
    }
  } catch (const std::exception& e) {
    std::cerr << "gyro-standalone-correction: " << e.what() << "\n";
    return kExitFailed;
  }
}

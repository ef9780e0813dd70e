// gyro-bench-pingpong: the transport's own limit for the co-simulation's closed loop.
// Two processes: "ping" writes a Measurement sample and waits for the answer, "pong"
// waits for it and answers with a Torques sample - the plant and the correction
// computer's exchange of one lockstep step, with nothing else around it. Same types (the
// project's IDL), same XML profiles looked up by the same names (gyrocosim_participant,
// gyrocosim_data_writer, gyrocosim_data_reader), same waiting scheme as the services'
// Reader::take (take_next_sample, else wait_for_unread_message for one slice).
//
//   gyro-bench-pingpong --role ping|pong --domain N [--samples M] [--warmup W]
//                       [--profile FILE] [--timeout S] [--out FILE.json]
//
// ping prints the round-trip percentiles and writes them (with its CPU time) to --out.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/topics.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using gyrocosim::dds::check;
using gyrocosim::dds::check_created;
using gyrocosim::dds::DdsError;
using gyrocosim::dds::Participant;
using gyrocosim::dds::ReturnCode;
using Clock = std::chrono::steady_clock;

constexpr const char* kPingTopic = "gyrocosim/bench/ping";  // Measurement, ping -> pong
constexpr const char* kPongTopic = "gyrocosim/bench/pong";  // Torques, pong -> ping

struct Options {
  std::string role;
  int domain = -1;
  long samples = 20000;
  long warmup = 2000;
  std::string profile;
  double timeout_s = 30.0;
  std::string out;
};

long parse_long(const std::string& option, const std::string& text, long lo, long hi) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || value < lo || value > hi) {
    throw std::invalid_argument(option + " " + text + ": expected an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
  return value;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--role") {
      o.role = value();
    } else if (arg == "--domain") {
      o.domain = static_cast<int>(parse_long(arg, value(), 0, 232));
    } else if (arg == "--samples") {
      o.samples = parse_long(arg, value(), 1, 100000000);
    } else if (arg == "--warmup") {
      o.warmup = parse_long(arg, value(), 0, 100000000);
    } else if (arg == "--profile") {
      o.profile = value();
    } else if (arg == "--timeout") {
      o.timeout_s = static_cast<double>(parse_long(arg, value(), 1, 3600));
    } else if (arg == "--out") {
      o.out = value();
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  if (o.role != "ping" && o.role != "pong") throw std::invalid_argument("--role must be ping or pong");
  if (o.domain < 0) throw std::invalid_argument("--domain N is required (each benchmark run uses its own domain)");
  return o;
}

// RAII owners of one writer / reader, deleted before the participant.
class Writer {
 public:
  Writer(Participant& p, const char* topic, fdds::TypeSupport type) : participant_(p) {
    fdds::DataWriterQos qos = gyrocosim::dds::data_writer_qos(p, topic);
    writer_ = check_created(p.publisher()->create_datawriter(p.topic(topic, type), qos, nullptr),
                            std::string("the writer of topic '") + topic + "'");
  }
  ~Writer() {
    ReturnCode rc = participant_.publisher()->delete_datawriter(writer_);
    if (rc != ReturnCode::RETCODE_OK) std::cerr << "warning: deleting a data writer failed\n";
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  fdds::DataWriter* get() const { return writer_; }

 private:
  Participant& participant_;
  fdds::DataWriter* writer_ = nullptr;
};

class Reader {
 public:
  Reader(Participant& p, const char* topic, fdds::TypeSupport type) : participant_(p) {
    fdds::DataReaderQos qos = gyrocosim::dds::data_reader_qos(p, topic);
    reader_ = check_created(p.subscriber()->create_datareader(p.topic(topic, type), qos, nullptr),
                            std::string("the reader of topic '") + topic + "'");
  }
  ~Reader() {
    ReturnCode rc = participant_.subscriber()->delete_datareader(reader_);
    if (rc != ReturnCode::RETCODE_OK) std::cerr << "warning: deleting a data reader failed\n";
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  fdds::DataReader* get() const { return reader_; }

 private:
  Participant& participant_;
  fdds::DataReader* reader_ = nullptr;
};

// The services' waiting scheme (services/dds endpoints.hpp, Reader::take): take the next
// sample; if there is none, sleep on the reader for one slice and look again.
template <class Msg>
Msg take(fdds::DataReader* reader, std::int64_t expected_step, Clock::time_point deadline, const char* topic) {
  Msg sample;
  fdds::SampleInfo info;
  for (;;) {
    ReturnCode rc = reader->take_next_sample(&sample, &info);
    if (rc == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (sample.step() != expected_step) {
        throw std::runtime_error(std::string("topic '") + topic + "': expected step " +
                                 std::to_string(expected_step) + ", received " + std::to_string(sample.step()));
      }
      return sample;
    }
    if (rc != ReturnCode::RETCODE_NO_DATA) check(rc, std::string("taking a sample of topic '") + topic + "'");
    if (Clock::now() > deadline) {
      throw DdsError(std::string("no sample of step ") + std::to_string(expected_step) + " on topic '" + topic +
                     "' within the timeout: is the other role running on this domain?");
    }
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(
        0, static_cast<std::uint32_t>(std::chrono::nanoseconds(gyrocosim::dds::kWaitSlice).count())));
  }
}

void write(fdds::DataWriter* writer, void* sample, const char* topic, std::int64_t step) {
  if (!writer->write(sample)) {
    throw DdsError(std::string("writing step ") + std::to_string(step) + " on topic '" + topic + "' failed");
  }
}

// Start-up: both endpoints matched (the peer's reader exists before the first write).
void wait_matched(fdds::DataWriter* writer, fdds::DataReader* reader, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  for (;;) {
    fdds::PublicationMatchedStatus w;
    fdds::SubscriptionMatchedStatus r;
    check(writer->get_publication_matched_status(w), "reading the writer's match status");
    check(reader->get_subscription_matched_status(r), "reading the reader's match status");
    if (w.current_count >= 1 && r.current_count >= 1) return;
    if (Clock::now() > deadline) {
      throw DdsError("the other role did not appear within " + std::to_string(timeout_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void wait_acknowledged(fdds::DataWriter* writer, double timeout_s) {
  const ReturnCode rc =
      writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<long double>(timeout_s)));
  if (rc != ReturnCode::RETCODE_OK) throw DdsError("the last sample was not acknowledged within the timeout");
}

double cpu_seconds() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return std::nan("");
  auto s = [](const timeval& tv) { return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec); };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

double percentile(const std::vector<double>& sorted, double p) {
  const auto i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size()))) - 1;
  return sorted[std::min(i, sorted.size() - 1)];
}

int run(const Options& o) {
  gyrocosim::dds::load_profiles(o.profile);
  Participant participant(o.domain, "gyro-bench-pingpong-" + o.role);
  const bool ping = o.role == "ping";
  fdds::TypeSupport ping_type(new gyrocosim::msg::MeasurementPubSubType());
  fdds::TypeSupport pong_type(new gyrocosim::msg::TorquesPubSubType());
  Writer writer(participant, ping ? kPingTopic : kPongTopic, ping ? ping_type : pong_type);
  Reader reader(participant, ping ? kPongTopic : kPingTopic, ping ? pong_type : ping_type);
  wait_matched(writer.get(), reader.get(), o.timeout_s);

  const long total = o.warmup + o.samples;
  const auto slice = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(o.samples));
  const double cpu0 = cpu_seconds();
  const auto wall0 = Clock::now();
  for (std::int64_t k = 0; k < total; ++k) {
    if (ping) {
      gyrocosim::msg::Measurement m;
      m.step(k);
      m.t_ns(k * 100000000);
      m.beta(1e-3 * static_cast<double>(k % 97));
      m.gamma(-2e-4);
      m.psi_plus_alpha(0.5);
      const auto t0 = Clock::now();
      write(writer.get(), &m, kPingTopic, k);
      take<gyrocosim::msg::Torques>(reader.get(), k, Clock::now() + slice, kPongTopic);
      const auto t1 = Clock::now();
      if (k >= o.warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    } else {
      const auto m = take<gyrocosim::msg::Measurement>(reader.get(), k, Clock::now() + slice, kPingTopic);
      gyrocosim::msg::Torques t;
      t.step(k);
      t.t_ns(m.t_ns());
      t.m_zeta(m.beta());
      t.m_xstar(m.gamma());
      t.m_z(m.psi_plus_alpha());
      t.m_y1(0.0);
      write(writer.get(), &t, kPongTopic, k);
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  const double cpu_s = cpu_seconds() - cpu0;
  wait_acknowledged(writer.get(), o.timeout_s);
  if (!ping) return 0;

  std::vector<double> sorted = rtt_us;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double v : sorted) sum += v;
  const double mean = sum / static_cast<double>(sorted.size());
  char line[512];
  std::snprintf(line, sizeof line,
                "{\"samples\": %ld, \"warmup\": %ld, \"p50_us\": %.3f, \"p90_us\": %.3f, \"p99_us\": %.3f, "
                "\"p999_us\": %.3f, \"min_us\": %.3f, \"mean_us\": %.3f, \"max_us\": %.3f, \"wall_s\": %.3f, "
                "\"ping_cpu_s\": %.3f}",
                o.samples, o.warmup, percentile(sorted, 0.50), percentile(sorted, 0.90), percentile(sorted, 0.99),
                percentile(sorted, 0.999), sorted.front(), mean, sorted.back(), wall_s, cpu_s);
  std::printf("gyro-bench-pingpong: %ld round trips: p50 %.1f us, p99 %.1f us (min %.1f, mean %.1f, max %.1f)\n",
              o.samples, percentile(sorted, 0.50), percentile(sorted, 0.99), sorted.front(), mean, sorted.back());
  if (!o.out.empty()) {
    std::ofstream out(o.out);
    out << line << "\n";
    out.close();
    if (!out) throw std::runtime_error("cannot write " + o.out);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "gyro-bench-pingpong: " << e.what()
              << "\nusage: gyro-bench-pingpong --role ping|pong --domain N [--samples M] [--warmup W]"
                 " [--profile FILE] [--timeout S] [--out FILE.json]\n";
    return 2;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "gyro-bench-pingpong (" << options.role << "): " << e.what() << "\n";
    return 1;
  }
}

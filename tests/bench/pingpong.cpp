// gyro-bench-pingpong: the transport's own limit for the co-simulation's closed loop.
// Two processes: "ping" writes a Measurement sample and waits for the answer, "pong"
// waits for it and answers with a Torques sample - the plant and the correction
// computer's exchange of one lockstep step, with nothing else around it. Same types (the
// project's IDL), same XML profiles looked up by the same names (gyrocosim_participant,
// gyrocosim_data_writer, gyrocosim_data_reader), same waiting scheme as the services'
// Reader::take (take_next_sample, else wait_for_unread_message for one slice).
//
//   gyro-bench-pingpong --role ping|pong|listen --domain N [--samples M] [--warmup W]
//                       [--profile FILE] [--timeout S] [--wait SCHEME] [--out FILE.json]
//                       [--listeners K] [--record]
//
// ping prints the round-trip percentiles and writes them (with its CPU time) to --out.
// --wait slice (default) is the services' scheme; the others measure alternatives:
// spin (poll without sleeping), listener (on_data_available wakes the waiting thread),
// inline (answer inside on_data_available, in the middleware's receive thread). Both
// roles must use the same scheme only for inline's statistics to be meaningful.
// To take the co-simulation's extra traffic apart: --listeners K makes ping and pong wait
// for K passive readers (role listen, which reads every topic like gyro-logger), and
// --record makes ping write a second sample per round trip (a RecordBatch of one step), to
// the listeners only, as a paced plant sends its record after the measurement. All roles
// get the same options.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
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
constexpr const char* kRecordTopic = "gyrocosim/bench/records";  // RecordBatch, ping -> listen (--record)

struct Options {
  std::string role;
  int domain = -1;
  long samples = 20000;
  long warmup = 2000;
  std::string profile;
  double timeout_s = 30.0;
  std::string out;
  std::string wait = "slice";
  int listeners = 0;   // passive readers of every topic (role listen), like the logger
  bool record = false;  // ping also writes a RecordBatch sample per round trip, like the plant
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
    } else if (arg == "--wait") {
      o.wait = value();
    } else if (arg == "--listeners") {
      o.listeners = static_cast<int>(parse_long(arg, value(), 0, 8));
    } else if (arg == "--record") {
      o.record = true;
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  if (o.role != "ping" && o.role != "pong" && o.role != "listen") {
    throw std::invalid_argument("--role must be ping, pong or listen");
  }
  if (o.wait != "slice" && o.wait != "spin" && o.wait != "listener" && o.wait != "inline") {
    throw std::invalid_argument("--wait " + o.wait + ": expected slice, spin, listener or inline");
  }
  if (o.record && o.wait == "inline") throw std::invalid_argument("--record needs a --wait other than inline");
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

// Wakes the waiting thread when data arrives (--wait listener), or answers in the
// middleware's receive thread itself (--wait inline: `on_sample` runs in the callback).
class Arrivals : public fdds::DataReaderListener {
 public:
  std::function<void(fdds::DataReader*)> on_sample;  // inline mode only

  void on_data_available(fdds::DataReader* reader) override {
    if (on_sample) {
      on_sample(reader);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    arrived_ = true;
    cv_.notify_one();
  }
  // Waits for the next callback (or the timeout); false on timeout.
  bool wait(Clock::duration timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = cv_.wait_for(lock, timeout, [this] { return arrived_; });
    arrived_ = false;
    return got;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool arrived_ = false;
};

class Reader {
 public:
  Reader(Participant& p, const char* topic, fdds::TypeSupport type, Arrivals* listener) : participant_(p) {
    fdds::DataReaderQos qos = gyrocosim::dds::data_reader_qos(p, topic);
    reader_ = check_created(p.subscriber()->create_datareader(p.topic(topic, type), qos, listener,
                                                              listener != nullptr ? fdds::StatusMask::data_available()
                                                                                  : fdds::StatusMask::none()),
                            std::string("the reader of topic '") + topic + "'");
  }
  ~Reader() {
    // No callback may run while the reader goes away.
    if (reader_->set_listener(nullptr) != ReturnCode::RETCODE_OK) std::cerr << "warning: removing a listener failed\n";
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

template <class Msg>
void check_step(const Msg& sample, std::int64_t expected_step, const char* topic) {
  if (sample.step() != expected_step) {
    throw std::runtime_error(std::string("topic '") + topic + "': expected step " + std::to_string(expected_step) +
                             ", received " + std::to_string(sample.step()));
  }
}

// Blocks until the sample of `expected_step` arrived. --wait slice is the services'
// scheme (services/dds endpoints.hpp, Reader::take): take the next sample; if there is
// none, sleep on the reader for one slice (wait_for_unread_message) and look again.
// spin: look again at once (yielding the CPU); listener: sleep until on_data_available.
template <class Msg>
Msg take(fdds::DataReader* reader, Arrivals* arrivals, const std::string& wait, std::int64_t expected_step,
         Clock::time_point deadline, const char* topic) {
  Msg sample;
  fdds::SampleInfo info;
  for (;;) {
    ReturnCode rc = reader->take_next_sample(&sample, &info);
    if (rc == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      check_step(sample, expected_step, topic);
      return sample;
    }
    if (rc != ReturnCode::RETCODE_NO_DATA) check(rc, std::string("taking a sample of topic '") + topic + "'");
    if (Clock::now() > deadline) {
      throw DdsError(std::string("no sample of step ") + std::to_string(expected_step) + " on topic '" + topic +
                     "' within the timeout: is the other role running on this domain?");
    }
    if (wait == "slice") {
      reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(
          0, static_cast<std::uint32_t>(std::chrono::nanoseconds(gyrocosim::dds::kWaitSlice).count())));
    } else if (wait == "spin") {
      std::this_thread::yield();
    } else {
      arrivals->wait(gyrocosim::dds::kWaitSlice);
    }
  }
}

void write(fdds::DataWriter* writer, void* sample, const char* topic, std::int64_t step) {
  if (!writer->write(sample)) {
    throw DdsError(std::string("writing step ") + std::to_string(step) + " on topic '" + topic + "' failed");
  }
}

// Start-up: both endpoints matched (the peer's reader exists before the first write).
void wait_matched(fdds::DataWriter* writer, fdds::DataReader* reader, double timeout_s, int readers) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  for (;;) {
    fdds::PublicationMatchedStatus w;
    fdds::SubscriptionMatchedStatus r;
    r.current_count = 1;  // no reader given: only the writer's matches count
    check(writer->get_publication_matched_status(w), "reading the writer's match status");
    if (reader != nullptr) check(reader->get_subscription_matched_status(r), "reading the reader's match status");
    if (w.current_count >= readers && r.current_count >= 1) return;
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

gyrocosim::msg::Measurement make_ping(std::int64_t k) {
  gyrocosim::msg::Measurement m;
  m.step(k);
  m.t_ns(k * 100000000);
  m.beta(1e-3 * static_cast<double>(k % 97));
  m.gamma(-2e-4);
  m.psi_plus_alpha(0.5);
  return m;
}

gyrocosim::msg::Torques make_pong(const gyrocosim::msg::Measurement& m) {
  gyrocosim::msg::Torques t;
  t.step(m.step());
  t.t_ns(m.t_ns());
  t.m_zeta(m.beta());
  t.m_xstar(m.gamma());
  t.m_z(m.psi_plus_alpha());
  t.m_y1(0.0);
  return t;
}

// --wait inline: every sample is answered inside on_data_available (the middleware's
// receive thread); the main thread only waits for the end. Errors are passed to it.
class InlineLoop {
 public:
  void fail(const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) error_ = why;
    done_ = true;
    cv_.notify_all();
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    cv_.notify_all();
  }
  void wait(double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return done_; })) {
      throw DdsError("the round trips did not finish within the timeout");
    }
    if (!error_.empty()) throw std::runtime_error(error_);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::string error_;
};

// role listen: a passive reader of every topic that takes the samples of each round trip
// in order, and, like gyro-logger, lets a few accumulate when the last one is not there.
int listen(const Options& o) {
  Participant participant(o.domain, "gyro-bench-pingpong-listen", gyrocosim::dds::run_partition(0));
  Reader ping_reader(participant, kPingTopic, fdds::TypeSupport(new gyrocosim::msg::MeasurementPubSubType()), nullptr);
  Reader pong_reader(participant, kPongTopic, fdds::TypeSupport(new gyrocosim::msg::TorquesPubSubType()), nullptr);
  std::unique_ptr<Reader> record_reader;
  if (o.record) {
    record_reader = std::make_unique<Reader>(participant, kRecordTopic,
                                            fdds::TypeSupport(new gyrocosim::msg::RecordBatchPubSubType()), nullptr);
  }
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  const long total = o.warmup + o.samples;
  for (std::int64_t k = 0; k < total; ++k) {
    if (pong_reader.get()->get_unread_count() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    take<gyrocosim::msg::Measurement>(ping_reader.get(), nullptr, "slice", k, Clock::now() + timeout, kPingTopic);
    if (record_reader) {
      take<gyrocosim::msg::RecordBatch>(record_reader->get(), nullptr, "slice", k, Clock::now() + timeout, kRecordTopic);
    }
    take<gyrocosim::msg::Torques>(pong_reader.get(), nullptr, "slice", k, Clock::now() + timeout, kPongTopic);
  }
  return 0;
}

int run(const Options& o) {
  gyrocosim::dds::load_profiles(o.profile);
  if (o.role == "listen") return listen(o);
  Participant participant(o.domain, "gyro-bench-pingpong-" + o.role, gyrocosim::dds::run_partition(0));
  const bool ping = o.role == "ping";
  fdds::TypeSupport ping_type(new gyrocosim::msg::MeasurementPubSubType());
  fdds::TypeSupport pong_type(new gyrocosim::msg::TorquesPubSubType());
  Arrivals arrivals;
  const bool use_listener = o.wait == "listener" || o.wait == "inline";
  Writer writer(participant, ping ? kPingTopic : kPongTopic, ping ? ping_type : pong_type);
  const long total = o.warmup + o.samples;
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(o.samples));
  InlineLoop loop;
  std::int64_t next = 0;  // inline: the step expected next
  Clock::time_point sent_at;
  if (o.wait == "inline") {
    arrivals.on_sample = [&](fdds::DataReader* r) {
      try {
        for (;;) {
          fdds::SampleInfo info;
          if (ping) {
            gyrocosim::msg::Torques t;
            if (r->take_next_sample(&t, &info) != ReturnCode::RETCODE_OK) return;
            if (!info.valid_data) continue;
            const auto now = Clock::now();
            check_step(t, next, kPongTopic);
            if (next >= o.warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(now - sent_at).count());
            if (++next == total) return loop.finish();
            gyrocosim::msg::Measurement m = make_ping(next);
            sent_at = Clock::now();
            write(writer.get(), &m, kPingTopic, next);
          } else {
            gyrocosim::msg::Measurement m;
            if (r->take_next_sample(&m, &info) != ReturnCode::RETCODE_OK) return;
            if (!info.valid_data) continue;
            check_step(m, next, kPingTopic);
            gyrocosim::msg::Torques t = make_pong(m);
            write(writer.get(), &t, kPongTopic, next);
            if (++next == total) return loop.finish();
          }
        }
      } catch (const std::exception& e) {
        loop.fail(e.what());
      }
    };
  }
  // An inline pong answers in the callback as soon as a sample arrives: its writer must
  // have matched ping's reader before (a VOLATILE answer written earlier would never reach
  // it), so its reader, which ping waits for before its first write, comes after.
  if (!ping && o.wait == "inline") wait_matched(writer.get(), nullptr, o.timeout_s, 1 + o.listeners);
  Reader reader(participant, ping ? kPongTopic : kPingTopic, ping ? pong_type : ping_type,
                use_listener ? &arrivals : nullptr);
  wait_matched(writer.get(), reader.get(), o.timeout_s, 1 + o.listeners);
  std::unique_ptr<Writer> record_writer;
  if (ping && o.record) {
    record_writer = std::make_unique<Writer>(participant, kRecordTopic,
                                            fdds::TypeSupport(new gyrocosim::msg::RecordBatchPubSubType()));
    wait_matched(record_writer->get(), reader.get(), o.timeout_s, o.listeners);
  }

  // Each side saw its own matches; give the other side's discovery a moment to see them
  // too, so that ping's first VOLATILE sample is not written before pong's reader knows
  // ping's writer (the services have their READY handshake for this).
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  const double cpu0 = cpu_seconds();
  const auto wall0 = Clock::now();
  if (o.wait == "inline") {
    if (ping) {
      gyrocosim::msg::Measurement m = make_ping(0);
      sent_at = Clock::now();
      write(writer.get(), &m, kPingTopic, 0);
    }
    loop.wait(o.timeout_s + 1e-4 * static_cast<double>(total));
  } else {
    for (std::int64_t k = 0; k < total; ++k) {
      if (ping) {
        gyrocosim::msg::Measurement m = make_ping(k);
        const auto t0 = Clock::now();
        write(writer.get(), &m, kPingTopic, k);
        if (record_writer) {
          gyrocosim::msg::RecordBatch x;  // one step's record, as a paced plant sends it
          x.step(k);
          x.records().resize(1);
          x.records()[0].truth_alpha(m.beta());
          write(record_writer->get(), &x, kRecordTopic, k);
        }
        take<gyrocosim::msg::Torques>(reader.get(), &arrivals, o.wait, k, Clock::now() + timeout, kPongTopic);
        const auto t1 = Clock::now();
        if (k >= o.warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      } else {
        const auto m =
            take<gyrocosim::msg::Measurement>(reader.get(), &arrivals, o.wait, k, Clock::now() + timeout, kPingTopic);
        gyrocosim::msg::Torques t = make_pong(m);
        write(writer.get(), &t, kPongTopic, k);
      }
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
                "\"ping_cpu_s\": %.3f, \"wait\": \"%s\"}",
                o.samples, o.warmup, percentile(sorted, 0.50), percentile(sorted, 0.90), percentile(sorted, 0.99),
                percentile(sorted, 0.999), sorted.front(), mean, sorted.back(), wall_s, cpu_s, o.wait.c_str());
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
              << "\nusage: gyro-bench-pingpong --role ping|pong|listen --domain N [--samples M] [--warmup W]"
                 " [--profile FILE] [--timeout S] [--wait slice|spin|listener|inline] [--out FILE.json]"
                 " [--listeners K] [--record]\n";
    return 2;
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::cerr << "gyro-bench-pingpong (" << options.role << "): " << e.what() << "\n";
    return 1;
  }
}

// gyro-monitor: a web page of co-simulation runs. Live, it is an observer like gyro-tap: it
// joins a domain (and a run's partition, or every run's), reads the status and records
// topics with best-effort readers (dds::observer_reader_qos: no member ever waits for it)
// and writes nothing; with --run DIR it shows a finished run directory, without DDS.
// Exits 0 after --duration, 1 on a usage error or its own failure, 128 + n on signal n.
#include <unistd.h>

#include <chrono>
#include <climits>
#include <exception>
#include <iostream>
#include <thread>


#include "gyrocosim/config/error.hpp"
#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/observer_main.hpp"
#include "gyrocosim/dds/observer_reader.hpp"
#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/topics.hpp"
#include "http.hpp"
#include "monitor.hpp"

namespace gyrocosim {
namespace {

// How often the monitor takes what arrived (the readers' histories hold more than arrives
// meanwhile at full speed), as gyro-tap does.
constexpr std::chrono::milliseconds kTick{50};

// The page's files: --assets, else share/gyrocosim/monitor beside the program's bin/.
std::string assets_dir(const monitor::Options& options) {
  if (!options.assets.empty()) return options.assets;
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) throw std::runtime_error("cannot find the program's own path: pass --assets DIR");
  std::string dir(exe, static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.rfind('/'));
  return dir + "/../share/gyrocosim/monitor";
}

int serve(const monitor::Options& options) {
  std::unique_ptr<config::Scenario> scenario;
  std::uint64_t hash = 0;
  if (!options.scenario.empty()) {
    scenario = std::make_unique<config::Scenario>(config::load_scenario(options.scenario));
    hash = dds::fnv1a64(scenario->yaml_text);
  }
  monitor::Monitor monitor(options, std::move(scenario), hash);
  if (!options.run_dir.empty()) monitor.load_run_directory(options.run_dir);

  const auto start = std::chrono::steady_clock::now();
  const auto clock = [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  monitor::WebServer web(monitor, assets_dir(options), clock);
  if (monitor::listens_on_all_interfaces(options.host)) {
    std::cerr << "gyro-monitor: warning: listening on every interface (" << options.host
              << "): anyone who reaches this host can read the run, without a password; "
                 "prefer 127.0.0.1 and an SSH tunnel (README)\n";
  }
  const int port = web.start(options.host, options.port);
  const std::string shown = options.host.find(':') != std::string::npos ? "[" + options.host + "]" : options.host;
  std::cout << "gyro-monitor: http://" << shown << ":" << port << "/ ("
            << (options.run_dir.empty() ? "domain " + std::to_string(options.domain) : "run directory " + options.run_dir)
            << ")\n"
            << std::flush;

  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::ObserverReader<msg::Status, msg::StatusPubSubType>> status;
  std::unique_ptr<dds::ObserverReader<msg::RecordBatch, msg::RecordBatchPubSubType>> records;
  if (options.run_dir.empty()) {
    dds::load_profiles(options.profile);
    const std::string partition = options.run_id ? dds::run_partition(*options.run_id) : dds::kAnyRunPartition;
    participant = std::make_unique<dds::Participant>(options.domain, dds::instance_name("gyro-monitor"), partition);
    status = std::make_unique<dds::ObserverReader<msg::Status, msg::StatusPubSubType>>(*participant, dds::kStatusTopic);
    records = std::make_unique<dds::ObserverReader<msg::RecordBatch, msg::RecordBatchPubSubType>>(
        *participant, dds::TopicTraits<msg::RecordBatch>::name);
  }
  for (;;) {
    std::this_thread::sleep_for(kTick);
    const double now = clock();
    if (status) {
      status->drain([&](const msg::Status& s, const federation::WriterId& w) {
        monitor.on_status(dds::from_msg(s), w, now);
      });
      records->drain([&](const msg::RecordBatch& b, const federation::WriterId& w) { monitor.on_records(b, w, now); });
      monitor.tick(now);
    }
    int code = -1;
    if (options.duration_s > 0 && now >= options.duration_s) code = kExitOk;
    if (const int sig = dds::pending_signal()) code = kExitSignalBase + sig;
    if (code >= 0) {
      dds::arm_exit_watchdog(code);  // the teardown below is bounded like the services'
      web.stop();
      return code;
    }
  }
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::observer_main(argc, argv, "gyro-monitor", gyrocosim::monitor::parse_options, gyrocosim::monitor::usage,
                                       gyrocosim::serve);
}

// gyro-tap: an observer of co-simulation runs. It joins a domain (and a run's partition,
// or every run's), reads the status and records topics with best-effort readers
// (dds::observer_reader_qos: no member ever waits for it) and prints what tap.hpp makes of
// them. It writes nothing. Exits 0 when the run's logger says FINISHED or after
// --duration, 1 on a usage error or its own failure, 128 + n on signal n.
#include <unistd.h>

#include <chrono>
#include <exception>
#include <iostream>
#include <thread>


#include "gyrocosim/dds/error.hpp"
#include "gyrocosim/dds/exit.hpp"
#include "gyrocosim/dds/observer_main.hpp"
#include "gyrocosim/dds/observer_reader.hpp"
#include "gyrocosim/dds/participant.hpp"
#include "gyrocosim/dds/qos.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/topics.hpp"
#include "tap.hpp"

namespace gyrocosim {
namespace {

// How often the tap takes what arrived; the readers' histories (kObserverDepth) hold
// more than arrives meanwhile at full speed.
constexpr std::chrono::milliseconds kTick{50};

int watch(const tap::Options& options) {
  dds::load_profiles(options.profile);
  const std::string partition = options.run_id ? dds::run_partition(*options.run_id) : dds::kAnyRunPartition;
  dds::Participant participant(options.domain, dds::instance_name("gyro-tap"), partition);
  dds::ObserverReader<msg::Status, msg::StatusPubSubType> status(participant, dds::kStatusTopic);
  dds::ObserverReader<msg::RecordBatch, msg::RecordBatchPubSubType> records(participant,
                                                                    dds::TopicTraits<msg::RecordBatch>::name);
  tap::Tap tap(options, std::cout, std::cerr);
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    std::this_thread::sleep_for(kTick);
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    status.drain([&](const msg::Status& s, const federation::WriterId& w) { tap.on_status(s, w, now); });
    records.drain([&](const msg::RecordBatch& b, const federation::WriterId& w) { tap.on_records(b, w, now); });
    tap.tick(now);
    int code = -1;
    if (tap.finished() || (options.duration_s > 0 && now >= options.duration_s)) code = kExitOk;
    if (const int sig = dds::pending_signal()) code = kExitSignalBase + sig;
    if (code >= 0) {
      dds::arm_exit_watchdog(code);  // the teardown below is bounded like the services'
      return code;
    }
  }
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::observer_main(argc, argv, "gyro-tap", gyrocosim::tap::parse_options, gyrocosim::tap::usage,
                                       gyrocosim::watch);
}

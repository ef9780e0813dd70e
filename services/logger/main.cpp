// gyro-logger: takes every sample of every topic, in step order, and writes the run
// directory (truth.csv, measurements.csv, torques.csv, vehicle.csv, summary.json, plots).
// It is off the critical path: nobody waits for it per step; it reports its progress
// every kProgressInterval steps and the others stay a bounded number of steps ahead.
// The run is finished only when every row is on disk and summary.json is written.
// Crash safety: rows reach the kernel whole (CsvWriter), at the latest every 64 rows or
// 100 ms, before every progress report, and whenever the logger waits for a sample (the
// idle hook), so a killed logger loses at most what it took in its last ~0.1 s.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include <unistd.h>

#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim {
namespace {
using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kBatchWait{2};

// "t = 312.4 / 900.0 s  RTF 85.2  ETA 7 s" on one terminal line, at most twice a second.
class ProgressLine {
 public:
  ProgressLine(bool enabled, double total_s) : enabled_(enabled), total_s_(total_s) {}
  void update(double t, double wall_s, bool last) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (!last && now - shown_ < std::chrono::milliseconds(500)) return;
    shown_ = now;
    if (t <= 0.0 || wall_s <= 0.0) {
      std::fprintf(stderr, "\rt = %.1f / %.1f s", t, total_s_);
    } else {
      const double rtf = t / wall_s;
      std::fprintf(stderr, "\rt = %.1f / %.1f s  RTF %.1f  ETA %.0f s   ", t, total_s_, rtf, (total_s_ - t) / rtf);
    }
    pending_ = !last;
    if (last) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  // Ends the line, so that an error message that follows starts on its own line.
  void end() {
    if (pending_) std::fputc('\n', stderr);
    pending_ = false;
  }

 private:
  bool enabled_;
  double total_s_;
  bool pending_ = false;
  Clock::time_point shown_{};
};

// Clears the session's idle hook when the tables it flushes go away.
class IdleFlush {
 public:
  IdleFlush(dds::Session& session, output::RunTables& tables) : session_(session) {
    session_.set_idle_hook([&tables]() { tables.flush(); });
  }
  ~IdleFlush() { session_.set_idle_hook(nullptr); }
  IdleFlush(const IdleFlush&) = delete;
  IdleFlush& operator=(const IdleFlush&) = delete;

 private:
  dds::Session& session_;
};

void run(dds::ServiceContext& context) {
  const config::Scenario& scenario = context.scenario;
  dds::Session& session = context.session;
  const std::string& dir = context.options.out_dir;
  std::filesystem::create_directories(dir);
  if (::access(dir.c_str(), W_OK) != 0) throw std::runtime_error(dir + ": the output directory is not writable");
  dds::Reader<msg::Vehicle> vehicle(session);
  dds::Reader<msg::Instruments> instruments(session);
  dds::Reader<msg::Measurement> measurements(session);
  dds::Reader<msg::Truth> truth(session);
  dds::Reader<msg::Torques> torques(session);

  const std::int64_t last = scenario.cosim.steps;
  const std::int64_t dt_ns = scenario.cosim.dt_ns;
  output::RunSummary summary;
  summary.mode = "distributed";
  summary.steps = last;
  summary.simulated_s = model::step_time_s(last, dt_ns);
  output::AlphaTracker alpha;
  ProgressLine progress(context.options.progress, summary.simulated_s);
  auto record = [&]() {
    summary.wall_s = std::chrono::duration<double>(Clock::now() - session.started_at()).count();
    summary.alpha = alpha.stats();
    summary.samples_per_topic = {{"vehicle", vehicle.received()},
                                 {"instruments", instruments.received()},
                                 {"measurements", measurements.received()},
                                 {"truth", truth.received()},
                                 {"torques", torques.received()}};
  };

  session.start();
  // Only now, with this logger accepted into the run: a second logger that tries to join
  // a running run refuses itself in start() and so never truncates the files.
  output::RunTables tables(dir);
  const IdleFlush idle_flush(session, tables);
  try {
    for (std::int64_t k = 0; k <= last; ++k) {
      // Off the critical path, the logger need not wake up for every sample: when the
      // last sample of this step (the torques) is not there yet, let a few steps
      // accumulate, leaving the CPU to the loop. The flow control bounds how many.
      if (torques.unread() == 0) {
        session.poll();
        std::this_thread::sleep_for(kBatchWait);
      }
      const double t = model::step_time_s(k, dt_ns);
      tables.vehicle(k, t, dds::from_msg(vehicle.take(k)));
      instruments.take(k);  // not a table of the run directory: checked and counted
      tables.measurement(k, t, dds::from_msg(measurements.take(k)));
      const model::GyroAngles x = dds::from_msg(truth.take(k));
      tables.truth(k, t, x);
      alpha.add(t, x.alpha);
      tables.torques(k, t, dds::from_msg(torques.take(k)));
      summary.last_step = k;
      session.step_done(k);
      if ((k + 1) % dds::kProgressInterval == 0 || k == last) {
        tables.flush();  // "written" in the progress report means handed to the kernel
        session.announce(msg::STATE_RUNNING, k);
      }
      progress.update(t, std::chrono::duration<double>(Clock::now() - session.started_at()).count(), k == last);
    }
    tables.close();
  } catch (const std::exception& e) {
    // Whatever was received stays on disk, and the summary says how the run ended.
    progress.end();
    tables.close();
    record();
    summary.status = dynamic_cast<const dds::Interrupted*>(&e) != nullptr ? "interrupted" : "failed";
    summary.error = e.what();
    output::write_summary(dir, scenario, summary);
    throw;
  }
  record();
  output::write_summary(dir, scenario, summary);
  session.announce_finished(last);
  output::make_plots(dir);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_LOGGER, "gyro-logger",
                                         gyrocosim::run);
}

// gyro-logger: takes the plant's record of every step (topic records: the step's motion,
// true state, measurement and torques), in step order, and writes the run directory
// (truth.csv, measurements.csv, torques.csv, vehicle.csv, summary.json, plots).
// It is off the critical path: nobody waits for it per step; it reports its progress
// every kProgressInterval steps and the others stay a bounded number of steps ahead.
// The run is finished only when every row is on disk and summary.json is written.
// Crash safety: rows reach the kernel whole (CsvWriter), at the latest every 64 rows or
// 100 ms, before every progress report, and whenever the logger waits for a sample (the
// idle hook), so a killed logger loses at most what it took in its last ~0.1 s. When the
// run stops (a peer failed or was lost, a bad sample, a signal) it first records every
// sample that has already arrived, in step order, up to the first gap or bad sample.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim {
namespace {
using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kBatchWait{2};
// After a failure, how long the logger waits at most for the others' last samples (they
// give theirs up to 1 s to be acknowledged before they announce why they stopped).
constexpr std::chrono::milliseconds kSettleTime{2500};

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

// One logger per run directory: an exclusive flock on the directory, held while this
// process lives (the kernel drops it however the process ends), so that a second logger
// started with the same --out fails before it could truncate the files.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw std::runtime_error(dir + ": cannot open the output directory: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error(dir + ": " + (error == EWOULDBLOCK ? "another gyro-logger is writing this run directory"
                                                                  : std::string("cannot lock it: ") + std::strerror(error)));
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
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
  const DirectoryLock lock(dir);
  dds::BatchReader<msg::RecordBatch> records(session);

  const std::int64_t last = scenario.cosim.steps;
  const std::int64_t dt_ns = scenario.cosim.dt_ns;
  output::RunSummary summary;
  summary.mode = "distributed";
  summary.steps = last;
  ProgressLine progress(context.options.progress, model::step_time_s(last, dt_ns));

  // Created once this logger is part of the run: summary.json's space first, then the tables.
  std::optional<output::SummaryFile> summary_file;
  std::optional<output::RunTables> tables;
  // summary.json from what is on disk (after the tables are closed).
  auto write_summary = [&]() {
    summary.wall_s = std::chrono::duration<double>(Clock::now() - session.started_at()).count();
    summary.take_tables(tables ? &*tables : nullptr, scenario);
    summary.samples_per_topic = {{"records", records.received()}};
    summary_file->write(scenario, summary);
  };
  auto open_files = [&]() {
    summary_file.emplace(dir, scenario);  // a full disk fails here, before any table
    try {
      tables.emplace(dir, scenario);
    } catch (const output::WriteError& e) {  // a header: summary.json says so
      summary.status = "failed";
      summary.error = e.what();
      write_summary();
      throw;
    }
  };
  // The rows of step k from its record. Waits for it (`wait`) or returns false if it has
  // not arrived.
  auto record_step = [&](std::int64_t k, bool wait) -> bool {
    std::optional<msg::Record> sample = wait ? std::optional(records.take(k)) : records.try_take(k);
    if (!sample) return false;
    const double t = model::step_time_s(k, dt_ns);
    const dds::StepRecord r = dds::from_msg(*sample);
    tables->vehicle(k, t, r.vehicle);
    tables->measurement(k, t, r.measured);
    tables->truth(k, t, r.truth);
    tables->torques(k, t, r.torques);
    session.step_done(k);
    return true;
  };

  // How the run ended, into summary.json (after the tables are closed). Returns the error
  // as recorded: e's, with what could not be written after it.
  auto write_failure = [&](const std::exception& e) -> std::string {
    // Interrupted also when a peer's report of its own SIGINT/SIGTERM came in first.
    const auto* error = dynamic_cast<const dds::Error*>(&e);
    const bool interrupted = (error != nullptr && error->code() == dds::Errc::interrupted) || dds::pending_signal() != 0;
    summary.status = interrupted ? "interrupted" : "failed";
    summary.error = e.what();
    if (!summary_file) return summary.error;  // the disk took not even summary.json's space
    if (tables) tables->close(summary.status, summary.error);
    try {
      write_summary();
    } catch (const output::WriteError& w) {
      return summary.error + "; then: " + w.what();
    }
    return summary.error;
  };
  try {
    session.start();
  } catch (const dds::Error& e) {
    // A refusal (a second logger, a run under way) must not touch the files; any other
    // start-up failure ends this run, and the run directory says so.
    if (e.code() != dds::Errc::refused) {
      try {
        open_files();
        write_failure(e);
      } catch (const output::WriteError& w) {
        std::cerr << "gyro-logger: " << w.what() << "\n";
      }
    }
    throw;
  }
  // Only now, with this logger accepted into the run: a second logger that tries to join
  // a running run refuses itself in start() and so never truncates the files.
  open_files();
  const IdleFlush idle_flush(session, *tables);
  std::int64_t k = 0;
  try {
    for (; k <= last; ++k) {
      // Off the critical path, the logger need not wake up for every sample: when this
      // step's record is not there yet, let a few steps accumulate, leaving the CPU to
      // the loop. The flow control bounds how many.
      if (!records.at_hand() && records.unread() == 0) {
        session.poll();
        std::this_thread::sleep_for(kBatchWait);
      }
      record_step(k, true);
      if ((k + 1) % dds::kProgressInterval == 0 || k == last) {
        tables->flush();  // "recorded" in the progress report means handed to the kernel
        session.announce(msg::STATE_RUNNING, k);
      }
      progress.update(model::step_time_s(k, dt_ns),
                      std::chrono::duration<double>(Clock::now() - session.started_at()).count(), k == last);
    }
    tables->close(summary.status, summary.error);
    if (summary.status != "completed") throw output::WriteError(summary.error);
  } catch (const output::WriteError& e) {
    // The disk (or the file system) refuses: nothing more can be recorded, and no sample is
    // lost to a drain (the failed step's sample is taken already). Said first, naming the file.
    progress.end();
    throw output::WriteError(write_failure(e) + " (the tables end at step " + std::to_string(tables->last_step()) + ")");
  } catch (const std::exception& e) {
    // The run is over, but what the others published is recorded: every sample that has
    // arrived or arrives until each of them is gone or has said why it stopped (each
    // first gives what it wrote up to 1 s to be acknowledged), in step order, up to the
    // first gap or bad sample; at most kSettleTime. Then the summary says how it ended.
    progress.end();
    const auto settle_until = Clock::now() + kSettleTime;
    try {
      for (;;) {
        while (k <= last && record_step(k, false)) ++k;
        if (k > last || session.others_settled() || Clock::now() >= settle_until) break;
        session.settle(std::chrono::milliseconds(20));
      }
      while (k <= last && record_step(k, false)) ++k;
    } catch (const std::exception& drain_error) {
      std::cerr << "gyro-logger: recorded what had arrived up to: " << drain_error.what() << "\n";
    }
    const std::string recorded = write_failure(e);
    if (recorded != e.what()) std::cerr << "gyro-logger: " << recorded.substr(std::strlen(e.what()) + 2) << "\n";
    throw;
  }
  write_summary();
  session.announce_finished(last);
  output::make_plots(dir, summary.certificate);
}

}  // namespace
}  // namespace gyrocosim

int main(int argc, char** argv) {
  return gyrocosim::dds::service_main(argc, argv, gyrocosim::msg::ROLE_LOGGER, "gyro-logger",
                                         gyrocosim::run);
}

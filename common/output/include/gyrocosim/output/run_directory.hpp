#pragma once
// The run directory contract: truth.csv, measurements.csv, torques.csv, vehicle.csv,
// run.h5, summary.json and plots. Other tools and the tests read it.
#include <array>
#include <exception>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/types.hpp"
#include "gyrocosim/output/csv_writer.hpp"
#include "gyrocosim/output/run_h5.hpp"
#include "gyrocosim/output/write_error.hpp"
#include "gyrocosim/stability/certificate.hpp"

namespace gyrocosim::output {

// Figures of merit for alpha (null where they do not apply, e.g. alpha_0 = 0).
struct AlphaStats {
  double max_abs_alpha_deg = 0.0;
  double final_alpha_deg = 0.0;
  std::optional<double> t_1e_s;          // first t with |alpha| <= |alpha_0| / e
  std::optional<double> t_1pct_settle_s; // t after which |alpha| stays below 1% of |alpha_0|
};

// Accumulates alpha step by step (steps in order) so no series is kept in memory.
class AlphaTracker {
 public:
  void add(double t, double alpha);
  AlphaStats stats() const;

 private:
  bool first_ = true;
  double alpha0_ = 0.0, max_abs_ = 0.0, last_ = 0.0;
  std::optional<double> t_1e_;
  std::optional<double> settle_t_;  // first t after the latest |alpha| >= 1% |alpha_0|
  bool above_1pct_ = false;         // the latest sample was at or above 1% |alpha_0|
};

// The four tables of a run, into the CSV files and run.h5 as scenario.output says.
// A step's four rows may come in any order; at each step's end the tables are handed to
// the kernel together when `flush_rows` steps are buffered or 100 ms have passed (and on
// flush()): the CSVs first, then run.h5, so run.h5 never holds a row the CSVs do not.
// A failed write (WriteError: a full disk, EIO, a file system gone read-only) of a CSV
// brings every CSV back to the last step all of them held (the step of the last flush that
// succeeded everywhere; truncating the one that failed to its last complete row); one of
// run.h5 leaves the CSVs at this flush's step and deletes run.h5 (RunH5::abandon). Then the
// rows not yet written are dropped, nothing more is written, and the error is rethrown.
// alpha() and certificate() describe the CSVs' steps on disk.
// Rows are kept as numbers until a flush formats and writes them. With `background`
// (gyro-sim), one writer thread creates the files (run.h5's creation takes milliseconds),
// formats the rows handed to it in parts (queued, run_tables.cpp), writes them at each
// flush and, in close(), ends run.h5's SWMR session while the CSVs are fsynced: the file
// creation, the numbers' formatting, the writes and run.h5's compression overlap the steps'
// computation; a failure of any is thrown by a later flush() or hand-over, or by close().
// Without it (the logger, whose progress reports say "on disk"), the constructor creates
// the files and flush() returns once the rows are written.
class RunTables {
 public:
  RunTables(const std::string& dir, const config::Scenario& scenario, std::int64_t flush_rows = 64,
            bool background = false);
  ~RunTables();  // drops the rows not yet flushed: the tables stay at last_step()
  RunTables(const RunTables&) = delete;
  RunTables& operator=(const RunTables&) = delete;
  void truth(std::int64_t step, double t, const model::GyroAngles& x);
  void measurement(std::int64_t step, double t, const model::Measurement& m);
  void torques(std::int64_t step, double t, const model::Torques& m);
  void vehicle(std::int64_t step, double t, const model::VehicleState& v);
  void flush();
  // Ends the tables. status and error (completed | interrupted | failed, as summary.json)
  // are in-out: "completed" flushes and closes every file, and a write that fails then makes
  // it "failed" with that error. After a failure the rows not on disk are dropped; what
  // cannot be recorded then (run.h5's status on a full disk) is added to the error.
  void close(std::string& status, std::string& error);
  void close() {  // a completed run (the tests)
    std::string status = "completed", error;
    close(status, error);
    if (status != "completed") throw WriteError(error);
  }
  std::int64_t last_step() const { return last_step_; }  // the last step every table holds (-1: none)
  const AlphaStats& alpha() const { return alpha_on_disk_; }
  const stability::Certificate& certificate() const { return certificate_; }

 private:
  // One table's rows not yet written: steps, and t and the values row after row.
  struct Rows {
    std::vector<std::int64_t> steps;
    std::vector<double> values;
  };
  // What one flush writes, and what it says once written.
  struct Batch {
    std::array<Rows, 4> rows;
    std::int64_t last_step = -1;
    AlphaStats alpha;
    stability::Certificate certificate;
    bool flush = true;         // false: rows only handed over, to be formatted (background)
    bool last = false;         // close()'s flush: the CSVs' write-back may start at once
    bool csv_written = false;  // the CSVs took it (so last_step and the rest hold)
    std::exception_ptr error;  // the flush's WriteError
  };
  void row(std::size_t table, std::int64_t step, double t, std::initializer_list<double> values);
  void open(const std::string& dir, const config::Scenario& scenario);  // creates the files
  void writer_loop(const std::string& dir, const config::Scenario& scenario);  // the writer thread
  void write(Batch& batch) noexcept;  // on the writer thread or inline
  void hand_over(bool flush);  // filling_ to the writer thread
  void reserve(Batch& batch) const;
  void clear(Batch& batch);
  // Commits the flushes the writer has written, in order (with `wait`, once at most `keep`
  // remain to write; keep = 0: and the files' creation is done); throws the first error
  // (failed_ then).
  void collect(bool wait, std::size_t keep = 0);
  void commit(Batch& batch, std::exception_ptr& error);  // error: the first one so far
  void commit(Batch& batch);                              // inline: throws its error
  std::string fail(std::size_t failed_csv);
  std::array<std::optional<CsvWriter>, 4> csv_;  // in the order of run_tables.cpp's kTables
  std::array<std::size_t, 4> columns_{};         // values per row (t included)
  std::unique_ptr<RunH5> h5_;
  std::int64_t flush_rows_;
  bool background_;
  Batch filling_;
  std::vector<Batch> spare_;  // written batches, emptied: their vectors' room is reused
  // The writer thread's hand-over (under writer_mutex_): queue_ holds the flushes handed
  // over, oldest first, of which the first written_ are written (the next one is being
  // written; a deque keeps it in place while more are appended).
  std::mutex writer_mutex_;
  std::condition_variable writer_wake_, writer_done_;
  std::deque<Batch> queue_;
  std::size_t written_ = 0;
  bool opened_ = false;              // the writer has created the files (or failed to)
  std::exception_ptr open_error_;    // ... that failure, until collect() throws it
  bool writer_stop_ = false;
  bool writer_ending_h5_ = false;    // a job for the writer: h5_->end_swmr()
  std::exception_ptr h5_end_error_;  // its failure, for close()
  std::thread writer_;
  int rows_in_step_ = 0;             // rows of the step being written
  std::int64_t pending_steps_ = 0;   // complete steps not yet flushed
  std::int64_t filling_steps_ = 0;   // ... of which in filling_ (the others handed over)
  std::int64_t written_step_ = -1;   // the last complete step given
  std::int64_t last_step_ = -1;      // the last step flushed everywhere
  std::int64_t last_flush_ns_ = 0;
  bool failed_ = false;              // a write failed: nothing more is written
  bool closed_ = false;
  bool closing_ = false;             // close() has begun: its flush is the last
  AlphaTracker alpha_;
  stability::CertificateTracker certificate_tracker_;
  AlphaStats alpha_on_disk_;
  stability::Certificate certificate_;  // as of last_step_
};

// What summary.json says. gyro-sim and the logger fill in the same fields the same way,
// so that the two say the same thing after a failure too: what was written and reached
// comes from last_step alone.
struct RunSummary {
  std::string status = "completed";  // completed | interrupted | failed
  std::string error;                 // empty unless failed
  std::string mode;                  // "local" (gyro-sim) or "distributed"
  std::int64_t steps = 0;            // the run's last step N (cosim.steps)
  double wall_s = 0.0;
  std::map<std::string, std::int64_t> samples_per_topic;
  AlphaStats alpha;
  stability::Certificate certificate;  // stability_certificate, from the steps on disk
  std::int64_t last_step = -1;       // last step with every table row on disk

  // last_step, alpha and certificate from what `tables` holds on disk (nullptr: the
  // tables could not be created, nothing is on disk).
  void take_tables(const RunTables* tables, const config::Scenario& scenario);
  // The rows written to each table: steps 0..last_step.
  std::int64_t rows() const { return last_step + 1; }
  // The simulated time reached: t of the last step on disk (0 before any).
  double simulated_s(std::int64_t dt_ns) const;
};

// summary.json's text (dt_ns and the rest of the configuration from `scenario`).
std::string summary_json(const config::Scenario& scenario, const RunSummary& summary);

// summary.json, its space reserved when the run starts (summary.json.tmp, the length of
// the summary's fixed text plus a margin), so that a full disk still lets it be written:
// write() fills that space in place and renames it to summary.json (a reader never sees a
// half-written summary; a killed writer leaves only summary.json.tmp). The reservation
// holds on file systems that overwrite in place (ext4, xfs, tmpfs), not on copy-on-write
// ones (btrfs, ZFS), and nothing holds on a file system gone read-only.
class SummaryFile {
 public:
  SummaryFile(const std::string& dir, const config::Scenario& scenario);  // throws WriteError
  ~SummaryFile();
  SummaryFile(const SummaryFile&) = delete;
  SummaryFile& operator=(const SummaryFile&) = delete;
  void write(const config::Scenario& scenario, const RunSummary& summary);  // throws WriteError

 private:
  std::string path_, tmp_;
  int fd_ = -1;
};

// PNG plots of alpha..delta and the torques against time, with gnuplot; the intervals where
// the run left the region of the conditions (2.19) (certificate.outside) shaded on each
// panel, when there are any. Returns false (and says why on stderr) when gnuplot is missing
// or fails: plots never fail a run.
bool make_plots(const std::string& dir, const stability::Certificate& certificate);

std::string program_version();

}  // namespace gyrocosim::output

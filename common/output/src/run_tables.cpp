#include <algorithm>
#include <chrono>

#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
enum Table : std::size_t { kTruth, kMeasurements, kTorques, kVehicle, kTableCount };
constexpr std::int64_t kMaxFlushDelayNs = 100'000'000;  // 100 ms: what a killed writer loses at most
// With a writer thread, the rows go to it every 256 steps, to be formatted while the steps
// go on, and a flush hands over only the last ones (close() waits for 256 steps' formatting,
// not 1024). Up to 16 hand-overs (4096 steps) wait for it: the steps go on while it creates
// the files (longer than the first 1024 steps take) or catches up after a slow write.
constexpr std::int64_t kHandOverSteps = 256;
constexpr std::size_t kMaxQueued = 16;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The tables' columns and units, for the CSV headers and run.h5 (one list for both).
const std::vector<TableSpec>& tables() {
  static const std::vector<TableSpec> specs = {
      {"truth", {{"step", "1"}, {"t", "s"}, {"alpha", "rad"}, {"beta", "rad"}, {"gamma", "rad"}, {"delta", "rad"}}},
      {"measurements", {{"step", "1"}, {"t", "s"}, {"beta", "rad"}, {"gamma", "rad"}, {"psi_plus_alpha", "rad"}}},
      {"torques", {{"step", "1"}, {"t", "s"}, {"m_zeta", "N m"}, {"m_xstar", "N m"}, {"m_z", "N m"}, {"m_y1", "N m"}}},
      {"vehicle",
       {{"step", "1"}, {"t", "s"}, {"lat", "rad"}, {"lon", "rad"}, {"vn", "m/s"}, {"ve", "m/s"}, {"course", "rad"},
        {"speed", "m/s"}}},
  };
  return specs;
}
}  // namespace

RunTables::RunTables(const std::string& dir, const config::Scenario& scenario, std::int64_t flush_rows,
                     bool background)
    : flush_rows_(flush_rows), background_(background), last_flush_ns_(now_ns()), certificate_tracker_(scenario),
      alpha_on_disk_(alpha_.stats()), certificate_(certificate_tracker_.certificate()) {
  for (std::size_t i = 0; i < tables().size(); ++i) columns_[i] = tables()[i].columns.size() - 1;
  reserve(filling_);
  if (!background_) {
    open(dir, scenario);
    return;
  }
  writer_ = std::thread([this, dir, scenario] { writer_loop(dir, scenario); });
}

RunTables::~RunTables() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    writer_stop_ = true;
  }
  writer_wake_.notify_one();
  writer_.join();
}

void RunTables::open(const std::string& dir, const config::Scenario& scenario) {
  if (scenario.output.csv) {
    for (std::size_t i = 0; i < tables().size(); ++i) {
      std::vector<std::string> header;
      for (const Column& c : tables()[i].columns) header.emplace_back(c.name);
      csv_[i].emplace(dir + "/" + tables()[i].name + ".csv", header);
    }
  }
  // gyro-sim (background) trades memory for time: at most ~12 MB more, no reopening of the
  // default flight's file (two otherwise, on the writer's path).
  const std::uint64_t reopen_rows = background_ ? 4 * RunH5::kReopenRows : RunH5::kReopenRows;
  if (scenario.output.hdf5) h5_ = std::make_unique<RunH5>(dir + "/run.h5", scenario, tables(), reopen_rows);
}

void RunTables::writer_loop(const std::string& dir, const config::Scenario& scenario) {
  std::exception_ptr open_error;
  try {
    open(dir, scenario);
  } catch (...) {
    open_error = std::current_exception();
  }
  bool failed = open_error != nullptr;  // then nothing more is written: the batches queued are dropped
  std::unique_lock<std::mutex> lock(writer_mutex_);
  opened_ = true;
  open_error_ = open_error;
  for (;;) {
    writer_done_.notify_one();
    writer_wake_.wait(lock, [this] { return written_ < queue_.size() || writer_ending_h5_ || writer_stop_; });
    if (written_ < queue_.size()) {
      Batch& batch = queue_[written_];  // stays in place: the main thread only appends and pops written ones
      lock.unlock();
      if (failed) {
        clear(batch);
      } else {
        write(batch);
        failed = batch.error != nullptr;
      }
      lock.lock();
      ++written_;
    } else if (writer_ending_h5_) {
      lock.unlock();
      try {
        h5_->end_swmr();
      } catch (...) {
        h5_end_error_ = std::current_exception();
      }
      lock.lock();
      writer_ending_h5_ = false;
    } else {
      return;
    }
  }
}

void RunTables::row(std::size_t table, std::int64_t step, double t, std::initializer_list<double> values) {
  if (failed_ || closed_) throw std::logic_error("RunTables: a row after the tables were closed or failed");
  if (values.size() != columns_[table] - 1) throw std::logic_error("RunTables: wrong number of columns");
  Rows& rows = filling_.rows[table];
  rows.steps.push_back(step);
  rows.values.push_back(t);
  rows.values.insert(rows.values.end(), values.begin(), values.end());
  if (++rows_in_step_ < static_cast<int>(kTableCount)) return;
  // The step is complete in every table.
  rows_in_step_ = 0;
  written_step_ = step;
  ++filling_steps_;
  if (++pending_steps_ >= flush_rows_ || now_ns() - last_flush_ns_ >= kMaxFlushDelayNs) {
    flush();
  } else if (background_ && filling_steps_ >= kHandOverSteps) {
    hand_over(false);
  }
}

void RunTables::truth(std::int64_t step, double t, const model::GyroAngles& x) {
  alpha_.add(t, x.alpha);
  row(kTruth, step, t, {x.alpha, x.beta, x.gamma, x.delta});
}

void RunTables::measurement(std::int64_t step, double t, const model::Measurement& m) {
  row(kMeasurements, step, t, {m.beta, m.gamma, m.psi_plus_alpha});
}

void RunTables::torques(std::int64_t step, double t, const model::Torques& m) {
  row(kTorques, step, t, {m.m_zeta, m.m_xstar, m.m_z, m.m_y1});
}

void RunTables::vehicle(std::int64_t step, double t, const model::VehicleState& v) {
  certificate_tracker_.add(t, v);
  row(kVehicle, step, t, {v.lat, v.lon, v.vn, v.ve, v.course, v.speed});
}

void RunTables::flush() {
  // Only whole steps (the logger's idle hook runs between steps) and nothing after a failure.
  if (failed_ || closed_ || rows_in_step_ != 0 || pending_steps_ == 0) return;
  collect(false);  // the flushes written meanwhile: committed, or the first error thrown
  filling_.last_step = written_step_;
  filling_.alpha = alpha_.stats();
  filling_.certificate = certificate_tracker_.certificate();
  pending_steps_ = 0;
  last_flush_ns_ = now_ns();
  if (!background_) {
    write(filling_);
    commit(filling_);
    filling_steps_ = 0;
    return;
  }
  hand_over(true);
}

void RunTables::hand_over(bool flush) {
  collect(true, kMaxQueued - 1);  // room in the queue
  filling_.flush = flush;
  filling_.last = closing_;
  Batch next;  // the emptied vectors of a batch written before, when there is one
  if (spare_.empty()) {
    reserve(next);
  } else {
    next = std::move(spare_.back());
    spare_.pop_back();
  }
  {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    queue_.push_back(std::move(filling_));
  }
  writer_wake_.notify_one();
  filling_ = std::move(next);
  filling_steps_ = 0;
}

void RunTables::write(Batch& batch) noexcept {
  try {
    for (std::size_t i = 0; i < kTableCount; ++i) {
      const Rows& rows = batch.rows[i];
      const std::size_t columns = columns_[i];
      for (std::size_t r = 0; r < rows.steps.size(); ++r) {
        const double* v = rows.values.data() + r * columns;
        if (csv_[i]) csv_[i]->write_row(rows.steps[r], v[0], v + 1, columns - 1);
        if (h5_) h5_->append(i, rows.steps[r], v[0], v + 1, columns - 1);
      }
    }
    if (!batch.flush) {  // formatted and buffered only: the flush that follows writes them
      clear(batch);
      return;
    }
    std::size_t flushed = 0;
    try {
      for (; flushed < csv_.size(); ++flushed) {
        if (csv_[flushed]) csv_[flushed]->flush();
      }
    } catch (const WriteError& e) {
      throw WriteError(e.what() + fail(flushed));
    }
    batch.csv_written = csv_[0].has_value();
    if (batch.last) {  // close()'s fsyncs then wait for less (they start it too)
      for (auto& csv : csv_) {
        if (csv) csv->start_writeback();
      }
    }
    try {
      if (h5_) h5_->flush();
    } catch (const WriteError& e) {
      // The CSVs hold this flush's rows: they stay; run.h5 goes (RunH5::abandon).
      const std::string what = h5_->abandon();
      h5_.reset();
      throw WriteError(e.what() + what);
    }
    batch.csv_written = true;
  } catch (...) {
    batch.error = std::current_exception();
  }
  clear(batch);
}

// A flush's room at once: no vector grows (copies, page faults) while the steps run.
void RunTables::reserve(Batch& batch) const {
  const auto rows = static_cast<std::size_t>(background_ ? std::min(flush_rows_, kHandOverSteps) : flush_rows_);
  for (std::size_t i = 0; i < kTableCount; ++i) {
    batch.rows[i].steps.reserve(rows);
    batch.rows[i].values.reserve(rows * columns_[i]);
  }
}

void RunTables::clear(Batch& batch) {
  for (Rows& rows : batch.rows) {
    rows.steps.clear();
    rows.values.clear();
  }
}

void RunTables::collect(bool wait, std::size_t keep) {
  std::exception_ptr error;
  if (background_) {
    std::unique_lock<std::mutex> lock(writer_mutex_);
    if (wait) {
      writer_done_.wait(lock, [&] { return queue_.size() - written_ <= keep && (opened_ || keep > 0); });
    }
    std::swap(error, open_error_);
    for (; written_ > 0; --written_) {
      Batch batch = std::move(queue_.front());
      queue_.pop_front();
      commit(batch, error);
      spare_.push_back(std::move(batch));
    }
  }
  if (error) {
    failed_ = true;
    std::rethrow_exception(error);
  }
}

void RunTables::commit(Batch& batch, std::exception_ptr& error) {
  if (!error && batch.csv_written) {
    last_step_ = batch.last_step;
    alpha_on_disk_ = batch.alpha;
    certificate_ = batch.certificate;
  }
  batch.csv_written = false;
  if (!error) error = batch.error;
  batch.error = nullptr;
}

void RunTables::commit(Batch& batch) {
  std::exception_ptr error;
  commit(batch, error);
  if (error) {
    failed_ = true;
    std::rethrow_exception(error);
  }
}

// A CSV's write of this flush failed (the CSV `failed_csv`): the CSVs before it are brought
// back to the step they all held; the one that failed is there already (CsvWriter::flush),
// the others have not been written, nor has run.h5. Returns what went wrong doing so.
std::string RunTables::fail(std::size_t failed_csv) {
  std::string also;
  for (std::size_t i = 0; i < csv_.size(); ++i) {
    if (!csv_[i]) continue;
    try {
      if (i < failed_csv) {
        csv_[i]->undo_last_flush();
      } else {
        csv_[i]->discard_pending();
      }
    } catch (const WriteError& e) {
      also += std::string("; the tables could not be brought back to one step: ") + e.what();
    }
  }
  if (h5_) h5_->discard_pending();
  return also;
}

void RunTables::close(std::string& status, std::string& error) {
  if (closed_) return;
  const bool completed = status == "completed";
  try {
    collect(true);
    if (!failed_) {
      if (rows_in_step_ != 0) {
        if (completed) throw std::logic_error("RunTables: a completed run closed in the middle of a step");
        // Not expected (every caller writes a step's rows at once): the partial step's rows
        // go, the whole steps before it stay.
        for (std::size_t i = 0; i < kTableCount; ++i) {
          Rows& rows = filling_.rows[i];
          while (!rows.steps.empty() && rows.steps.back() > written_step_) {
            rows.steps.pop_back();
            rows.values.resize(rows.values.size() - columns_[i]);
          }
        }
        rows_in_step_ = 0;
      }
      closing_ = true;
      flush();  // a run that failed otherwise keeps every step it computed
      collect(true);
      if (background_ && h5_) {  // run.h5's SWMR session ends on the writer while the CSVs are fsynced
        {
          std::lock_guard<std::mutex> lock(writer_mutex_);
          writer_ending_h5_ = true;
        }
        writer_wake_.notify_one();
      }
      // The write-back starts here, for the four tables at once (20% faster than fsync after
      // fsync), not after each flush (the fsyncs would find little left: 3 ms instead of 6-15):
      // ext4 drops the delayed-allocation pages whose write-back a file system error
      // interrupts, and a table would then end in zeros (disk.readonly_sim).
      for (auto& csv : csv_) {
        if (csv) csv->start_writeback();
      }
      for (auto& csv : csv_) {
        if (!csv) continue;
        try {
          csv->close();  // only fsync can fail here (a write-back error): nothing to roll back
        } catch (const WriteError&) {
          failed_ = true;
          throw;
        }
      }
    }
  } catch (const WriteError& e) {
    if (completed) {
      status = "failed";
      error = e.what();
    } else {
      error += std::string("; then: ") + e.what();
    }
  }
  if (background_) {  // the SWMR session's end, and what a failure left queued
    std::unique_lock<std::mutex> lock(writer_mutex_);
    writer_done_.wait(lock, [this] { return opened_ && written_ == queue_.size() && !writer_ending_h5_; });
  }
  closed_ = true;
  for (auto& csv : csv_) {
    try {
      if (csv) csv->close();  // after a failure: releases the file (the error is said already)
    } catch (const WriteError&) {
    }
  }
  if (h5_) {
    try {
      if (h5_end_error_) std::rethrow_exception(h5_end_error_);
      h5_->close(status, error);
    } catch (const WriteError& e) {
      if (status == "completed") {
        status = "failed";
        error = e.what();
      } else {
        error += std::string("; then: ") + e.what();
      }
    }
  }
}

}  // namespace gyrocosim::output

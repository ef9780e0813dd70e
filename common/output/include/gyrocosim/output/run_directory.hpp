#pragma once
// The run directory contract: truth.csv, measurements.csv, torques.csv, vehicle.csv,
// run.h5, summary.json and plots. Other tools and the tests read it.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/types.hpp"
#include "gyrocosim/output/csv_writer.hpp"
#include "gyrocosim/output/run_h5.hpp"
#include "gyrocosim/stability/certificate.hpp"

namespace gyrocosim::output {

// The four tables of a run, into the CSV files and run.h5 as scenario.output says.
// run.h5 never holds a row before the CSV does: each of its flushes first flushes the CSVs.
class RunTables {
 public:
  RunTables(const std::string& dir, const config::Scenario& scenario);
  ~RunTables();
  void truth(std::int64_t step, double t, const model::GyroAngles& x);
  void measurement(std::int64_t step, double t, const model::Measurement& m);
  void torques(std::int64_t step, double t, const model::Torques& m);
  void vehicle(std::int64_t step, double t, const model::VehicleState& v);
  void flush();
  // status and error (completed | interrupted | failed, as summary.json) go into run.h5.
  void close(const std::string& status = "completed", const std::string& error = {});

 private:
  void row(std::size_t table, std::int64_t step, double t, std::initializer_list<double> values);
  std::array<std::optional<CsvWriter>, 4> csv_;  // in the order of run_tables.cpp's kTables
  std::unique_ptr<RunH5> h5_;
};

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

  // The rows written to each table: steps 0..last_step.
  std::int64_t rows() const { return last_step + 1; }
  // The simulated time reached: t of the last step on disk (0 before any).
  double simulated_s(std::int64_t dt_ns) const;
};

// summary.json's text (dt_ns and the rest of the configuration from `scenario`).
std::string summary_json(const config::Scenario& scenario, const RunSummary& summary);
void write_summary(const std::string& dir, const config::Scenario& scenario, const RunSummary& summary);

// PNG plots of alpha..delta and the torques against time, with gnuplot; the intervals where
// the run left the region of the conditions (2.19) (certificate.outside) shaded on each
// panel, when there are any. Returns false (and says why on stderr) when gnuplot is missing
// or fails: plots never fail a run.
bool make_plots(const std::string& dir, const stability::Certificate& certificate);

std::string program_version();

}  // namespace gyrocosim::output

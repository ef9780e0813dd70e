// The run directory: rows read back exactly, headers as the contract says, alpha figures.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gyrocosim/config/json.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/output/csv_writer.hpp"
#include "gyrocosim/output/run_directory.hpp"

namespace fs = std::filesystem;

namespace {
std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir() {
  char tmpl[] = "/tmp/gyrocosim-output-test-XXXXXX";
  const char* d = mkdtemp(tmpl);
  EXPECT_NE(d, nullptr);
  return d;
}
}  // namespace

TEST(Csv, NumbersReadBackExactly) {
  const double values[] = {M_PI, -1.0 / 3.0, 1e-300, 6.02214076e23};
  const std::string row = gyrocosim::output::format_row(42, 0.1 * 3, values, 4);
  std::stringstream in(row);
  std::string cell;
  std::getline(in, cell, ',');
  EXPECT_EQ(cell, "42");
  std::getline(in, cell, ',');
  EXPECT_EQ(std::strtod(cell.c_str(), nullptr), 0.1 * 3);
  for (double v : values) {
    std::getline(in, cell, ',');
    EXPECT_EQ(std::strtod(cell.c_str(), nullptr), v) << cell;
  }
  EXPECT_EQ(row.back(), '\n');
}

TEST(Csv, TablesHaveTheContractHeadersAndOneRowPerStep) {
  const fs::path dir = temp_dir();
  {
    gyrocosim::output::RunTables t(dir.string(), gyrocosim::config::Scenario{});
    for (int k = 0; k < 3; ++k) {
      t.truth(k, 0.1 * k, {1, 2, 3, 4});
      t.measurement(k, 0.1 * k, {5, 6, 7});
      t.torques(k, 0.1 * k, {8, 9, 10, 11});
      t.vehicle(k, 0.1 * k, {1, 2, 3, 4, 5, 6});
    }
    t.close();
  }
  EXPECT_EQ(read_all(dir / "truth.csv").substr(0, 28), "step,t,alpha,beta,gamma,delt");
  EXPECT_EQ(read_all(dir / "measurements.csv"),
            "step,t,beta,gamma,psi_plus_alpha\n0,0,5,6,7\n1,0.1,5,6,7\n2,0.2,5,6,7\n");
  EXPECT_EQ(read_all(dir / "torques.csv").substr(0, 33), "step,t,m_zeta,m_xstar,m_z,m_y1\n0,");
  EXPECT_EQ(read_all(dir / "vehicle.csv").substr(0, 38), "step,t,lat,lon,vn,ve,course,speed\n0,0,");
  fs::remove_all(dir);
}

TEST(Csv, FlushedRowsAreOnDiskBeforeClose) {
  const fs::path dir = temp_dir();
  gyrocosim::output::CsvWriter w((dir / "x.csv").string(), {"step", "t", "a"});
  EXPECT_EQ(read_all(dir / "x.csv"), "step,t,a\n");  // the header at once
  w.write_row(0, 0.0, {1.0});
  w.write_row(1, 0.5, {2.0});
  EXPECT_EQ(read_all(dir / "x.csv"), "step,t,a\n");  // buffered
  w.flush();
  EXPECT_EQ(read_all(dir / "x.csv"), "step,t,a\n0,0,1\n1,0.5,2\n");
  w.write_row(2, 1.0, {3.0});
  w.flush();
  w.undo_last_flush();  // back to the size before the last flush
  EXPECT_EQ(read_all(dir / "x.csv"), "step,t,a\n0,0,1\n1,0.5,2\n");
  w.close();
  fs::remove_all(dir);
}

// A write that fails part-way (here: RLIMIT_FSIZE, a short write then EFBIG, as ENOSPC does
// on a full disk) leaves every table at the same last complete row, and says which file.
// background: gyro-sim's writer thread (the error comes from a later flush or from close);
// flush_rows above 256: the rows go to it in parts before each flush (RunTables' hand-over).
void fill_until_the_limit(bool background, std::int64_t flush_rows = 7, rlim_t file_limit = 10000) {
  const fs::path dir = temp_dir();
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  std::string error;
  std::int64_t last_step = -2;
  {
    gyrocosim::config::Scenario csv_only;
    csv_only.output.hdf5 = false;  // run.h5 has tests of its own (tests/disk)
    gyrocosim::output::RunTables tables(dir.string(), csv_only, flush_rows, background);
    rlimit limit = old_limit;
    limit.rlim_cur = file_limit;  // vehicle.csv's rows are the longest: it reaches the limit first
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
    try {
      for (int k = 0; k < 1000; ++k) {
        const double t = 0.1 * k;
        tables.truth(k, t, {1.0 / 3, 2.0 / 3, M_PI, M_E});
        tables.measurement(k, t, {1.0 / 7, 2.0 / 7, 3.0 / 7});
        tables.torques(k, t, {1e-5 / 3, 2e-5 / 3, 4e-5 / 3, 5e-5 / 3});
        tables.vehicle(k, t, {1.0 / 9, 2.0 / 9, 250.0 / 3, 100.0 / 7, M_PI / 3, 600.0 / 7});
      }
    } catch (const gyrocosim::output::WriteError& e) {
      error = e.what();
    }
    std::string status = error.empty() ? "completed" : "failed", why = error;
    tables.close(status, why);  // under the limit too: the writer thread may not have written yet
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old_limit), 0);
    EXPECT_EQ(status, "failed");
    if (error.empty()) error = why;  // the writer thread's last flush failed: close() says so
    last_step = tables.last_step();
  }
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("vehicle.csv: write failed: File too large"), std::string::npos) << error;
  EXPECT_GT(last_step, 0);
  EXPECT_EQ((last_step + 1) % flush_rows, 0) << "the step of the last flush";
  for (const char* table : {"truth", "measurements", "torques", "vehicle"}) {
    const std::string text = read_all(dir / (std::string(table) + ".csv"));
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n') << table;
    const std::size_t last_row = text.rfind('\n', text.size() - 2) + 1;
    EXPECT_EQ(std::stoll(text.substr(last_row)), last_step) << table;
    EXPECT_LE(text.size(), file_limit);
  }
  fs::remove_all(dir);
}

TEST(Csv, AFailedWriteLeavesEveryTableAtTheSameCompleteStep) { fill_until_the_limit(false); }
TEST(Csv, AFailedBackgroundWriteLeavesEveryTableAtTheSameCompleteStep) { fill_until_the_limit(true); }
TEST(Csv, AFailedBackgroundWriteOfRowsHandedOverInPartsLeavesEveryTableAtTheSameCompleteStep) {
  fill_until_the_limit(true, 300, 100000);  // two flushes of 300 rows fit, the third does not
}

// summary.json's space is reserved when the run starts: written in place at the end,
// renamed over summary.json, nothing else left.
TEST(Summary, WrittenIntoTheSpaceReservedAtTheStart) {
  const fs::path dir = temp_dir();
  const gyrocosim::config::Scenario scenario{};
  gyrocosim::output::SummaryFile file(dir.string(), scenario);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const auto reserved = fs::file_size(dir / "summary.json.tmp");
  gyrocosim::output::RunSummary s;
  s.status = "failed";
  s.error = "x.csv: write failed: No space left on device";
  const std::string text = gyrocosim::output::summary_json(scenario, s);
  EXPECT_GT(reserved, text.size());
  file.write(scenario, s);
  EXPECT_EQ(read_all(dir / "summary.json"), text);
  EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
  fs::remove_all(dir);
}

TEST(AlphaStats, DecayFigures) {
  gyrocosim::output::AlphaTracker tr;
  const double a0 = 1e-2;
  // alpha = a0 exp(-t/10) cos(t): crosses 1/e first near t = 1.2, settles below 1% after ~46 s.
  double last_above = 0;
  double first_1e = -1;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.1 * k;
    const double a = a0 * std::exp(-t / 10) * std::cos(t);
    if (first_1e < 0 && std::fabs(a) <= a0 / std::exp(1.0)) first_1e = t;
    if (std::fabs(a) >= 0.01 * a0) last_above = t;
    tr.add(t, a);
  }
  const auto s = tr.stats();
  EXPECT_NEAR(s.max_abs_alpha_deg, a0 * 180 / M_PI, 1e-15);
  ASSERT_TRUE(s.t_1e_s.has_value());
  EXPECT_DOUBLE_EQ(*s.t_1e_s, first_1e);
  EXPECT_LT(*s.t_1e_s, 1.3);
  ASSERT_TRUE(s.t_1pct_settle_s.has_value());
  EXPECT_NEAR(*s.t_1pct_settle_s, last_above + 0.1, 1e-9);
  EXPECT_GT(*s.t_1pct_settle_s, 40.0);
}

TEST(AlphaStats, NullWhereTheyDoNotApply) {
  gyrocosim::output::AlphaTracker zero;
  zero.add(0, 0);
  zero.add(1, 1e-9);
  EXPECT_FALSE(zero.stats().t_1e_s.has_value());
  EXPECT_FALSE(zero.stats().t_1pct_settle_s.has_value());
  gyrocosim::output::AlphaTracker growing;
  growing.add(0, 1e-3);
  growing.add(1, 2e-3);
  EXPECT_FALSE(growing.stats().t_1e_s.has_value());
  EXPECT_FALSE(growing.stats().t_1pct_settle_s.has_value());
}

// summary.json's rows and simulated time come from the last step on disk, whoever writes
// it (gyro-sim, or the logger after a failure): not from the run's length.
TEST(Summary, RowsAndTimeReachedAreWhatIsOnDisk) {
  const auto scenario = gyrocosim::config::parse_scenario(
      "name: summary\n"
      "gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,\n"
      "             initial: {alpha_deg: 1.0, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}\n"
      "correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}\n"
      "vehicle: {start: {lat_deg: 60, lon_deg: 0}, legs: [{duration: 60, speed: 250, course_deg: 10}]}\n"
      "cosim: {dt: 0.1, duration: 60}\n",
      "summary.yaml");
  gyrocosim::output::RunSummary s;
  s.steps = scenario.cosim.steps;
  s.wall_s = 2.0;
  auto has = [&](const std::string& field) {
    const std::string json = gyrocosim::output::summary_json(scenario, s);
    return json.find("\n  " + field + ",") != std::string::npos;
  };
  s.status = "failed";
  s.last_step = 41;
  EXPECT_EQ(s.rows(), 42);
  EXPECT_TRUE(has("\"steps\": 600"));
  EXPECT_TRUE(has("\"rows\": 42"));
  EXPECT_TRUE(has("\"last_step\": 41"));
  using gyrocosim::config::json_number;
  EXPECT_TRUE(has("\"simulated_s\": " + json_number(4.1)));
  EXPECT_TRUE(has("\"real_time_factor\": " + json_number(4.1 / 2.0)));
  s.last_step = -1;  // failed before any row
  EXPECT_TRUE(has("\"rows\": 0"));
  EXPECT_TRUE(has("\"simulated_s\": 0"));
  s.status = "completed";
  s.last_step = 600;
  EXPECT_TRUE(has("\"rows\": 601"));
  EXPECT_TRUE(has("\"simulated_s\": 60"));
}

// gyro-monitor --run DIR: a finished run directory (README, "The run directory") on the same
// page as a live run: its tables decimated as a live run's records are, its summary.json
// passed to the page as text (the page parses it and says so when it cannot).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "monitor.hpp"

namespace gyrocosim::monitor {

namespace {

constexpr std::size_t kMaxSummaryBytes = 1 << 20;

// One table: its rows of numbers, the header checked against the contract.
struct Table {
  std::string path;
  std::vector<std::vector<double>> rows;
};

Table read_table(const std::string& dir, const std::string& name, const std::string& header) {
  Table t{dir + "/" + name, {}};
  std::ifstream in(t.path);
  if (!in) throw std::runtime_error(t.path + ": cannot open (" + std::strerror(errno) + ")");
  std::string line;
  if (!std::getline(in, line) || line != header) {
    throw std::runtime_error(t.path + ": line 1: expected the header '" + header + "'");
  }
  std::size_t columns = 1;
  for (char c : header) columns += c == ',';
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<double> row;
    const char* p = line.c_str();
    for (;;) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p || errno == ERANGE || !std::isfinite(v) || (*end != ',' && *end != '\0')) {
        throw std::runtime_error(t.path + ": line " + std::to_string(number) + ", field " +
                                 std::to_string(row.size() + 1) + ": not a finite number");
      }
      row.push_back(v);
      if (*end == '\0') break;
      p = end + 1;
    }
    if (row.size() != columns || row[0] != static_cast<double>(t.rows.size())) {
      throw std::runtime_error(t.path + ": line " + std::to_string(number) + ": expected " + std::to_string(columns) +
                               " fields starting with step " + std::to_string(t.rows.size()));
    }
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) throw std::runtime_error(t.path + ": no rows");
  return t;
}

}  // namespace

void Monitor::load_run_directory(const std::string& dir) {
  const Table truth = read_table(dir, "truth.csv", "step,t,alpha,beta,gamma,delta");
  const Table torques = read_table(dir, "torques.csv", "step,t,m_zeta,m_xstar,m_z,m_y1");
  const Table vehicle = read_table(dir, "vehicle.csv", "step,t,lat,lon,vn,ve,course,speed");
  for (const Table* t : {&torques, &vehicle}) {
    if (t->rows.size() != truth.rows.size()) {
      throw std::runtime_error(t->path + ": " + std::to_string(t->rows.size()) + " rows, truth.csv has " +
                               std::to_string(truth.rows.size()));
    }
  }
  std::string summary;
  std::ifstream in(dir + "/summary.json", std::ios::binary);
  if (in) {  // a killed logger leaves none: the tables are shown without it
    std::ostringstream text;
    text << in.rdbuf();
    summary = text.str();
    if (summary.size() > kMaxSummaryBytes) throw std::runtime_error(dir + "/summary.json: over 1 MB");
  }

  std::lock_guard<std::mutex> lock(mutex_);
  Run& run = runs_[0];
  run.recorded = true;
  run.summary = summary;
  run.steps = static_cast<std::int64_t>(truth.rows.size()) - 1;
  run.dt_ns = run.steps > 0 ? std::llround(truth.rows[1][1] * 1e9) : 0;
  run.stride = std::max<std::int64_t>(1, (run.steps + static_cast<std::int64_t>(kMaxPoints)) /
                                              static_cast<std::int64_t>(kMaxPoints));
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    const auto& a = truth.rows[i];
    const auto& m = torques.rows[i];
    const auto& v = vehicle.rows[i];
    msg::Record r;
    r.truth_alpha(a[2]);
    r.truth_beta(a[3]);
    r.truth_gamma(a[4]);
    r.truth_delta(a[5]);
    r.torque_m_zeta(m[2]);
    r.torque_m_xstar(m[3]);
    r.torque_m_z(m[4]);
    r.torque_m_y1(m[5]);
    r.vehicle_lat(v[2]);
    r.vehicle_lon(v[3]);
    r.vehicle_vn(v[4]);
    r.vehicle_ve(v[5]);
    r.vehicle_course(v[6]);
    r.vehicle_speed(v[7]);
    add_step(run, static_cast<std::int64_t>(i), r);
  }
}

}  // namespace gyrocosim::monitor

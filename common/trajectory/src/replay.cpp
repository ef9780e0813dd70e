#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace gyrocosim::trajectory {

namespace {
constexpr const char* kHeader = "step,t,lat,lon,vn,ve,course,speed";
}

std::vector<model::VehicleState> read_vehicle_csv(const std::string& path, std::int64_t dt_ns, std::int64_t steps) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path + ": vehicle.replay: cannot open the recording");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    throw config::ConfigError(path + ":1: vehicle.replay: the header must be '" + std::string(kHeader) + "'");
  }
  std::vector<model::VehicleState> rows;
  rows.reserve(static_cast<std::size_t>(steps + 1));
  long line_no = 1;
  while (static_cast<std::int64_t>(rows.size()) <= steps && std::getline(in, line)) {
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no) + ": vehicle.replay: ";
    double cells[8];
    const char* p = line.c_str();
    for (int c = 0; c < 8; ++c) {
      char* end = nullptr;
      errno = 0;
      cells[c] = std::strtod(p, &end);
      if (end == p || errno == ERANGE || !std::isfinite(cells[c])) {
        throw config::ConfigError(where + "column " + std::to_string(c + 1) + " is not a finite number");
      }
      p = end;
      if (c < 7) {
        if (*p != ',') throw config::ConfigError(where + "expected 8 comma-separated columns");
        ++p;
      }
    }
    if (*p != '\0') throw config::ConfigError(where + "expected 8 comma-separated columns");
    const auto k = static_cast<std::int64_t>(rows.size());
    if (cells[0] != static_cast<double>(k)) {
      throw config::ConfigError(where + "step " + std::to_string(static_cast<long long>(cells[0])) +
                                " where step " + std::to_string(k) + " was expected");
    }
    if (cells[1] != model::step_time_s(k, dt_ns)) {
      throw config::ConfigError(where + "t does not match cosim.dt (the recording was made with another dt)");
    }
    if (!(std::fabs(cells[2]) < 1.5707963267948966)) throw config::ConfigError(where + "|lat| must be < 90 deg");
    if (cells[7] < 0.0) throw config::ConfigError(where + "speed must be >= 0");
    rows.push_back({cells[2], cells[3], cells[4], cells[5], cells[6], cells[7]});
  }
  if (static_cast<std::int64_t>(rows.size()) <= steps) {
    throw config::ConfigError(path + ": vehicle.replay: the recording has " + std::to_string(rows.size()) +
                              " steps but the run needs " + std::to_string(steps + 1) + " (steps 0.." +
                              std::to_string(steps) + ")");
  }
  return rows;
}

}  // namespace gyrocosim::trajectory

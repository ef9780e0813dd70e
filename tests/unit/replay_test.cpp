// Trajectory replay: playing back a recorded vehicle.csv reproduces the recorded run bit
// for bit; a damaged recording is refused with the file, line and reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/sim/local_run.hpp"
#include "gyrocosim/trajectory/trajectory.hpp"

namespace fs = std::filesystem;
using namespace gyrocosim;

namespace {
const char* kCommon =
    "gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,\n"
    "             initial: {alpha_deg: 1.0}}\n"
    "correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}\n"
    "cosim: {dt: 0.1, duration: 120}\n";

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("gyrocosim-replay-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};
}  // namespace

TEST(Replay, ReproducesTheRecordedRunBitForBit) {
  TempDir tmp;
  const std::string recorded = std::string("name: rec\n") + kCommon +
                               "vehicle: {start: {lat_deg: 40, lon_deg: 5}, legs: [{duration: 60, speed: 300, "
                               "course_deg: 20}, {duration: 60, speed: 550, course_deg: 250}]}\n";
  sim::run_local(config::parse_scenario(recorded, "rec.yaml"), (tmp.path / "rec").string());
  const std::string replay = std::string("name: rep\n") + kCommon + "vehicle: {replay: " +
                             (tmp.path / "rec" / "vehicle.csv").string() + "}\n";
  sim::run_local(config::parse_scenario(replay, "rep.yaml"), (tmp.path / "rep").string());
  for (const char* f : {"truth.csv", "measurements.csv", "torques.csv", "vehicle.csv"}) {
    const std::string a = read_all(tmp.path / "rec" / f), b = read_all(tmp.path / "rep" / f);
    EXPECT_GT(a.size(), 1000u) << f;
    EXPECT_TRUE(a == b) << f << " differs after replay";
  }
}

TEST(Replay, RelativePathIsRelativeToTheScenarioFile) {
  const auto s = config::parse_scenario(std::string("name: r\n") + kCommon + "vehicle: {replay: rec/vehicle.csv}\n",
                                        "/data/runs/rep.yaml");
  EXPECT_EQ(s.vehicle.replay_path, "/data/runs/rec/vehicle.csv");
}

TEST(Replay, DamagedRecordingsAreRefused) {
  TempDir tmp;
  const auto write = [&](const std::string& body) {
    std::ofstream(tmp.path / "v.csv") << body;
    return (tmp.path / "v.csv").string();
  };
  const auto expect = [&](const std::string& body, std::int64_t steps, const std::string& fragment) {
    const std::string path = write(body);
    try {
      trajectory::read_vehicle_csv(path, 100000000, steps);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  const std::string header = "step,t,lat,lon,vn,ve,course,speed\n";
  expect("step,t,lat\n", 1, "header");
  expect(header + "0,0,0.5,0,1,0,0,1\n", 1, "needs 2");
  expect(header + "0,0,0.5,0,1,0,0,1\n2,0.20000000000000001,0.5,0,1,0,0,1\n", 1, "step 2 where step 1");
  expect(header + "0,0,0.5,0,1,0,0,1\n1,0.2,0.5,0,1,0,0,1\n", 1, "another dt");
  expect(header + "0,0,nan,0,1,0,0,1\n", 0, "column 3");
  expect(header + "0,0,0.5,0,1,0,0\n", 0, "8 comma-separated");
  expect(header + "0,0,1.6,0,1,0,0,1\n", 0, "|lat|");
}

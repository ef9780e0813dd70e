// gyro-monitor's logic without DDS or HTTP: its command line, the checks of what it reads
// from the wire, the frames the page gets (first everything, then what is new), the
// decimation, and a run directory read back.
#include "monitor.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace gyrocosim::monitor {
namespace {

constexpr std::uint64_t kRun = 0x1234;
constexpr std::int64_t kSteps = 10000;
constexpr std::int64_t kDt = 100000000;  // 0.1 s

Options parse(std::vector<std::string> args) {
  std::vector<char*> argv = {const_cast<char*>("gyro-monitor")};
  for (auto& a : args) argv.push_back(a.data());
  return parse_options(static_cast<int>(argv.size()), argv.data());
}

federation::WriterId writer(std::uint8_t participant) {
  federation::WriterId id;
  id.bytes.fill(participant);
  return id;
}

federation::WireStatus status(federation::Role role, federation::State state, std::int64_t step,
                              const std::string& instance, std::uint64_t run = kRun) {
  federation::WireStatus s;
  s.protocol_version = 4;
  s.run_id = run;
  s.role = static_cast<std::int64_t>(role);
  s.state = static_cast<std::int64_t>(state);
  s.step = step;
  s.steps = kSteps;
  s.instance = instance;
  return s;
}

msg::RecordBatch batch(std::int64_t first, std::size_t n) {
  msg::RecordBatch b;
  b.run_id(kRun);
  b.step(first);
  b.t_ns(first * kDt);
  for (std::size_t i = 0; i < n; ++i) {
    msg::Record r;
    r.truth_alpha(static_cast<double>(first + static_cast<std::int64_t>(i)) * 1e-6);
    r.vehicle_speed(250);
    b.records().push_back(r);
  }
  return b;
}

void four_members(Monitor& m, double now) {
  using federation::Role;
  using federation::State;
  m.on_status(status(Role::trajectory, State::running, 5, "gyro-trajectory@hostA:11"), writer(1), now);
  m.on_status(status(Role::plant, State::running, 5, "gyro-plant@hostB:12"), writer(2), now);
  m.on_status(status(Role::correction, State::running, 5, "gyro-correction@hostC:13"), writer(3), now);
  m.on_status(status(Role::logger, State::running, 5, "gyro-logger@hostD:14"), writer(4), now);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(MonitorOptions, DefaultsAndErrors) {
  const Options o = parse({});
  EXPECT_EQ(o.host, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  EXPECT_FALSE(listens_on_all_interfaces(o.host));
  const Options all = parse({"--listen", "0.0.0.0:9000", "--domain", "7", "--run-id", "0x10"});
  EXPECT_TRUE(listens_on_all_interfaces(all.host));
  EXPECT_EQ(all.port, 9000);
  EXPECT_EQ(*all.run_id, 16u);
  EXPECT_THROW(parse({"--listen", "8080"}), std::invalid_argument);
  EXPECT_THROW(parse({"--listen", "x:70000"}), std::invalid_argument);
  EXPECT_THROW(parse({"--domain", "233"}), std::invalid_argument);
  EXPECT_THROW(parse({"--bogus"}), std::invalid_argument);
  EXPECT_THROW(parse({"--run", "d", "--domain", "3"}), std::invalid_argument);
}

TEST(Monitor, MembersProgressAndIncrementalFrames) {
  Options o;
  o.run_id = kRun;
  Monitor m(o, nullptr, 0);
  four_members(m, 0.0);
  m.on_records(batch(0, 32), writer(2), 0.1);
  m.on_records(batch(32, 32), writer(2), 0.2);
  Cursor page;
  const std::string first = m.frame(page, nullptr, 0.3);
  EXPECT_NE(first.find("\"reset\":true"), std::string::npos);
  EXPECT_NE(first.find("\"step\":63"), std::string::npos) << first;
  EXPECT_NE(first.find("\"program\":\"gyro-plant\",\"host\":\"hostB\",\"pid\":\"12\""), std::string::npos);
  EXPECT_NE(first.find("\"lag\":58"), std::string::npos);  // records at 63, the members said 5
  EXPECT_NE(first.find("no scenario file given"), std::string::npos);
  EXPECT_EQ(count(first, "\"kind\":\"member\""), 4u);
  // Steps of 10,000: one point every 6 steps (at most kMaxPoints). Of the first batch only
  // step 0 is taken (dt is known only from a batch after step 0), so: 0, 36, 42, ..., 60.
  const std::size_t points_first = count(first, "],[") + 1;
  EXPECT_EQ(points_first, 6u) << first;
  EXPECT_NE(first.find("\"stride\":6"), std::string::npos);
  m.on_records(batch(64, 32), writer(2), 0.4);
  const std::string next = m.frame(page, nullptr, 0.5);
  EXPECT_NE(next.find("\"reset\":false"), std::string::npos);
  EXPECT_NE(next.find("\"events\":[]"), std::string::npos);  // nothing new happened
  EXPECT_EQ(count(next.substr(next.find("\"points\"")), "],[") + 1, 5u);  // 66 .. 90
}

TEST(Monitor, BadSamplesIgnoredAndEscaped) {
  Options o;
  Monitor m(o, nullptr, 0);
  four_members(m, 0.0);
  msg::RecordBatch bad = batch(10, 2);
  bad.records()[1].truth_beta(std::nan(""));
  m.on_records(bad, writer(2), 0.1);
  msg::RecordBatch past = batch(kSteps, 2);  // beyond the run's last step
  m.on_records(past, writer(2), 0.1);
  EXPECT_EQ(m.bad_samples(), 2u);
  auto s = status(federation::Role::plant, federation::State::failed, 7, "gyro-plant@hostB:12");
  s.message = "boom \x1b[31m<script>";
  m.on_status(s, writer(2), 0.2);
  Cursor page;
  const std::string f = m.frame(page, nullptr, 0.3);
  EXPECT_EQ(f.find('\x1b'), std::string::npos);
  EXPECT_NE(f.find("boom \\\\x1b[31m<script>"), std::string::npos) << f;
  EXPECT_NE(f.find("\"status\":\"failed\""), std::string::npos);
  EXPECT_NE(f.find("\"kind\":\"failure\""), std::string::npos);
  EXPECT_NE(f.find("\"step\":-1"), std::string::npos);  // no good record was taken
}

TEST(Monitor, SilentMemberAndEnd) {
  Options o;
  Monitor m(o, nullptr, 0);
  four_members(m, 0.0);
  m.tick(4.0);
  Cursor page;
  std::string f = m.frame(page, nullptr, 4.0);
  EXPECT_EQ(count(f, "\"kind\":\"lost\""), 4u);
  EXPECT_NE(f.find("\"silent\":true"), std::string::npos);
  m.on_status(status(federation::Role::logger, federation::State::finished, kSteps, "gyro-logger@hostD:14"),
              writer(4), 5.0);
  f = m.frame(page, nullptr, 5.0);
  EXPECT_NE(f.find("\"status\":\"completed\""), std::string::npos);
  EXPECT_NE(f.find("\"kind\":\"end\""), std::string::npos);
}

TEST(Monitor, EveryRunOnTheDomainThePagePicksOne) {
  Options o;  // no --run-id
  Monitor m(o, nullptr, 0);
  m.on_status(status(federation::Role::plant, federation::State::running, 3, "gyro-plant@a:1", 0x1), writer(1), 0);
  Cursor one;
  EXPECT_NE(m.frame(one, nullptr, 0).find("\"run\":{\"id\":\"0x0000000000000001\""), std::string::npos);
  m.on_status(status(federation::Role::plant, federation::State::running, 3, "gyro-plant@b:2", 0x2), writer(2), 0);
  Cursor none;
  const std::string list = m.frame(none, nullptr, 0);
  EXPECT_NE(list.find("\"run\":null"), std::string::npos) << list;  // two runs: the page lists them
  EXPECT_EQ(count(list, "\"members\":1"), 2u);
  const std::uint64_t second = 0x2;
  Cursor picked;
  EXPECT_NE(m.frame(picked, &second, 0).find("\"run\":{\"id\":\"0x0000000000000002\""), std::string::npos);
}

TEST(Monitor, RunDirectory) {
  const auto dir = std::filesystem::temp_directory_path() / ("monitor_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) { std::ofstream(dir / name) << text; };
  write("truth.csv", "step,t,alpha,beta,gamma,delta\n0,0,0.01,0,0,0\n1,0.1,0.02,0,0,0\n");
  write("torques.csv", "step,t,m_zeta,m_xstar,m_z,m_y1\n0,0,1,2,3,4\n1,0.1,1,2,3,4\n");
  write("vehicle.csv", "step,t,lat,lon,vn,ve,course,speed\n0,0,1,0,1,0,0,1\n1,0.1,1,0,1,0,0,1\n");
  write("summary.json", "{\"status\": \"completed\"}");
  Options o;
  o.run_dir = dir.string();
  Monitor m(o, nullptr, 0);
  m.load_run_directory(dir.string());
  Cursor page;
  const std::string f = m.frame(page, nullptr, 0);
  EXPECT_NE(f.find("\"mode\":\"recorded\""), std::string::npos);
  EXPECT_NE(f.find("\"summary\":\"{\\\"status\\\": \\\"completed\\\"}\""), std::string::npos) << f;
  EXPECT_NE(f.find("\"steps\":1"), std::string::npos);
  write("torques.csv", "step,t,m_zeta,m_xstar,m_z,m_y1\n0,0,1,2,3,4\n2,0.1,nan,2,3,4\n");
  Monitor broken(o, nullptr, 0);
  try {
    broken.load_run_directory(dir.string());
    ADD_FAILURE() << "a bad torques.csv was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("torques.csv: line 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gyrocosim::monitor

// gyro-tap's logic without DDS: its command line, the checks of every value it reads
// from the wire (a bad sample is reported once per sender and ignored) and what it prints.
#include "tap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace gyrocosim::tap {
namespace {

constexpr std::uint64_t kRun = 0x1234;
constexpr std::int64_t kSteps = 1000;
constexpr std::int64_t kDt = 100000000;  // 0.1 s
constexpr double kRad = 3.14159265358979323846 / 180.0;

Options parse(std::vector<std::string> args) {
  std::vector<char*> argv = {const_cast<char*>("gyro-tap")};
  for (auto& a : args) argv.push_back(a.data());
  return parse_options(static_cast<int>(argv.size()), argv.data());
}

federation::WriterId writer(std::uint8_t participant, std::uint8_t entity = 3) {
  federation::WriterId id;
  id.bytes.fill(participant);
  id.bytes[15] = entity;
  return id;
}

msg::Status status(msg::Role role, msg::State state, std::int64_t step, const std::string& instance,
                   std::uint64_t run = kRun, std::int64_t steps = kSteps) {
  msg::Status s;
  s.protocol_version(4);
  s.run_id(run);
  s.role(role);
  s.state(state);
  s.step(step);
  s.steps(steps);
  s.instance(instance);
  return s;
}

// Records of steps first..first+n-1 whose truth_alpha is the step in degrees * 1e-3.
msg::RecordBatch batch(std::int64_t first, std::size_t n, std::uint64_t run = kRun) {
  msg::RecordBatch b;
  b.run_id(run);
  b.step(first);
  b.t_ns(first * kDt);
  for (std::size_t i = 0; i < n; ++i) {
    msg::Record r;
    const double k = static_cast<double>(first + static_cast<std::int64_t>(i));
    r.truth_alpha(k * 1e-3 * kRad);
    r.truth_beta(-k * kRad);
    r.truth_gamma(0.5 * kRad);
    r.truth_delta(0.25 * kRad);
    b.records().push_back(r);
  }
  return b;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool printable(const std::string& text) {
  for (unsigned char c : text) {
    if (c != '\n' && (c < 0x20 || c >= 0x7f)) return false;
  }
  return true;
}

struct TapTest : ::testing::Test {
  std::ostringstream out, err;
  Options options(bool csv = true, std::int64_t every = 0) {
    Options o;
    o.run_id = kRun;
    o.csv = csv;
    o.every = every;
    return o;
  }
  void members(Tap& tap, double now) {
    tap.on_status(status(msg::ROLE_TRAJECTORY, msg::STATE_RUNNING, 40, "gyro-trajectory@h:1"), writer(1), now);
    tap.on_status(status(msg::ROLE_PLANT, msg::STATE_RUNNING, 20, "gyro-plant@h:2"), writer(2), now);
    tap.on_status(status(msg::ROLE_CORRECTION, msg::STATE_RUNNING, 19, "gyro-correction@h:3"), writer(3), now);
    tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_RUNNING, 0, "gyro-logger@h:4"), writer(4), now);
  }
};

TEST(TapOptions, DefaultsAndEveryOption) {
  Options o = parse({});
  EXPECT_EQ(o.domain, 0);
  EXPECT_FALSE(o.run_id);
  EXPECT_EQ(o.every, 0);
  EXPECT_FALSE(o.csv);
  o = parse({"--domain", "170", "--run-id", "0xFF", "--every", "32", "--csv", "--topic", "status", "--profile",
             "p.xml", "--duration", "2.5"});
  EXPECT_EQ(o.domain, 170);
  EXPECT_EQ(*o.run_id, 255u);
  EXPECT_EQ(o.every, 32);
  EXPECT_TRUE(o.csv);
  EXPECT_TRUE(o.status_topic);
  EXPECT_EQ(o.profile, "p.xml");
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_EQ(*parse({"--run-id", "18446744073709551615"}).run_id, 18446744073709551615ull);
}

TEST(TapOptions, BadValuesAreNamed) {
  auto message = [](std::vector<std::string> args) {
    try {
      parse(std::move(args));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({"--domain", "233"}), "--domain 233: expected an integer in [0, 232]");
  EXPECT_EQ(message({"--run-id", "-1"}), "--run-id -1: expected an unsigned 64-bit integer (decimal or 0x hex)");
  EXPECT_EQ(message({"--run-id", "0x"}), "--run-id 0x: expected an unsigned 64-bit integer (decimal or 0x hex)");
  EXPECT_EQ(message({"--run-id", "12abc"}), "--run-id 12abc: expected an unsigned 64-bit integer (decimal or 0x hex)");
  EXPECT_EQ(message({"--run-id", "1", "--every", "0"}), "--every 0: expected an integer in [1, 2147483647]");
  EXPECT_EQ(message({"--every", "5"}), "--every needs --run-id");
  EXPECT_EQ(message({"--topic", "torques"}), "--topic torques: expected status");
  EXPECT_EQ(message({"--duration", "-1"}), "--duration -1: expected a positive number of seconds");
  EXPECT_EQ(message({"--duration", "nan"}), "--duration nan: expected a positive number of seconds");
  EXPECT_EQ(message({"--domain"}), "--domain needs a value");
  EXPECT_EQ(message({"--x\x1b[2J"}), "unknown argument '--x\\x1b[2J'");
}

TEST_F(TapTest, ReportsMembersStepTimeAnglesAsCsv) {
  Tap tap(options(), out, err);
  members(tap, 0.1);
  tap.on_records(batch(0, 32), writer(2, 7), 0.2);   // no dt yet: step 0 only
  tap.on_records(batch(32, 32), writer(2, 7), 0.3);  // dt from here: its last step, 63
  tap.tick(1.0);
  const auto rows = lines(out.str());
  ASSERT_EQ(rows.size(), 2u) << out.str();
  EXPECT_EQ(rows[0],
            "wall_s,run_id,step,t_s,rtf,alpha_deg,beta_deg,gamma_deg,delta_deg,trajectory,trajectory_step,"
            "plant,plant_step,correction,correction_step,logger,logger_step");
  const auto f = fields(rows[1]);
  ASSERT_EQ(f.size(), 17u) << rows[1];
  EXPECT_EQ(f[0], "1.000");
  EXPECT_EQ(f[1], "0x0000000000001234");
  EXPECT_EQ(f[2], "63");
  EXPECT_DOUBLE_EQ(std::stod(f[3]), 6.3);
  EXPECT_EQ(f[4], "");  // no real-time factor before a second has passed
  EXPECT_NEAR(std::stod(f[5]), 0.063, 1e-12);
  EXPECT_NEAR(std::stod(f[6]), -63.0, 1e-9);
  EXPECT_EQ(f[9], "RUNNING");
  EXPECT_EQ(f[10], "40");
  EXPECT_EQ(f[15], "RUNNING");
  EXPECT_EQ(f[16], "0");
  EXPECT_EQ(err.str(), "");
  EXPECT_EQ(tap.bad_samples(), 0u);
}

TEST_F(TapTest, RealTimeFactorIsSimulatedTimeOverWallTimeBetweenReports) {
  Tap tap(options(), out, err);
  members(tap, 0.1);
  tap.on_records(batch(32, 1), writer(2, 7), 0.5);  // t = 3.2 s
  tap.tick(1.0);
  tap.on_records(batch(132, 1), writer(2, 7), 1.5);  // t = 13.2 s: 10 s in 1 s
  tap.tick(2.0);
  tap.tick(3.0);  // nothing more: stalled
  const auto rows = lines(out.str());
  ASSERT_EQ(rows.size(), 4u) << out.str();
  EXPECT_DOUBLE_EQ(std::stod(fields(rows[2])[4]), 10.0);
  EXPECT_DOUBLE_EQ(std::stod(fields(rows[3])[4]), 0.0);
}

TEST_F(TapTest, EveryNStepsReportsEachMultipleWithItsOwnAngles) {
  Tap tap(options(true, 10), out, err);
  members(tap, 0.1);
  tap.on_records(batch(1, 32), writer(2, 7), 0.2);   // 10, 20, 30
  tap.on_records(batch(65, 32), writer(2, 7), 0.3);  // 70, 80, 90 (a lost batch between: 40..60 missed)
  tap.tick(1.0);                                     // no periodic report with --every
  const auto rows = lines(out.str());
  ASSERT_EQ(rows.size(), 7u) << out.str();
  const std::vector<std::int64_t> expected = {10, 20, 30, 70, 80, 90};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto f = fields(rows[i + 1]);
    EXPECT_EQ(std::stoll(f[2]), expected[i]);
    EXPECT_NEAR(std::stod(f[5]), static_cast<double>(expected[i]) * 1e-3, 1e-12);
    EXPECT_DOUBLE_EQ(std::stod(f[3]), static_cast<double>(expected[i]) * 0.1);
  }
}

TEST_F(TapTest, LoggerFinishedEndsTheWatchWithAFinalReport) {
  Tap tap(options(), out, err);
  members(tap, 0.1);
  tap.on_records(batch(980, 10), writer(2, 7), 0.2);
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_FINISHED, kSteps, "gyro-logger@h:4"), writer(4), 0.3);
  tap.on_records(batch(990, 11), writer(2, 7), 0.3);  // taken after FINISHED, in the same tick
  EXPECT_FALSE(tap.finished());
  tap.tick(0.3);
  EXPECT_TRUE(tap.finished());
  tap.tick(1.0);  // nothing after the last report
  const auto rows = lines(out.str());
  ASSERT_EQ(rows.size(), 2u) << out.str();
  const auto f = fields(rows[1]);
  EXPECT_EQ(f[2], "1000");
  EXPECT_EQ(f[15], "FINISHED");
  EXPECT_EQ(f[16], "1000");
}

TEST_F(TapTest, BadStatusSamplesAreReportedOncePerSenderAndIgnored) {
  Tap tap(options(), out, err);
  members(tap, 0.1);
  auto bad_role = status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, "evil@h:9");
  bad_role.role(static_cast<msg::Role>(7));
  auto bad_state = status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, "evil@h:9");
  bad_state.state(static_cast<msg::State>(99));
  const std::vector<std::pair<msg::Status, std::string>> cases = {
      {bad_role, "unknown role 7 (0 to 3 allowed)"},
      {bad_state, "unknown state 99 (0 to 6 allowed)"},
      {status(msg::ROLE_PLANT, msg::STATE_RUNNING, -5, "evil@h:9"), "step -5 (-1 to 1000 allowed)"},
      {status(msg::ROLE_PLANT, msg::STATE_RUNNING, 1000000000000, "evil@h:9"),
       "step 1000000000000 (-1 to 1000 allowed)"},
      {status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, ""), "instance '' of 0 characters"},
      {status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, "a\x1b[31mb\n"), "instance 'a\\x1b[31mb\\x0a'"},
      {status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, "evil@h:9", kRun + 1), "run id 0x0000000000001235"},
      {status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, "evil@h:9", kRun, 999), "steps 999"},
  };
  std::uint8_t sender = 50;
  for (const auto& [sample, what] : cases) {
    err.str("");
    tap.on_status(sample, writer(sender), 0.5);
    EXPECT_NE(err.str().find("topic 'gyrocosim/status'"), std::string::npos) << err.str();
    EXPECT_NE(err.str().find(what), std::string::npos) << err.str();
    EXPECT_TRUE(printable(err.str())) << err.str();
    err.str("");
    tap.on_status(sample, writer(sender), 0.6);  // the same sender again: counted, not reported
    EXPECT_EQ(err.str(), "");
    ++sender;
  }
  EXPECT_EQ(tap.bad_samples(), 2 * cases.size());
  tap.tick(1.0);
  const auto f = fields(lines(out.str()).back());
  EXPECT_EQ(f[11], "RUNNING");  // the plant as its own status said, untouched
  EXPECT_EQ(f[12], "20");
  EXPECT_TRUE(printable(out.str()));
}

TEST_F(TapTest, BadRecordsAreReportedOncePerSenderAndIgnored) {
  Tap tap(options(), out, err);
  members(tap, 0.1);
  tap.on_records(batch(32, 1), writer(2, 7), 0.2);
  auto nan = batch(64, 3);
  nan.records()[2].torque_m_z(std::numeric_limits<double>::quiet_NaN());
  auto inf = batch(64, 3);
  inf.records()[0].truth_delta(std::numeric_limits<double>::infinity());
  auto time = batch(64, 1);
  time.t_ns(64 * kDt + 1);
  auto other_dt = batch(64, 1);
  other_dt.t_ns(64 * 2 * kDt);
  auto empty = batch(64, 1);
  empty.records().clear();
  auto origin = batch(0, 1);
  origin.t_ns(5);
  const std::vector<std::pair<msg::RecordBatch, std::string>> cases = {
      {nan, "step 66: field 'torque_m_z' is nan"},
      {inf, "step 64: field 'truth_delta' is inf"},
      {time, "t_ns = 6400000001 is not step * dt_ns"},
      {other_dt, "(dt_ns = 100000000)"},
      {empty, "a batch of 0 steps (1 to 32 allowed)"},
      {batch(64, 33), "a batch of 33 steps (1 to 32 allowed)"},
      {batch(990, 12), "steps 990 to 1001 (this run has steps 0 to 1000)"},
      {batch(-32, 2), "steps -32 to -31"},
      {origin, "step 0: t_ns = 5"},
      {batch(64, 1, kRun + 1), "run id 0x0000000000001235"},
  };
  std::uint8_t sender = 50;
  for (const auto& [sample, what] : cases) {
    err.str("");
    tap.on_records(sample, writer(sender), 0.5);
    EXPECT_NE(err.str().find("topic 'gyrocosim/records'"), std::string::npos) << err.str();
    EXPECT_NE(err.str().find(what), std::string::npos) << what << " / " << err.str();
    err.str("");
    tap.on_records(sample, writer(sender), 0.6);
    EXPECT_EQ(err.str(), "");
    ++sender;
  }
  EXPECT_EQ(tap.bad_samples(), 2 * cases.size());
  tap.tick(1.0);
  EXPECT_EQ(fields(lines(out.str()).back())[2], "32");  // the last good batch's step
}

TEST_F(TapTest, BadSampleOfAKnownParticipantNamesItsInstance) {
  Tap tap(options(), out, err);
  members(tap, 0.1);
  tap.on_records(batch(64, 33), writer(2, 7), 0.2);  // the plant's participant, its records writer
  EXPECT_NE(err.str().find("ignored a sample of gyro-plant@h:2 (writer 0202"), std::string::npos) << err.str();
}

TEST_F(TapTest, RecordsBeforeAnyStatusOfTheirRunWait) {
  Tap tap(options(), out, err);
  tap.on_records(batch(32, 1), writer(2, 7), 0.2);  // the run's last step not known yet
  tap.tick(1.0);
  EXPECT_EQ(fields(lines(out.str()).back())[2], "");
  EXPECT_EQ(err.str(), "");
}

TEST_F(TapTest, HumanReportShowsEveryMemberAndWhoIsSilent) {
  Tap tap(options(false), out, err);
  tap.on_status(status(msg::ROLE_PLANT, msg::STATE_RUNNING, 20, "gyro-plant@h:2"), writer(2), 0.1);
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_FAILED, 3, "gyro-logger@h:4"), writer(4), 4.5);
  auto failed = status(msg::ROLE_LOGGER, msg::STATE_FAILED, 3, "gyro-logger@h:4");
  failed.message("disk\x07 full");
  tap.on_status(failed, writer(4), 4.6);
  tap.on_records(batch(32, 1), writer(2, 7), 4.7);
  tap.tick(5.0);
  const std::string text = out.str();
  EXPECT_NE(text.find("run 0x0000000000001234  step 32 of 1000  t = 3.200 s  real-time factor -"), std::string::npos)
      << text;
  EXPECT_NE(text.find("alpha 0.032000  beta -32.000000  gamma 0.500000  delta 0.250000 deg"), std::string::npos);
  EXPECT_NE(text.find("plant       RUNNING   step      20  gyro-plant@h:2  (silent for 4.9 s)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("logger      FAILED    step       3  gyro-logger@h:4  disk\\x07 full"), std::string::npos);
  EXPECT_NE(text.find("trajectory  (not seen)"), std::string::npos);
  EXPECT_TRUE(printable(text));
}

TEST_F(TapTest, WithoutARunIdListsTheRunsOnTheDomain) {
  Options o;
  o.domain = 7;
  Tap tap(o, out, err);
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_RUNNING, 0, "gyro-logger@h:4"), writer(4), 0.1);
  tap.on_status(status(msg::ROLE_PLANT, msg::STATE_RUNNING, 20, "gyro-plant@h:2"), writer(2), 0.1);  // listed first
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_READY, -1, "gyro-logger@h:5", 0x99, 50), writer(5), 0.1);
  tap.on_records(batch(32, 1), writer(2, 7), 0.2);
  tap.tick(1.0);
  EXPECT_EQ(out.str(),
            "[    1.0 s] 2 run(s) on domain 7\n"
            "  run 0x0000000000000099  step - of 50  members 1: logger READY\n"
            "  run 0x0000000000001234  step 32 of 1000  members 2: plant RUNNING, logger RUNNING\n");
  out.str("");
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_RUNNING, 0, "gyro-logger@h:4"), writer(4), 11.5);
  tap.tick(12.0);  // run 0x99 silent for more than 10 s: gone
  EXPECT_EQ(out.str(),
            "[   12.0 s] 1 run(s) on domain 7\n"
            "  run 0x0000000000001234  step 32 of 1000  members 2: plant RUNNING, logger RUNNING\n");
}

TEST_F(TapTest, KeepsAtMost64RunsAndForgetsThoseGoneForANewOne) {
  Options o;
  Tap tap(o, out, err);
  for (std::uint8_t i = 0; i < 64; ++i) {
    tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_RUNNING, 0, "gyro-logger@h:1", 100u + i), writer(i), 0.1);
  }
  EXPECT_EQ(err.str(), "");
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_RUNNING, 0, "gyro-logger@h:1", 999), writer(200), 5.0);
  EXPECT_NE(err.str().find("run 0x00000000000003e7: already 64 runs on this domain"), std::string::npos) << err.str();
  tap.on_status(status(msg::ROLE_LOGGER, msg::STATE_RUNNING, 0, "gyro-logger@h:1", 999), writer(201), 10.2);
  tap.tick(10.5);  // the 64 are gone (silent for more than 10 s): the new run took a place
  EXPECT_EQ(out.str(),
            "[   10.5 s] 1 run(s) on domain 0\n"
            "  run 0x00000000000003e7  step - of 1000  members 1: logger RUNNING\n");
  EXPECT_EQ(tap.bad_samples(), 1u);
}

TEST_F(TapTest, TopicStatusPrintsEverySampleEscapedAndQuoted) {
  Options o = options();
  o.status_topic = true;
  Tap tap(o, out, err);
  auto failed = status(msg::ROLE_PLANT, msg::STATE_FAILED, 7, "gyro-plant@h:2");
  failed.message("said \"no\"\r\n");
  tap.on_status(status(msg::ROLE_PLANT, msg::STATE_RUNNING, 5, "gyro-plant@h:2"), writer(2), 0.25);
  tap.on_status(failed, writer(2), 0.5);
  tap.tick(1.0);
  EXPECT_EQ(out.str(),
            "wall_s,run_id,role,state,step,steps,instance,message\n"
            "0.250,0x0000000000001234,plant,RUNNING,5,1000,\"gyro-plant@h:2\",\"\"\n"
            "0.500,0x0000000000001234,plant,FAILED,7,1000,\"gyro-plant@h:2\",\"said \"\"no\"\"\\x0d\\x0a\"\n");
}

}  // namespace
}  // namespace gyrocosim::tap

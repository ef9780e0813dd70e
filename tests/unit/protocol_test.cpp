// The lockstep protocol's rules (common/federation), driven by scripted sequences of
// status samples, lost writers and times: each rule of protocol.hpp has a case that
// fails if the rule is wrong.
#include <gtest/gtest.h>

#include "gyrocosim/federation/protocol.hpp"

namespace gyrocosim::federation {
namespace {

using Clock = Protocol::Clock;
using namespace std::chrono_literals;

constexpr std::uint32_t kVersion = 4;
constexpr std::uint64_t kRun = 0xabc;
constexpr std::uint64_t kHash = 0x123;
constexpr std::int64_t kSteps = 1000;

ProtocolConfig config_for(Role role) {
  ProtocolConfig c;
  c.role = role;
  c.instance = std::string("gyro-") + role_name(role) + "@host:1";
  c.protocol_version = kVersion;
  c.run_id = kRun;
  c.scenario_hash = kHash;
  c.steps = kSteps;
  c.domain = 7;
  c.peer_timeout_s = 30;
  c.liveliness_timeout_s = 5;
  return c;
}

WriterId writer(std::uint8_t participant, std::uint8_t entity = 1) {
  WriterId id;
  id.bytes.fill(0);
  id.bytes[0] = participant;
  id.bytes[15] = entity;
  return id;
}

// The status writer of role r's usual instance: participant r + 1.
WriterId writer_of(Role r) { return writer(static_cast<std::uint8_t>(static_cast<int>(r) + 1)); }

WireStatus status(Role role, State state, std::int64_t step = -1, const std::string& instance = "") {
  WireStatus s;
  s.protocol_version = kVersion;
  s.run_id = kRun;
  s.scenario_hash = kHash;
  s.role = static_cast<std::int64_t>(role);
  s.state = static_cast<std::int64_t>(state);
  s.step = step;
  s.steps = kSteps;
  s.instance = instance.empty() ? std::string("gyro-") + role_name(role) + "@host:1" : instance;
  return s;
}

// A protocol of `self` whose three peers have announced `state`.
struct Fixture {
  explicit Fixture(Role own) : protocol(config_for(own)), self(own) { protocol.begin_startup(t0); }
  Action say(Role r, State s, std::int64_t step = -1) { return protocol.on_status(status(r, s, step), writer_of(r)); }
  void all_peers(State s) {
    for (Role r : kLoopRoles) {
      if (r != self) {
        EXPECT_EQ(say(r, s).kind, Action::none) << role_name(r);
      }
    }
  }
  // Start-up through to the start: own endpoints matched, every status writer known.
  void start() {
    all_peers(State::ready);
    StartupStep step = protocol.startup(t0 + 1s, "", 4);
    ASSERT_TRUE(step.start) << step.action.text;
  }
  Clock::time_point t0 = Clock::now();
  Protocol protocol;
  Role self;
};

// --- refusals -------------------------------------------------------------------------

TEST(ProtocolRefusal, AnotherProtocolVersion) {
  Fixture f(Role::plant);
  WireStatus s = status(Role::logger, State::starting);
  s.protocol_version = 3;
  const Action a = f.protocol.on_status(s, writer_of(Role::logger));
  EXPECT_EQ(a.kind, Action::refuse);
  EXPECT_NE(a.text.find("speaks protocol version 3, this one version 4"), std::string::npos) << a.text;
}

TEST(ProtocolRefusal, AnotherScenario) {
  Fixture f(Role::plant);
  WireStatus s = status(Role::correction, State::starting);
  s.scenario_hash = 0x999;
  const Action a = f.protocol.on_status(s, writer_of(Role::correction));
  EXPECT_EQ(a.kind, Action::refuse);
  EXPECT_NE(a.text.find("different scenario (hash 0x999, this one 0x123)"), std::string::npos) << a.text;
}

TEST(ProtocolRefusal, AnotherRunInThisPartition) {
  Fixture f(Role::logger);
  f.start();
  WireStatus s = status(Role::correction, State::running, 5);
  s.run_id = 0xdef;
  const Action a = f.protocol.on_status(s, writer(9));
  EXPECT_EQ(a.kind, Action::refuse);
  EXPECT_NE(a.text.find("it belongs to run 0xdef, this service to run 0xabc"), std::string::npos) << a.text;
}

TEST(ProtocolRefusal, SecondInstanceOfOwnRoleBeforeTheStart) {
  Fixture f(Role::plant);
  const Action a = f.protocol.on_status(status(Role::plant, State::starting, -1, "gyro-plant@other:2"), writer(9));
  EXPECT_EQ(a.kind, Action::refuse);
  EXPECT_NE(a.text.find("another plant service (gyro-plant@other:2) already takes part"), std::string::npos)
      << a.text;
  EXPECT_NE(a.text.find("this one (gyro-plant@host:1) refuses to join"), std::string::npos) << a.text;
}

TEST(ProtocolRefusal, SecondInstanceOfAPeersRoleBeforeTheStart) {
  Fixture f(Role::plant);
  EXPECT_EQ(f.say(Role::logger, State::ready).kind, Action::none);
  const Action a = f.protocol.on_status(status(Role::logger, State::ready, -1, "gyro-logger@other:2"), writer(9));
  EXPECT_EQ(a.kind, Action::refuse);
  EXPECT_NE(a.text.find("refused service logger (gyro-logger@other:2): gyro-logger@host:1 already has that role"),
            std::string::npos)
      << a.text;
}

TEST(ProtocolRefusal, SecondInstanceOnceStartedIsIgnoredWithOneWarning) {
  Fixture f(Role::plant);
  f.start();
  const WireStatus second = status(Role::logger, State::starting, -1, "gyro-logger@other:2");
  const Action a = f.protocol.on_status(second, writer(9));
  EXPECT_EQ(a.kind, Action::warn);
  EXPECT_NE(a.text.find("ignoring service logger (gyro-logger@other:2)"), std::string::npos) << a.text;
  // Ignored from then on, whatever it says, even FAILED.
  WireStatus failed = second;
  failed.state = static_cast<std::int64_t>(State::failed);
  EXPECT_EQ(f.protocol.on_status(failed, writer(9)).kind, Action::none);
  EXPECT_FALSE(f.protocol.from_member(Role::logger, writer(9)));
  EXPECT_TRUE(f.protocol.from_member(Role::logger, writer(static_cast<std::uint8_t>(4), 7)));
}

TEST(ProtocolRefusal, RunUnderWayAtStartup) {
  Fixture f(Role::correction);
  f.say(Role::trajectory, State::ready);
  f.say(Role::plant, State::ready);
  f.say(Role::logger, State::running, 31);
  const StartupStep step = f.protocol.startup(f.t0 + 1s, "", 4);
  EXPECT_FALSE(step.start);
  EXPECT_EQ(step.action.kind, Action::refuse);
  EXPECT_NE(step.action.text.find("is already under way (logger (gyro-logger@host:1) is RUNNING at step 31)"),
            std::string::npos)
      << step.action.text;
}

TEST(ProtocolRefusal, LoggerRunningWithoutAStepIsNotUnderWay) {
  Fixture f(Role::correction);
  f.say(Role::trajectory, State::running, 40);  // the trajectory runs ahead: not a sign
  f.say(Role::plant, State::ready);
  f.say(Role::logger, State::running, -1);
  EXPECT_TRUE(f.protocol.startup(f.t0 + 1s, "", 4).start);
}

// --- samples from the wire ------------------------------------------------------------

struct BadCase {
  const char* name;
  void (*spoil)(WireStatus&);
  const char* says;
};

class ProtocolBadSample : public ::testing::TestWithParam<BadCase> {};

TEST_P(ProtocolBadSample, IsIgnoredWithOneWarningNamingTheValue) {
  Fixture f(Role::plant);
  f.start();
  WireStatus s = status(Role::logger, State::running, 100);
  GetParam().spoil(s);
  const Action first = f.protocol.on_status(s, writer(9));
  EXPECT_EQ(first.kind, Action::warn);
  EXPECT_NE(first.text.find("topic 'gyrocosim/status'"), std::string::npos) << first.text;
  EXPECT_NE(first.text.find(GetParam().says), std::string::npos) << first.text;
  EXPECT_EQ(f.protocol.on_status(s, writer(9)).kind, Action::none);  // warned once per writer
  EXPECT_EQ(f.protocol.logger_step(), -1);                           // and not used
  for (unsigned char c : first.text) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(c);
}

INSTANTIATE_TEST_SUITE_P(
    Wire, ProtocolBadSample,
    ::testing::Values(BadCase{"UnknownRole", [](WireStatus& s) { s.role = 7; }, "unknown role 7 (0 to 3 allowed)"},
                      BadCase{"NegativeRole", [](WireStatus& s) { s.role = -1; }, "unknown role -1"},
                      BadCase{"UnknownState", [](WireStatus& s) { s.state = 42; }, "unknown state 42 (0 to 6 allowed)"},
                      BadCase{"StepBelow", [](WireStatus& s) { s.step = -5; }, "step -5 (-1 to 1000 allowed)"},
                      BadCase{"StepBeyond", [](WireStatus& s) { s.step = 1000000000000; },
                              "step 1000000000000 (-1 to 1000 allowed)"},
                      BadCase{"OtherSteps", [](WireStatus& s) { s.steps = 5; }, "steps 5 (this run's last step is 1000)"},
                      BadCase{"EmptyInstance", [](WireStatus& s) { s.instance.clear(); }, "instance '' of 0 characters"},
                      BadCase{"LongInstance", [](WireStatus& s) { s.instance.assign(64, 'x'); }, "of 64 characters (1 to 63"},
                      BadCase{"ControlCharacters", [](WireStatus& s) { s.instance = "evil\x1b[2J\x07"; },
                              "instance 'evil\\x1b[2J\\x07' has characters outside printable ASCII"},
                      BadCase{"LongMessage", [](WireStatus& s) { s.message.assign(256, 'm'); },
                              "message of 256 characters (at most 255)"}),
    [](const ::testing::TestParamInfo<BadCase>& param) { return std::string(param.param.name); });

TEST(ProtocolWire, AFailureMessageIsPassedOnEscaped) {
  Fixture f(Role::plant);
  f.start();
  WireStatus s = status(Role::correction, State::failed, 12);
  s.message = "boom\x1b]0;owned\x07";
  const Action a = f.protocol.on_status(s, writer_of(Role::correction));
  EXPECT_EQ(a.kind, Action::stop);
  EXPECT_EQ(a.text, "service correction (gyro-correction@host:1) failed after step 12: boom\\x1b]0;owned\\x07");
}

TEST(ProtocolWire, EscapedLeavesPrintableTextAlone) {
  EXPECT_EQ(escaped("gyro-plant@host:42 failed: x = 1.5"), "gyro-plant@host:42 failed: x = 1.5");
  EXPECT_EQ(escaped("a\\b\n\xff"), "a\\\\b\\x0a\\xff");
}

// --- start-up ------------------------------------------------------------------------

TEST(ProtocolStartup, ReadyOnlyOnceOwnEndpointsMatched) {
  Fixture f(Role::trajectory);
  EXPECT_FALSE(f.protocol.startup(f.t0, "writer 'gyrocosim/vehicle' matched 0 of 1 readers", 1).announce_ready);
  EXPECT_TRUE(f.protocol.startup(f.t0, "", 1).announce_ready);
  EXPECT_FALSE(f.protocol.startup(f.t0, "", 1).announce_ready);  // once
}

TEST(ProtocolStartup, StartsWhenEveryPeerIsReadyInAnyOrder) {
  for (int first = 0; first < 3; ++first) {
    Fixture f(Role::logger);
    const Role peers[] = {Role::trajectory, Role::plant, Role::correction};
    EXPECT_FALSE(f.protocol.startup(f.t0, "", 4).start);
    for (int i = 0; i < 3; ++i) {
      const Role r = peers[(first + i) % 3];
      EXPECT_FALSE(f.protocol.startup(f.t0, "", 4).start) << "before " << role_name(r);
      f.say(r, State::starting);
      EXPECT_FALSE(f.protocol.startup(f.t0, "", 4).start) << role_name(r) << " only STARTING";
      f.say(r, State::ready);
    }
    EXPECT_TRUE(f.protocol.startup(f.t0, "", 4).start);
    EXPECT_TRUE(f.protocol.started());
  }
}

TEST(ProtocolStartup, WaitsUntilTheStateOfEveryStatusWriterIsKnown) {
  Fixture f(Role::logger);
  f.all_peers(State::ready);
  // A fifth status writer matched whose sample has not arrived: it may be the holder of
  // a role this service must not take another's READY for.
  EXPECT_FALSE(f.protocol.startup(f.t0, "", 5).start);
  EXPECT_EQ(f.protocol.on_status(status(Role::logger, State::ready, -1, "gyro-logger@other:2"), writer(9)).kind,
            Action::refuse);
}

TEST(ProtocolStartup, ABadSamplesWriterCountsAsKnown) {
  Fixture f(Role::logger);
  f.all_peers(State::ready);
  WireStatus bad = status(Role::plant, State::ready);
  bad.role = 9;
  EXPECT_EQ(f.protocol.on_status(bad, writer(9)).kind, Action::warn);
  EXPECT_TRUE(f.protocol.startup(f.t0, "", 5).start);
}

TEST(ProtocolStartup, TimeoutNamesTheMissingServices) {
  Fixture f(Role::plant);
  f.say(Role::logger, State::ready);
  EXPECT_EQ(f.protocol.startup(f.t0 + 29s, "", 2).action.kind, Action::none);
  const StartupStep step = f.protocol.startup(f.t0 + 30s, "", 2);
  EXPECT_EQ(step.action.kind, Action::fail);
  EXPECT_NE(step.action.text.find("missing service(s): trajectory, correction (never seen on domain 7 in run 0xabc)"),
            std::string::npos)
      << step.action.text;
}

TEST(ProtocolStartup, TimeoutNamesTheUnreadyAndOwnUnmatchedEndpoints) {
  Fixture f(Role::plant);
  f.say(Role::trajectory, State::ready);
  f.say(Role::correction, State::starting);
  f.say(Role::logger, State::ready);
  const StartupStep step = f.protocol.startup(f.t0 + 31s, "reader 'gyrocosim/torques' has no writer", 4);
  EXPECT_EQ(step.action.kind, Action::fail);
  EXPECT_NE(step.action.text.find("seen but not ready (endpoints not matched): correction (gyro-correction@host:1)"),
            std::string::npos)
      << step.action.text;
  EXPECT_NE(step.action.text.find("this service still waits for: reader 'gyrocosim/torques' has no writer"),
            std::string::npos)
      << step.action.text;
}

TEST(ProtocolStartup, PeerLostDuringStartupStops) {
  Fixture f(Role::plant);
  f.say(Role::logger, State::ready);
  const Action a = f.protocol.on_writer_lost(writer_of(Role::logger), false);
  EXPECT_EQ(a.kind, Action::stop);
  EXPECT_NE(a.text.find("lost service logger (gyro-logger@host:1): it left the domain before the end of the run"),
            std::string::npos)
      << a.text;
}

TEST(ProtocolStartup, AWriterNeverSeenIsNotLost) {
  Fixture f(Role::plant);
  EXPECT_EQ(f.protocol.on_writer_lost(writer(9), true).kind, Action::none);
}

// --- the window ------------------------------------------------------------------------

TEST(ProtocolWindow, PlantStaysWithinItsLeadOfTheLogger) {
  Fixture f(Role::plant);
  f.start();
  EXPECT_TRUE(f.protocol.window_open(kPlantLead - 1));
  EXPECT_FALSE(f.protocol.window_open(kPlantLead));  // logger at -1
  f.say(Role::logger, State::running, 31);
  EXPECT_TRUE(f.protocol.window_open(31 + kPlantLead));
  EXPECT_FALSE(f.protocol.window_open(32 + kPlantLead));
}

TEST(ProtocolWindow, TrajectoryStaysWithinItsLead) {
  Fixture f(Role::trajectory);
  f.start();
  f.say(Role::logger, State::running, 63);
  EXPECT_TRUE(f.protocol.window_open(63 + kTrajectoryLead));
  EXPECT_FALSE(f.protocol.window_open(64 + kTrajectoryLead));
}

TEST(ProtocolWindow, TheLoggersProgressNeverGoesBack) {
  Fixture f(Role::plant);
  f.start();
  f.say(Role::logger, State::running, 95);
  f.say(Role::logger, State::running, 63);  // a late sample
  EXPECT_EQ(f.protocol.logger_step(), 95);
}

TEST(ProtocolWindow, OnlyTheLoggerMovesTheWindow) {
  Fixture f(Role::plant);
  f.start();
  f.say(Role::correction, State::running, 900);
  EXPECT_EQ(f.protocol.logger_step(), -1);
  EXPECT_FALSE(f.protocol.window_open(kPlantLead));
}

TEST(ProtocolWindow, CorrectionAndLoggerAreNeverHeld) {
  Fixture c(Role::correction);
  c.start();
  EXPECT_TRUE(c.protocol.window_open(kSteps));
  Fixture l(Role::logger);
  l.start();
  EXPECT_TRUE(l.protocol.window_open(kSteps));
}

// --- faults ------------------------------------------------------------------------------

TEST(ProtocolFaults, AFailedPeerStopsWithItsReasonAndStep) {
  Fixture f(Role::logger);
  f.start();
  WireStatus s = status(Role::plant, State::failed, 41);
  s.message = "gyro-plant: singular";
  const Action a = f.protocol.on_status(s, writer_of(Role::plant));
  EXPECT_EQ(a.kind, Action::stop);
  EXPECT_EQ(a.text, "service plant (gyro-plant@host:1) failed after step 41: gyro-plant: singular");
}

TEST(ProtocolFaults, AFailureBeforeAnyStepSaysSo) {
  Fixture f(Role::logger);
  WireStatus s = status(Role::plant, State::failed, -1);
  s.message = "x";
  EXPECT_EQ(f.protocol.on_status(s, writer_of(Role::plant)).text,
            "service plant (gyro-plant@host:1) failed before completing any step: x");
}

TEST(ProtocolFaults, StoppedPassesTheFirstFailureOnUnchanged) {
  Fixture f(Role::trajectory);
  f.start();
  WireStatus s = status(Role::correction, State::stopped, 10);
  s.message = "service plant (gyro-plant@host:1) failed after step 41: gyro-plant: singular";
  const Action a = f.protocol.on_status(s, writer_of(Role::correction));
  EXPECT_EQ(a.kind, Action::stop);
  EXPECT_EQ(a.text, s.message);
}

TEST(ProtocolFaults, LivelinessLostMidRunNamesTheLease) {
  Fixture f(Role::logger);
  f.start();
  f.protocol.note_received(Role::plant, 500);
  f.protocol.step_done(480);
  const Action a = f.protocol.on_writer_lost(writer_of(Role::plant), true);
  EXPECT_EQ(a.kind, Action::stop);
  EXPECT_EQ(a.text,
            "lost service plant (gyro-plant@host:1): no sign of life for 5 s (cosim.liveliness_timeout): killed or "
            "hung?; last step received from it: 500; the logger has recorded every step up to 480");
}

TEST(ProtocolFaults, ALostPeerNamesTheLoggersProgressSeenByOthers) {
  Fixture f(Role::plant);
  f.start();
  f.say(Role::logger, State::running, 127);
  const Action a = f.protocol.on_writer_lost(writer_of(Role::correction), false);
  EXPECT_NE(a.text.find("; the logger has recorded every step up to 127"), std::string::npos) << a.text;
}

TEST(ProtocolFaults, APeerLostOnceIsReportedOnce) {
  Fixture f(Role::plant);
  f.start();
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::logger), true).kind, Action::stop);
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::logger), false).kind, Action::none);
}

// --- the end of the run --------------------------------------------------------------

TEST(ProtocolEnd, APeerThatIsDoneMayLeave) {
  Fixture f(Role::correction);
  f.start();
  f.say(Role::trajectory, State::done, kSteps);
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::trajectory), false).kind, Action::none);
}

TEST(ProtocolEnd, APeerThatIsDoneMustStayAlive) {
  Fixture f(Role::correction);
  f.start();
  f.say(Role::trajectory, State::done, kSteps);
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::trajectory), true).kind, Action::stop);
}

TEST(ProtocolEnd, NothingIsLostOnceTheLoggerFinished) {
  Fixture f(Role::trajectory);
  f.start();
  EXPECT_FALSE(f.protocol.finished());
  f.say(Role::logger, State::finished, kSteps);
  EXPECT_TRUE(f.protocol.finished());
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::plant), true).kind, Action::none);
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::logger), false).kind, Action::none);
}

TEST(ProtocolEnd, FinishedBeforeOwnDoneEndsTheWaitAtOnce) {
  // The logger's FINISHED may come before this service has announced DONE.
  Fixture f(Role::correction);
  f.start();
  f.say(Role::logger, State::finished, kSteps);
  f.say(Role::plant, State::done, kSteps);
  EXPECT_TRUE(f.protocol.finished());
}

TEST(ProtocolEnd, TheLoggerMarksItsOwnFinish) {
  Fixture f(Role::logger);
  f.start();
  f.protocol.mark_finished();
  EXPECT_EQ(f.protocol.on_writer_lost(writer_of(Role::plant), false).kind, Action::none);
}

TEST(ProtocolEnd, DonePeersInEveryOrderThenFinished) {
  const Role order[][3] = {{Role::trajectory, Role::plant, Role::correction},
                           {Role::correction, Role::plant, Role::trajectory},
                           {Role::plant, Role::trajectory, Role::correction}};
  for (const auto& o : order) {
    Fixture f(Role::logger);
    f.start();
    for (Role r : o) {
      EXPECT_FALSE(f.protocol.others_settled());
      EXPECT_EQ(f.say(r, State::done, kSteps).kind, Action::none);
      EXPECT_EQ(f.protocol.on_writer_lost(writer_of(r), false).kind, Action::none);
    }
    EXPECT_TRUE(f.protocol.others_settled());
  }
}

TEST(ProtocolEnd, OthersSettledAfterAFailure) {
  Fixture f(Role::logger);
  f.start();
  EXPECT_FALSE(f.protocol.others_settled());
  f.protocol.note_after_failure(status(Role::plant, State::failed, 3), writer_of(Role::plant));
  f.protocol.note_after_failure(status(Role::trajectory, State::stopped, 3), writer_of(Role::trajectory));
  EXPECT_FALSE(f.protocol.others_settled());
  // After a failure nothing is refused and nothing from another writer counts.
  f.protocol.note_after_failure(status(Role::correction, State::stopped, 3), writer(9));
  EXPECT_FALSE(f.protocol.others_settled());
  f.protocol.note_lost_after_failure(writer_of(Role::correction));
  EXPECT_TRUE(f.protocol.others_settled());
}

}  // namespace
}  // namespace gyrocosim::federation

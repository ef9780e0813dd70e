// What the services check on every received sample and on their command line
// (services/dds), without starting DDS: each check must name what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyrocosim/dds/endpoints.hpp"
#include "gyrocosim/dds/service.hpp"
#include "gyrocosim/dds/session.hpp"
#include "gyrocosim/dds/step_times.hpp"
#include "gyrocosim/dds/test_hooks.hpp"

namespace gd = gyrocosim::dds;

namespace {

gd::SessionConfig config() {
  gd::SessionConfig c;
  c.run_id = 42;
  c.dt_ns = 100000000;
  c.domain = 7;
  return c;
}

std::string header_error(std::uint64_t run_id, std::int64_t step, std::int64_t t_ns, std::int64_t expected) {
  try {
    gd::check_header("gyrocosim/torques", run_id, step, t_ns, config(), expected);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

gd::Options parse(std::vector<std::string> args, bool logger) {
  args.insert(args.begin(), "gyro-test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return gd::parse_options(static_cast<int>(argv.size()), argv.data(), logger);
}

}  // namespace

TEST(SampleHeader, AcceptsTheNextStepOfThisRun) {
  EXPECT_EQ(header_error(42, 5, 500000000, 5), "");
}

TEST(SampleHeader, RefusesAnotherRun) {
  const std::string e = header_error(43, 5, 500000000, 5);
  EXPECT_NE(e.find("topic 'gyrocosim/torques': refused a sample of run 0x2b (this run is 0x2a)"), std::string::npos) << e;
}

TEST(SampleHeader, NamesAGapAndAStepGoingBack) {
  std::string e = header_error(42, 7, 700000000, 5);
  EXPECT_NE(e.find("expected step 5, received step 7 (steps went missing)"), std::string::npos) << e;
  e = header_error(42, 4, 400000000, 5);
  EXPECT_NE(e.find("expected step 5, received step 4 (a step went back or came twice)"), std::string::npos) << e;
}

TEST(SampleHeader, RefusesATimeThatDisagreesWithTheStep) {
  const std::string e = header_error(42, 5, 250000000, 5);
  EXPECT_NE(e.find("t_ns = 250000000 but step * dt_ns = 500000000"), std::string::npos) << e;
}

TEST(SampleFields, NamesTheNonFiniteField) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const gd::Field fields[] = {{"m_zeta", 1.0}, {"m_z", bad}};
    try {
      gd::check_fields("gyrocosim/torques", 12, fields, 2, false);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("topic 'gyrocosim/torques', step 12: field 'm_z' is"), std::string::npos)
          << e.what();
    }
  }
  const gd::Field good[] = {{"m_zeta", 1.0}, {"m_z", -0.0}};
  EXPECT_NO_THROW(gd::check_fields("gyrocosim/torques", 12, good, 2, false));
}

// A batch (here of records, topic gyrocosim/records; the trajectory's batches go through
// the same templates): its size, each element's fields, and what a reader keeps of a batch
// with a bad element.
gyrocosim::msg::RecordBatch batch_of(std::size_t n) {
  gyrocosim::msg::RecordBatch b;
  b.records().resize(n);
  for (std::size_t i = 0; i < n; ++i) b.records()[i].truth_alpha(0.001 * static_cast<double>(i));
  return b;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RecordBatch, CountsItsStepsAndRefusesAnEmptyOrOversizedBatch) {
  EXPECT_EQ(gd::steps_in(batch_of(5)), 5);
  EXPECT_EQ(gd::steps_in(gyrocosim::msg::Torques()), 1);
  // Checked on receipt only: a BatchWriter cannot send a batch of another size.
  auto full = batch_of(gd::kBatchSteps), empty = batch_of(0), oversized = batch_of(33);
  EXPECT_EQ(gd::check_received(full, 0), nullptr);
  EXPECT_NE(error_of([&] { gd::check_received(empty, 64); })
                .find("topic 'gyrocosim/records', step 64: a batch of 0 steps (1 to 32 allowed) (received)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { gd::check_received(oversized, 64); }).find("a batch of 33 steps (1 to 32 allowed) (received)"),
            std::string::npos);
}

TEST(RecordBatch, NamesTheStepOfTheBadRecord) {
  auto b = batch_of(4);
  b.records()[2].torque_m_z(std::nan(""));
  EXPECT_NE(error_of([&] { gd::check_data(b, 100, true); })
                .find("topic 'gyrocosim/records', step 102: field 'torque_m_z' is nan (refused to publish it)"),
            std::string::npos);
}

TEST(RecordBatch, AReaderKeepsTheValidRecordsBeforeABadOneAndReportsItNext) {
  auto b = batch_of(4);
  b.records()[2].measured_gamma(std::numeric_limits<double>::infinity());
  std::exception_ptr next = gd::check_received(b, 100);
  ASSERT_NE(next, nullptr);
  ASSERT_EQ(b.records().size(), 2u);
  EXPECT_DOUBLE_EQ(b.records()[1].truth_alpha(), 0.001);
  EXPECT_NE(error_of([&] { std::rethrow_exception(next); })
                .find("topic 'gyrocosim/records', step 102: field 'measured_gamma' is inf (received)"),
            std::string::npos);
  // A bad first record: nothing to keep, the error at once.
  auto first_bad = batch_of(3);
  first_bad.records()[0].vehicle_lat(std::nan(""));
  EXPECT_NE(error_of([&] { (void)gd::check_received(first_bad, 7); }).find("step 7: field 'vehicle_lat' is nan"),
            std::string::npos);
  auto good = batch_of(3);
  EXPECT_EQ(gd::check_received(good, 7), nullptr);
  EXPECT_EQ(good.records().size(), 3u);
}

TEST(RecordBatch, TestHookSetsAFieldOfOneRecordAndCutsTheBatch) {
  auto b = batch_of(4);  // steps 100..103
  ::setenv(gd::kCorruptVariable, "records:103:truth_delta=2.5", 1);
  EXPECT_TRUE(gd::WriteHook<gyrocosim::msg::RecordBatch>().apply(b, 100));
  EXPECT_DOUBLE_EQ(b.records()[3].truth_delta(), 2.5);
  EXPECT_DOUBLE_EQ(b.records()[2].truth_delta(), 0.0);
  auto other = batch_of(4);  // steps 104..107: not touched
  EXPECT_TRUE(gd::WriteHook<gyrocosim::msg::RecordBatch>().apply(other, 104));
  EXPECT_DOUBLE_EQ(other.records()[3].truth_delta(), 0.0);
  ::setenv(gd::kCorruptVariable, "records:101:withhold", 1);
  gd::WriteHook<gyrocosim::msg::RecordBatch> withhold;
  EXPECT_TRUE(withhold.apply(b, 100));
  EXPECT_EQ(b.records().size(), 1u);  // step 100 only
  EXPECT_FALSE(withhold.apply(other, 104));
  ::unsetenv(gd::kCorruptVariable);
  const auto names = gd::data_field_names<gyrocosim::msg::RecordBatch>();
  ASSERT_EQ(names.size(), 17u);
  EXPECT_EQ(names.front(), "vehicle_lat");
  EXPECT_EQ(names.back(), "torque_m_y1");
  // The trajectory's batches: the hook names their elements' fields, as for a single step.
  EXPECT_EQ(gd::data_field_names<gyrocosim::msg::VehicleBatch>(),
            (std::vector<std::string>{"lat", "lon", "vn", "ve", "course", "speed"}));
  EXPECT_EQ(gd::data_field_names<gyrocosim::msg::InstrumentsBatch>(), (std::vector<std::string>{"speed", "lat"}));
  EXPECT_EQ(gd::data_field_names<gyrocosim::msg::Torques>(),
            (std::vector<std::string>{"m_zeta", "m_xstar", "m_z", "m_y1"}));
}

TEST(ScenarioHash, IsFnv1a64) {
  // Published FNV-1a 64-bit test vectors.
  EXPECT_EQ(gd::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(gd::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(gd::fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(CommandLine, ReadsEveryOption) {
  const gd::Options o = parse({"s.yaml", "--domain", "12", "--run-id", "0x10", "--peer-timeout", "2.5",
                               "--profile", "p.xml", "--out", "dir", "--progress"},
                              true);
  EXPECT_EQ(o.scenario_path, "s.yaml");
  EXPECT_EQ(o.domain, 12);
  EXPECT_EQ(o.run_id.value(), 16u);
  EXPECT_EQ(o.peer_timeout.value(), 2.5);
  EXPECT_EQ(o.profile, "p.xml");
  EXPECT_EQ(o.out_dir, "dir");
  EXPECT_TRUE(o.progress);
  EXPECT_EQ(parse({"s.yaml", "--domain", "012", "--run-id", "010"}, false).domain, 12);
  EXPECT_EQ(parse({"s.yaml", "--run-id", "010"}, false).run_id.value(), 10u);  // decimal, not octal
  EXPECT_EQ(parse({"s.yaml", "--run-id", "18446744073709551615"}, false).run_id.value(), 18446744073709551615ull);
  const gd::Options d = parse({"s.yaml"}, false);
  EXPECT_EQ(d.domain, 0);
  EXPECT_FALSE(d.run_id.has_value());
  EXPECT_FALSE(d.peer_timeout.has_value());
}

TEST(CommandLine, RefusesBadValuesNamingThem) {
  auto error = [](std::vector<std::string> args, bool logger) -> std::string {
    try {
      parse(std::move(args), logger);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error({"s.yaml", "--domain", "233"}, false), "--domain 233: expected an integer in [0, 232]");
  EXPECT_EQ(error({"s.yaml", "--domain", "3x"}, false), "--domain 3x: expected an integer in [0, 232]");
  EXPECT_EQ(error({"s.yaml", "--peer-timeout", "0"}, false), "--peer-timeout 0: expected a positive number of seconds");
  EXPECT_EQ(error({"s.yaml", "--run-id", "-1"}, false),
            "--run-id -1: expected an unsigned 64-bit integer (decimal or 0x hex)");
  EXPECT_EQ(error({"s.yaml", "--run-id", "0x"}, false),
            "--run-id 0x: expected an unsigned 64-bit integer (decimal or 0x hex)");
  EXPECT_EQ(error({"s.yaml", "--out", "d"}, false), "unknown option --out");
  EXPECT_EQ(error({"s.yaml"}, true), "--out DIR is required");
  EXPECT_EQ(error({}, false), "no scenario file given");
  EXPECT_EQ(error({"a.yaml", "b.yaml"}, false), "more than one scenario file: a.yaml and b.yaml");
  EXPECT_EQ(error({"s.yaml", "--domain"}, false), "--domain needs a value");
}

TEST(CommandLine, CheckNeedsNoOutputDirectory) {
  EXPECT_TRUE(parse({"s.yaml", "--check"}, false).check);
  EXPECT_TRUE(parse({"s.yaml", "--check"}, true).check);  // the logger: no --out needed to check
  EXPECT_FALSE(parse({"s.yaml"}, false).check);
}

namespace {

// GYROCOSIM_TEST_CORRUPT as the writer of `label` sees it.
std::optional<gd::Corruption> corruption(const char* spec, const char* label) {
  setenv(gd::kCorruptVariable, spec, 1);
  std::optional<gd::Corruption> c;
  try {
    c = gd::corruption_for(label, {"m_zeta", "m_xstar", "m_z", "m_y1"});
  } catch (...) {
    unsetenv(gd::kCorruptVariable);
    throw;
  }
  unsetenv(gd::kCorruptVariable);
  return c;
}

std::string corruption_error(const char* spec) {
  try {
    corruption(spec, "torques");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TestCorruptionHook, UnsetMeansNothing) {
  unsetenv(gd::kCorruptVariable);
  EXPECT_FALSE(gd::corruption_for("torques", {"m_z"}).has_value());
}

TEST(TestCorruptionHook, ReadsFieldStepAndRunId) {
  auto c = corruption("torques:300:m_z=nan", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->step, 300);
  EXPECT_EQ(c->field, "m_z");
  EXPECT_TRUE(std::isnan(c->value));
  c = corruption("torques:7:m_y1=-inf", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(std::isinf(c->value) && c->value < 0);
  c = corruption("torques:7:m_zeta=2.5", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->value, 2.5);
  c = corruption("torques:300:step=302", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->field, "step");
  EXPECT_EQ(c->header, 302u);
  c = corruption("torques:300:run_id=4242", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->header, 4242u);
  // Another topic's writer is not concerned.
  EXPECT_FALSE(corruption("torques:300:m_z=nan", "vehicle").has_value());
}

TEST(TestCorruptionHook, ReadsWithhold) {
  auto c = corruption("torques:1000:withhold", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->withhold);
  EXPECT_EQ(c->step, 1000);
  c = corruption("torques:300:m_z=nan", "torques");
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->withhold);
  EXPECT_FALSE(corruption("torques:1000:withhold", "vehicle").has_value());
  EXPECT_NE(corruption_error("torques:x:withhold").find("STEP must be an integer >= 0"), std::string::npos);
  EXPECT_NE(corruption_error("torques:3:withholding").find("missing ':' or '='"), std::string::npos);
}

TEST(TestCorruptionHook, RefusesMalformedValuesNamingTheVariable) {
  EXPECT_NE(corruption_error("torques:300").find("GYROCOSIM_TEST_CORRUPT=torques:300: missing ':' or '='"),
            std::string::npos);
  EXPECT_NE(corruption_error("torqes:300:m_z=nan").find("unknown topic 'torqes'"), std::string::npos);
  EXPECT_NE(corruption_error("torques:x:m_z=nan").find("STEP must be an integer >= 0"), std::string::npos);
  EXPECT_NE(corruption_error("torques:3:m_q=nan").find("topic 'torques' has no field 'm_q'"), std::string::npos);
  EXPECT_NE(corruption_error("torques:3:m_z=big").find("VALUE must be nan, inf, -inf or a number"),
            std::string::npos);
  EXPECT_NE(corruption_error("torques:3:step=1.5").find("the value of step must be an integer"), std::string::npos);
}

// GYROCOSIM_STEP_TIMES (step_times.hpp): the plant's step clock for the benchmark.
TEST(StepTimes, UnsetOrEmptyMeansNone) {
  unsetenv(gd::kStepTimesVariable);
  EXPECT_EQ(gd::StepTimes::from_environment(), nullptr);
  setenv(gd::kStepTimesVariable, "", 1);
  EXPECT_EQ(gd::StepTimes::from_environment(), nullptr);
  unsetenv(gd::kStepTimesVariable);
}

TEST(StepTimes, WritesOneRisingTimePerMark) {
  const std::string path = ::testing::TempDir() + "step_times_test.txt";
  setenv(gd::kStepTimesVariable, path.c_str(), 1);
  auto times = gd::StepTimes::from_environment();
  unsetenv(gd::kStepTimesVariable);
  ASSERT_NE(times, nullptr);
  for (int i = 0; i < 3; ++i) times->mark();
  times->close();
  EXPECT_THROW(times->mark(), std::logic_error);
  std::ifstream in(path);
  std::vector<long long> read;
  for (long long t = 0; in >> t;) read.push_back(t);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_GT(read[0], 0);
  EXPECT_LE(read[0], read[1]);
  EXPECT_LE(read[1], read[2]);
  std::remove(path.c_str());
}

TEST(StepTimes, NamesTheVariableAndTheFileItCannotCreate) {
  try {
    gd::StepTimes times("/nonexistent-dir/steps.txt");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("GYROCOSIM_STEP_TIMES=/nonexistent-dir/steps.txt: cannot create the file"),
              std::string::npos)
        << e.what();
  }
}

// Each type's field table (topics.cpp) serves fields(), set(), to_msg() and from_msg():
// every field named as in the IDL, in its order, and carried through both conversions.
namespace {
// `model`: the model value's fields, in the IDL's order.
template <class Traits, class Elem, class Model>
void expect_table(const std::vector<std::string>& idl_names, Model model) {
  Elem m;
  for (std::size_t i = 0; i < idl_names.size(); ++i) Traits::set(m, idl_names[i], 1.5 + static_cast<double>(i));
  const auto fields = Traits::fields(m);
  ASSERT_EQ(fields.size(), idl_names.size());
  for (std::size_t i = 0; i < idl_names.size(); ++i) {
    EXPECT_EQ(fields[i].first, idl_names[i]);
    EXPECT_EQ(fields[i].second, 1.5 + static_cast<double>(i)) << idl_names[i];
  }
  const std::vector<double> values = model(gd::from_msg(m));
  ASSERT_EQ(values.size(), idl_names.size());
  for (std::size_t i = 0; i < idl_names.size(); ++i) EXPECT_EQ(values[i], fields[i].second) << idl_names[i];
  const Elem back = gd::to_msg(gd::from_msg(m));
  const auto round_trip = Traits::fields(back);
  for (std::size_t i = 0; i < idl_names.size(); ++i) EXPECT_EQ(round_trip[i].second, fields[i].second) << idl_names[i];
}
}  // namespace

TEST(Topics, EachFieldTableNamesSetsAndConvertsEveryField) {
  namespace msg = gyrocosim::msg;
  namespace model = gyrocosim::model;
  using V = std::vector<double>;
  expect_table<gd::BatchTraits<msg::VehicleBatch>, msg::Vehicle>(
      {"lat", "lon", "vn", "ve", "course", "speed"},
      [](const model::VehicleState& v) { return V{v.lat, v.lon, v.vn, v.ve, v.course, v.speed}; });
  expect_table<gd::BatchTraits<msg::InstrumentsBatch>, msg::Instruments>(
      {"speed", "lat"}, [](const model::Instruments& i) { return V{i.speed, i.lat}; });
  expect_table<gd::TopicTraits<msg::Measurement>, msg::Measurement>(
      {"beta", "gamma", "psi_plus_alpha"}, [](const model::Measurement& x) { return V{x.beta, x.gamma, x.psi_plus_alpha}; });
  expect_table<gd::TopicTraits<msg::Torques>, msg::Torques>(
      {"m_zeta", "m_xstar", "m_z", "m_y1"}, [](const model::Torques& t) { return V{t.m_zeta, t.m_xstar, t.m_z, t.m_y1}; });
  expect_table<gd::BatchTraits<msg::RecordBatch>, msg::Record>(
      {"vehicle_lat", "vehicle_lon", "vehicle_vn", "vehicle_ve", "vehicle_course", "vehicle_speed", "truth_alpha",
       "truth_beta", "truth_gamma", "truth_delta", "measured_beta", "measured_gamma", "measured_psi_plus_alpha",
       "torque_m_zeta", "torque_m_xstar", "torque_m_z", "torque_m_y1"},
      [](const gd::StepRecord& r) {
        return V{r.vehicle.lat,   r.vehicle.lon,         r.vehicle.vn,     r.vehicle.ve,     r.vehicle.course,
                 r.vehicle.speed, r.truth.alpha,         r.truth.beta,     r.truth.gamma,    r.truth.delta,
                 r.measured.beta, r.measured.gamma,      r.measured.psi_plus_alpha,          r.torques.m_zeta,
                 r.torques.m_xstar, r.torques.m_z,       r.torques.m_y1};
      });
}

// The run's stability certificate: (2.19) at one point, tied to the paper, and its tracker.
// The point evaluation is checked two ways that do not use Section2's formulas: the
// paper's (2.16) typed out here from (2.1), (2.5), (2.10), and the quadratic form built from
// the variational system (1.7) of the model library through the transform (2.11).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "gyrocosim/config/json.hpp"
#include "gyrocosim/config/scenario.hpp"
#include "gyrocosim/model/variational.hpp"
#include "gyrocosim/stability/certificate.hpp"

namespace gs = gyrocosim::stability;
namespace gm = gyrocosim::model;
namespace gc = gyrocosim::config;

namespace {

constexpr double kDeg = 0.017453292519943295;

// Section 4: K/H = 3.6, mu = 0.005, H/Xi = 1, kappa/Xi = 0.0016, sigma = 0.04, s = 4e-5.
std::string scenario_yaml(const std::string& law = "roitenberg1965", double kappa = 0.0016) {
  const std::string gyro = law == "single_rotor"
                               ? "{model: single_rotor, B: 0.5}"
                               : "{model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: " +
                                     std::to_string(kappa) + "}";
  return "name: cert\ngyrosphere: " + gyro + "\n"
         "correction: {law: " + law + ", K: 3.6, mu: 0.005, sigma: 0.04" +
         (law == "plugin" ? ", path: /nonexistent.so" : "") + "}\n";
}

gc::Scenario scenario(const std::string& yaml) {
  return gc::parse_scenario(yaml, "cert.yaml", gc::kGyrosphere | gc::kCorrection);
}

gs::Section2 paper_model() {
  const gc::Scenario s = scenario(scenario_yaml());
  return gs::Section2(s.gyrosphere.params, s.correction.gains, s.earth, s.stability.s, s.gyrosphere.model);
}

// (2.19) from the paper's printed formulas, independently of Section2.
gs::Conditions219 paper_conditions(double phi, double vn, double ve) {
  const double U = 7.292115e-5, R = 6.371e6;
  const double H = 1.0, Xi = 1.0, K = 3.6, mu = 0.005, sigma = 0.04, kappa = 0.0016, s = 4e-5;
  // (2.1)
  const double f1 = (vn / R) * std::tan(phi), f2 = U * std::cos(phi);
  const double F3 = (H / Xi) * (U * std::cos(phi) + ve / R);
  // (2.5), (2.10)
  const double e1 = -mu * K / (2 * H), w1 = std::sqrt(s * K / H - e1 * e1);
  const double e2 = -sigma * K / (2 * Xi), w2 = std::sqrt(kappa * K / (Xi * Xi) - e2 * e2);
  // (2.16)
  const double a11 = -(e1 + f1 + (e1 * H / K) * f2);
  const double a12 = 0.5 * ((e1 / w1) * f1 - (H / (w1 * K)) * (w1 * w1 - e1 * e1) * f2 - (K / (w1 * H)) * (s - f2));
  const double a22 = -e1 * (1 - (H / K) * f2);
  const double a33 = -e2, a44 = -e2, a34 = (K / (2 * w2 * Xi)) * F3;
  // (2.19)
  return {a11, a11 * a22 - a12 * a12, a33, a33 * a44 - a34 * a34};
}

// The form from (1.7): V' of (2.14) is -x^T sym(P A_x) x with A_x = T^-1 A_(1.7) T, T of (2.11);
// its upper 2x2 block gives a11, a12, a22 and its lower 2x2 block over p gives a33*, a34*, a44*.
gs::Conditions219 conditions_from_17(const gs::Section2& m, double phi, double vn, double ve) {
  const Eigen::Matrix4d a17 = gm::variational_matrix(m.gyro(), m.earth(), m.gains(), phi, vn, ve);
  const Eigen::Matrix4d T = m.transform_211();
  const Eigen::Matrix4d ax = T.inverse() * a17 * T;
  const Eigen::Matrix4d a = -0.5 * (ax + ax.transpose());
  return {a(0, 0), a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1), a(2, 2), a(2, 2) * a(3, 3) - a(2, 3) * a(2, 3)};
}

struct Point {
  double phi, vn, ve;
};

// Inside the section-4 box, at its corners, and outside it in each direction.
const Point kPoints[] = {{0, 0, 0},           {62 * kDeg, 250, 40},     {-85 * kDeg, -600, -600},
                         {85 * kDeg, 600, 600}, {86 * kDeg, 600, 0},     {89.5 * kDeg, 600, 0},
                         {0, 0, 6000},        {-30 * kDeg, -700, -7000}, {45 * kDeg, -900, 300}};

void expect_close(const gs::Conditions219& got, const gs::Conditions219& want, const char* what, const Point& p) {
  const char* names[] = {"a11", "Delta", "a33*", "Delta*"};
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(got[j], want[j], 1e-9 * std::fabs(want[j]) + 1e-18)
        << what << ": " << names[j] << " at phi " << p.phi / kDeg << " deg, v_N " << p.vn << ", v_E " << p.ve;
  }
}

}  // namespace

TEST(PointConditions, EachQuantityIsThePapers216And219) {
  const gs::Section2 m = paper_model();
  for (const Point& p : kPoints) {
    const gs::PointConditions got = gs::evaluate_point(m, p.phi, p.vn, p.ve);
    expect_close(got.q, paper_conditions(p.phi, p.vn, p.ve), "(2.16)-(2.19) as printed", p);
    expect_close(got.q, conditions_from_17(m, p.phi, p.vn, p.ve), "the form of (2.14) along (1.7)", p);
  }
}

// At rest on the equator the conditions have a closed form: f1 = F1 = F2 = 0, f2 = U, F3 = U.
TEST(PointConditions, ClosedFormAtRestOnTheEquator) {
  const double U = 7.292115e-5, K = 3.6, e1 = -0.009, w1 = std::sqrt(4e-5 * K - e1 * e1), w2 = 0.024;
  const gs::PointConditions p = gs::evaluate_point(paper_model(), 0.0, 0.0, 0.0);
  const double a11 = -e1 * (1 + U / K), a22 = -e1 * (1 - U / K);
  const double a12 = 0.5 * (-(1 / (w1 * K)) * (w1 * w1 - e1 * e1) * U - (K / w1) * (4e-5 - U));
  const double a34 = K / (2 * w2) * U;
  EXPECT_DOUBLE_EQ(p.q[gs::kA11], a11);
  EXPECT_NEAR(p.q[gs::kDelta], a11 * a22 - a12 * a12, 1e-15);
  EXPECT_DOUBLE_EQ(p.q[gs::kA33Star], 0.072);  // sigma K / (2 Xi)
  EXPECT_NEAR(p.q[gs::kDeltaStar], 0.072 * 0.072 - a34 * a34, 1e-15);
  EXPECT_GT(p.q[gs::kDelta], 0.0);
  EXPECT_TRUE(p.holds);
}

// Each condition fails where section 4's box ends, and the verdict is the conjunction.
TEST(PointConditions, VerdictFailsWithEachCondition) {
  const gs::Section2 m = paper_model();
  // Flying north near the pole: f1 = (v_N/R) tan(phi) grows until Delta, then a11, fails.
  gs::PointConditions p = gs::evaluate_point(m, 86 * kDeg, 600, 0);
  EXPECT_GT(p.q[gs::kA11], 0.0);
  EXPECT_LT(p.q[gs::kDelta], 0.0);
  EXPECT_FALSE(p.holds);
  p = gs::evaluate_point(m, 89.5 * kDeg, 600, 0);
  EXPECT_LT(p.q[gs::kA11], 0.0);
  EXPECT_FALSE(p.holds);
  // Flying south there: f1 < 0 helps a11, and the point holds.
  EXPECT_TRUE(gs::evaluate_point(m, 86 * kDeg, -600, 0).holds);
  // Eastward beyond ~5652 m/s: F3 makes a34* too large, Delta* fails, the rest hold.
  p = gs::evaluate_point(m, 0, 0, 6000);
  EXPECT_GT(p.q[gs::kA11], 0.0);
  EXPECT_GT(p.q[gs::kDelta], 0.0);
  EXPECT_LT(p.q[gs::kDeltaStar], 0.0);
  EXPECT_FALSE(p.holds);
  EXPECT_TRUE(gs::evaluate_point(m, 0, 0, 5600).holds);
  // a33* = -eps2 = sigma K / (2 Xi): sigma = 0 gives 0, which is not > 0.
  const gc::Scenario s = scenario(scenario_yaml());
  gm::LawGains gains = s.correction.gains;
  gains.sigma = 0.0;
  const gs::Section2 no_sigma(s.gyrosphere.params, gains, s.earth, s.stability.s, s.gyrosphere.model);
  p = gs::evaluate_point(no_sigma, 0, 0, 0);
  EXPECT_EQ(p.q[gs::kA33Star], 0.0);
  EXPECT_FALSE(p.holds);
}

TEST(PointConditions, SingleRotorHasTwoConditions) {
  const gc::Scenario s = scenario(scenario_yaml("single_rotor"));
  const gs::Section2 m(s.gyrosphere.params, s.correction.gains, s.earth, s.stability.s, s.gyrosphere.model);
  const gs::PointConditions p = gs::evaluate_point(m, 40 * kDeg, 10, 5);
  EXPECT_TRUE(p.holds);
  EXPECT_EQ(p.q[gs::kA33Star], 0.0);  // not part of (3.3), and not of the verdict
  EXPECT_EQ(p.q[gs::kDeltaStar], 0.0);
  EXPECT_EQ(p.q[gs::kA11], m.conditions(40 * kDeg, 10, 5)[gs::kA11]);
}

TEST(Coverage, OnlyTheLawsOfSections2And3) {
  EXPECT_EQ(gs::section2_not_covered("roitenberg1965", gm::GyroModel::two_rotor), "");
  EXPECT_EQ(gs::section2_not_covered("single_rotor", gm::GyroModel::single_rotor), "");
  EXPECT_NE(gs::section2_not_covered("speed_uncorrected", gm::GyroModel::two_rotor), "");
  EXPECT_NE(gs::section2_not_covered("plugin", gm::GyroModel::two_rotor), "");
  EXPECT_EQ(gs::section2_not_covered("roitenberg1965", gm::GyroModel::single_rotor), "");  // section 3
  EXPECT_NE(gs::section2_not_covered("single_rotor", gm::GyroModel::two_rotor), "");
}

namespace {
gm::VehicleState at(double phi_deg, double vn, double ve) {
  gm::VehicleState v;
  v.lat = phi_deg * kDeg;
  v.vn = vn;
  v.ve = ve;
  return v;
}
}  // namespace

TEST(CertificateTracker, InsideAtEveryStep) {
  gs::CertificateTracker tracker(scenario(scenario_yaml()));
  const gs::Section2 m = paper_model();
  const gm::VehicleState steps[] = {at(10, 100, 0), at(60, 600, 600), at(-85, -600, -600), at(0, 0, 0)};
  gs::Conditions219 least;
  least.fill(std::numeric_limits<double>::infinity());
  for (int k = 0; k < 4; ++k) {
    tracker.add(0.5 * k, steps[k]);
    const auto q = m.conditions(steps[k].lat, steps[k].vn, steps[k].ve);
    for (int j = 0; j < 4; ++j) least[j] = std::min(least[j], q[j]);
  }
  const gs::Certificate& c = tracker.certificate();
  EXPECT_TRUE(c.applies);
  EXPECT_TRUE(c.holds_at_every_step);
  EXPECT_EQ(c.steps_evaluated, 4);
  EXPECT_EQ(c.steps_outside, 0);
  EXPECT_FALSE(c.first_outside_t_s);
  EXPECT_TRUE(c.outside.empty());
  ASSERT_TRUE(c.min_margin);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(c.min_margin->value[j], least[j]) << j;
  // The tightest as a rate is sqrt(Delta) (3.4e-6 -> 1.8e-3 1/s, below a11's 7.9e-3), at the
  // box corner of step 2.
  EXPECT_EQ(c.min_margin->at_t_s, 1.0);
}

TEST(CertificateTracker, CountsStepsAndIntervalsOutside) {
  gs::CertificateTracker tracker(scenario(scenario_yaml()));
  const gm::VehicleState in = at(60, 300, 0), polar = at(86, 600, 0), fast_east = at(0, 0, 6000);
  const gm::VehicleState seq[] = {in, polar, polar, in, fast_east, in};
  for (int k = 0; k < 6; ++k) tracker.add(0.1 * k, seq[k]);
  const gs::Certificate& c = tracker.certificate();
  EXPECT_TRUE(c.applies);
  EXPECT_FALSE(c.holds_at_every_step);
  EXPECT_EQ(c.steps_outside, 3);
  ASSERT_TRUE(c.first_outside_t_s);
  EXPECT_EQ(*c.first_outside_t_s, 0.1);
  ASSERT_EQ(c.outside.size(), 2u);
  EXPECT_EQ(c.intervals_outside, 2);
  EXPECT_EQ(c.outside[0].from_t_s, 0.1);
  EXPECT_EQ(c.outside[0].to_t_s, 0.1 * 2);
  EXPECT_EQ(c.outside[0].steps, 2);
  EXPECT_EQ(c.outside[1].from_t_s, 0.1 * 4);
  EXPECT_EQ(c.outside[1].to_t_s, 0.1 * 4);
  EXPECT_EQ(c.outside[1].steps, 1);
  ASSERT_TRUE(c.min_margin);
  EXPECT_LT(c.min_margin->value[gs::kDelta], 0.0);
  EXPECT_LT(c.min_margin->value[gs::kDeltaStar], 0.0);
  // Compared as rates, Delta* at 6000 m/s east is the more negative: at_t_s is its step.
  const gs::Section2 m = paper_model();
  const double d = m.conditions(polar.lat, polar.vn, polar.ve)[gs::kDelta];
  const double ds = m.conditions(fast_east.lat, fast_east.vn, fast_east.ve)[gs::kDeltaStar];
  ASSERT_LT(-std::sqrt(-ds), -std::sqrt(-d));
  EXPECT_EQ(c.min_margin->at_t_s, 0.1 * 4);
}

TEST(CertificateTracker, KeepsTheFirstIntervalsAndCountsAll) {
  gs::CertificateTracker tracker(scenario(scenario_yaml()));
  const std::size_t n = gs::CertificateTracker::kMaxIntervals + 5;
  for (std::size_t k = 0; k < 2 * n; ++k) tracker.add(static_cast<double>(k), k % 2 ? at(86, 600, 0) : at(0, 0, 0));
  const gs::Certificate& c = tracker.certificate();
  EXPECT_EQ(c.intervals_outside, static_cast<std::int64_t>(n));
  ASSERT_EQ(c.outside.size(), gs::CertificateTracker::kMaxIntervals);
  EXPECT_EQ(c.steps_outside, static_cast<std::int64_t>(n));
  EXPECT_EQ(c.outside.back().from_t_s, 2.0 * gs::CertificateTracker::kMaxIntervals - 1);
}

TEST(CertificateTracker, DoesNotApplyToOtherLawsOrWithoutTheConstruction) {
  for (const std::string law : {"speed_uncorrected", "plugin"}) {
    gs::CertificateTracker tracker(scenario(scenario_yaml(law)));
    tracker.add(0.0, at(0, 0, 0));
    const gs::Certificate& c = tracker.certificate();
    EXPECT_FALSE(c.applies) << law;
    EXPECT_FALSE(c.holds_at_every_step) << law;
    EXPECT_EQ(c.steps_evaluated, 0) << law;
    EXPECT_NE(c.not_covered.find(law), std::string::npos) << c.not_covered;
    EXPECT_EQ(gs::certificate_json(c),
              "{\"applies\": false, \"holds_at_every_step\": false, \"steps_outside\": null, "
              "\"first_outside_t_s\": null, \"min_margin\": null}");
  }
  // kappa <= sigma^2 K / 4 = 0.00144: the roots (2.10) are real, no Lyapunov function (2.14).
  gs::CertificateTracker tracker(scenario(scenario_yaml("roitenberg1965", 0.0014)));
  EXPECT_FALSE(tracker.certificate().applies);
  EXPECT_NE(tracker.certificate().not_covered.find("gyrosphere.kappa"), std::string::npos);
}

TEST(CertificateTracker, JsonAsSummaryJsonWritesIt) {
  gs::CertificateTracker none(scenario(scenario_yaml()));
  EXPECT_EQ(gs::certificate_json(none.certificate()),
            "{\"applies\": true, \"holds_at_every_step\": false, \"steps_outside\": 0, "
            "\"first_outside_t_s\": null, \"min_margin\": null}");

  gs::CertificateTracker two(scenario(scenario_yaml()));
  two.add(0.0, at(0, 0, 0));
  two.add(0.25, at(0, 0, 6000));
  const auto q0 = paper_model().conditions(0, 0, 0), q1 = paper_model().conditions(0, 0, 6000);
  const auto num = [](double x) { return gc::json_number(x); };
  EXPECT_EQ(gs::certificate_json(two.certificate()),
            "{\"applies\": true, \"holds_at_every_step\": false, \"steps_outside\": 1, \"first_outside_t_s\": 0.25, "
            "\"min_margin\": {\"a11\": " + num(std::min(q0[0], q1[0])) + ", \"delta\": " + num(std::min(q0[1], q1[1])) +
                ", \"a33_star\": " + num(q1[2]) + ", \"delta_star\": " + num(q1[3]) + ", \"at_t_s\": 0.25}}");

  gs::CertificateTracker single(scenario(scenario_yaml("single_rotor")));
  single.add(0.0, at(40, 10, 0));
  const std::string text = gs::certificate_json(single.certificate());
  EXPECT_NE(text.find("\"holds_at_every_step\": true"), std::string::npos) << text;
  EXPECT_NE(text.find("\"a33_star\": null, \"delta_star\": null"), std::string::npos) << text;
}

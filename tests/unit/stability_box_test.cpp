// Section 4: the conditions (2.19) over the box, the box search itself, and the derived limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gyrocosim/model/variational.hpp"
#include "gyrocosim/stability/box_analysis.hpp"

namespace gs = gyrocosim::stability;
namespace gm = gyrocosim::model;

namespace {

constexpr double kDeg = 0.017453292519943295;

gs::Section2 paper_model(double s = 4.0e-5) {
  gm::GyroParams gyro;
  gyro.B = 0.70710678118654752;
  gyro.epsilon = 45.0 * kDeg;
  gyro.kappa = 0.0016;
  return gs::Section2(gyro, gm::LawGains{3.6, 0.005, 0.04}, gm::EarthParams{}, s, gm::GyroModel::two_rotor);
}

const gs::Box kPaperBox{85.0 * kDeg, 600.0, 600.0};

bool all_hold(const gs::Conditions219& q, int count) {
  for (int j = 0; j < count; ++j) {
    if (!(q[static_cast<std::size_t>(j)] > 0.0)) return false;
  }
  return true;
}

bool inside(const gs::BoxPoint& p, const gs::Box& b) {
  return std::abs(p.phi) <= b.phi_max && std::abs(p.vn) <= b.vn_max && std::abs(p.ve) <= b.ve_max;
}

// An independent dense grid (no refinement), for checking the search's minima from above.
gs::Conditions219 dense_minima(const gs::Section2& m, const gs::Box& b, int n) {
  gs::Conditions219 best;
  best.fill(HUGE_VAL);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const double phi = b.phi_max * (2.0 * i / (n - 1) - 1.0);
        const double vn = b.vn_max * (2.0 * j / (n - 1) - 1.0);
        const double ve = b.ve_max * (2.0 * k / (n - 1) - 1.0);
        const gs::Conditions219 q = m.conditions(phi, vn, ve);
        for (std::size_t c = 0; c < 4; ++c) best[c] = std::min(best[c], q[c]);
      }
    }
  }
  return best;
}

}  // namespace

TEST(Section4, ConditionsHoldAtPointsOfThePaperBox) {
  const gs::Section2 m = paper_model();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 5000; ++n) {
    const double phi = kPaperBox.phi_max * u(rng), vn = kPaperBox.vn_max * u(rng), ve = kPaperBox.ve_max * u(rng);
    EXPECT_TRUE(all_hold(m.conditions(phi, vn, ve), 4)) << phi / kDeg << " " << vn << " " << ve;
  }
  for (const double sp : {-1.0, 1.0}) {
    for (const double sn : {-1.0, 1.0}) {
      for (const double se : {-1.0, 1.0}) {
        EXPECT_TRUE(all_hold(m.conditions(sp * kPaperBox.phi_max, sn * 600.0, se * 600.0), 4));
      }
    }
  }
  EXPECT_TRUE(gs::conditions_hold(m, kPaperBox));
}

TEST(Section4, ConditionsFailOutsideALargerBox) {
  const gs::Section2 m = paper_model();
  // a11 = -eps1 (1 + (H/K) U cos phi) - (v_N/R) tan phi < 0 once v_N tan phi > 0.009 R (1 + ...).
  EXPECT_LT(m.conditions(89.5 * kDeg, 600.0, 0.0)[gs::kA11], 0.0);
  EXPECT_FALSE(gs::conditions_hold(m, gs::Box{89.5 * kDeg, 600.0, 600.0}));
  EXPECT_FALSE(gs::conditions_hold(m, gs::Box{85.0 * kDeg, 3000.0, 600.0}));
}

TEST(BoxSearch, FindsInteriorAndCornerMinima) {
  const gs::Box box{1.0, 500.0, 300.0};
  const auto bowl = [](const gs::BoxPoint& p) {
    return std::pow(p.phi - 0.3137, 2) + std::pow((p.vn + 123.4) / 100.0, 2) + std::pow((p.ve - 17.0) / 50.0, 2) - 2.0;
  };
  const gs::Extremum e = gs::minimize_over_box(bowl, box);
  EXPECT_NEAR(e.value, -2.0, 1e-12);
  EXPECT_NEAR(e.at.phi, 0.3137, 1e-5);
  EXPECT_NEAR(e.at.vn, -123.4, 1e-3);
  EXPECT_NEAR(e.at.ve, 17.0, 1e-3);
  // Linear: the minimum is a corner.
  const auto plane = [](const gs::BoxPoint& p) { return p.phi - 0.01 * p.vn + 0.02 * p.ve; };
  const gs::Extremum c = gs::minimize_over_box(plane, box);
  EXPECT_DOUBLE_EQ(c.at.phi, -1.0);
  EXPECT_DOUBLE_EQ(c.at.vn, 500.0);
  EXPECT_DOUBLE_EQ(c.at.ve, -300.0);
  // Two wells, the deeper one off the grid's best point: the refinement of several starts finds it.
  const auto wells = [](const gs::BoxPoint& p) {
    const double a = std::pow(p.phi + 0.5, 2) + std::pow(p.vn / 500.0 + 0.5, 2) - 1.0;
    const double b = 40.0 * (std::pow(p.phi - 0.61, 2) + std::pow(p.vn / 500.0 - 0.47, 2)) - 1.001;
    return std::min(a, b) + std::pow(p.ve / 300.0, 2);
  };
  const gs::Extremum w = gs::minimize_over_box(wells, box);
  EXPECT_NEAR(w.value, -1.001, 1e-9);
  EXPECT_NEAR(w.at.phi, 0.61, 1e-4);
}

TEST(Section4, MinimaAreAttainedAndNotAboveADenseGrid) {
  const gs::Section2 m = paper_model();
  for (const gs::Box& box : {kPaperBox, gs::Box{60.0 * kDeg, 1500.0, 200.0}, gs::Box{88.0 * kDeg, 900.0, 3000.0}}) {
    const std::vector<gs::Extremum> minima = gs::condition_minima(m, box);
    ASSERT_EQ(minima.size(), 4u);
    const gs::Conditions219 dense = dense_minima(m, box, 61);
    for (std::size_t c = 0; c < 4; ++c) {
      const gs::Extremum& e = minima[c];
      EXPECT_TRUE(inside(e.at, box));
      EXPECT_EQ(e.value, m.conditions(e.at.phi, e.at.vn, e.at.ve)[c]) << "the reported value is attained";
      EXPECT_LE(e.value, dense[c] + 1e-15 * std::abs(dense[c])) << "quantity " << c;
    }
  }
}

TEST(Section4, LargestBoxIsTheEdgeOfAdmissibility) {
  const gs::Section2 m = paper_model();
  const gs::BoxLimit phi = gs::largest_box(m, kPaperBox, gs::BoxAxis::phi);
  ASSERT_TRUE(phi.value.has_value());
  EXPECT_FALSE(phi.at_cap);
  EXPECT_GE(*phi.value, kPaperBox.phi_max) << "the paper's claim: the box up to 85 deg is admissible";
  gs::Box b = kPaperBox;
  b.phi_max = *phi.value;
  EXPECT_TRUE(gs::conditions_hold(m, b));
  b.phi_max = *phi.value + 1e-4;
  EXPECT_FALSE(gs::conditions_hold(m, b));
  // Independent of the box search: a dense grid of a slightly larger box has a failing point.
  const gs::Box outer{*phi.value + 0.01 * kDeg, kPaperBox.vn_max, kPaperBox.ve_max};
  EXPECT_FALSE(all_hold(dense_minima(m, outer, 81), 4));

  for (const gs::BoxAxis axis : {gs::BoxAxis::vn, gs::BoxAxis::ve}) {
    const gs::BoxLimit v = gs::largest_box(m, kPaperBox, axis);
    ASSERT_TRUE(v.value.has_value());
    EXPECT_GE(*v.value, 600.0);
    gs::Box c = kPaperBox;
    double& size = axis == gs::BoxAxis::vn ? c.vn_max : c.ve_max;
    size = *v.value;
    EXPECT_TRUE(gs::conditions_hold(m, c));
    if (!v.at_cap) {
      size = *v.value * (1.0 + 1e-6) + 1e-3;
      EXPECT_FALSE(gs::conditions_hold(m, c));
    }
  }
}

TEST(Section4, SmallestPMakesTheLastInequalityHoldOverTheBox) {
  const gs::Section2 m = paper_model();
  const std::optional<gs::Extremum> p = gs::smallest_p(m, kPaperBox);
  ASSERT_TRUE(p.has_value());
  ASSERT_GT(p->value, 0.0);
  // At the reported worst point the inequality is tight at p_min ...
  const gs::LyapunovForm216 a = m.form_216(p->at.phi, p->at.vn, p->at.ve);
  EXPECT_LT(gs::Section2::last_inequality_218(a, p->value * (1.0 - 1e-6)), 0.0);
  // ... and everywhere on an independent grid it holds just above it.
  const int n = 41;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const double phi = kPaperBox.phi_max * (2.0 * i / (n - 1) - 1.0);
        const double vn = 600.0 * (2.0 * j / (n - 1) - 1.0), ve = 600.0 * (2.0 * k / (n - 1) - 1.0);
        ASSERT_GT(gs::Section2::last_inequality_218(m.form_216(phi, vn, ve), p->value * (1.0 + 1e-9)), 0.0)
            << phi / kDeg << " " << vn << " " << ve;
      }
    }
  }
}

TEST(Section4, AdmissibleSIntervalIsTight) {
  const gs::Section2 m = paper_model();
  const std::optional<gs::SInterval> s = gs::admissible_s(m, kPaperBox);
  ASSERT_TRUE(s.has_value());
  EXPECT_FALSE(s->hi_at_cap);
  EXPECT_EQ(s->runs, 1);
  EXPECT_LT(s->lo, 4.0e-5);
  EXPECT_GT(s->hi, 4.0e-5);
  EXPECT_GT(s->lo, 2.25e-5) << "inside (2.6)";
  EXPECT_TRUE(gs::conditions_hold(paper_model(s->lo), kPaperBox));
  EXPECT_TRUE(gs::conditions_hold(paper_model(s->hi), kPaperBox));
  EXPECT_FALSE(gs::conditions_hold(paper_model(s->lo * (1.0 - 1e-5)), kPaperBox));
  EXPECT_FALSE(gs::conditions_hold(paper_model(s->hi * (1.0 + 1e-5)), kPaperBox));
}

TEST(Section4, MaxRealEigenvalueIsNotBelowADenseGrid) {
  const gs::Section2 m = paper_model();
  const gs::Extremum e = gs::max_real_eigenvalue(m, kPaperBox);
  EXPECT_TRUE(inside(e.at, kPaperBox));
  double dense = -HUGE_VAL;
  const int n = 21;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const double phi = kPaperBox.phi_max * (2.0 * i / (n - 1) - 1.0);
        const double vn = 600.0 * (2.0 * j / (n - 1) - 1.0), ve = 600.0 * (2.0 * k / (n - 1) - 1.0);
        const Eigen::Matrix4d a = gm::variational_matrix(m.gyro(), m.earth(), m.gains(), phi, vn, ve);
        const Eigen::EigenSolver<Eigen::Matrix4d> solver(a, /*computeEigenvectors=*/false);
        ASSERT_EQ(solver.info(), Eigen::Success);
        const Eigen::Vector4cd ev = solver.eigenvalues();
        for (int l = 0; l < 4; ++l) dense = std::max(dense, ev(l).real());
      }
    }
  }
  EXPECT_GE(e.value, dense);
  EXPECT_LE(e.value, dense + 1e-3 * std::abs(dense));
  // Sufficient conditions hold, so the frozen system is stable at every point.
  EXPECT_LT(e.value, 0.0);
}

TEST(Section4, AnalysisIsDeterministic) {
  const gs::Section2 m = paper_model();
  const gs::BoxReport a = gs::analyse_box(m, kPaperBox), b = gs::analyse_box(m, kPaperBox);
  ASSERT_EQ(a.minima.size(), b.minima.size());
  for (std::size_t c = 0; c < a.minima.size(); ++c) {
    EXPECT_EQ(a.minima[c].value, b.minima[c].value);
    EXPECT_EQ(a.minima[c].at.phi, b.minima[c].at.phi);
  }
  EXPECT_EQ(*a.max_phi.value, *b.max_phi.value);
  EXPECT_EQ(a.p_min->value, b.p_min->value);
  EXPECT_EQ(a.s_interval->lo, b.s_interval->lo);
  EXPECT_EQ(a.max_real_eig.value, b.max_real_eig.value);
  EXPECT_TRUE(a.holds);
}

TEST(Section3, SingleRotorChecksOnlyA11AndDelta) {
  gm::GyroParams gyro;
  gyro.B = 0.5;  // H = 2B = 1
  gyro.epsilon = 0.0;
  gyro.kappa = 0.0;
  const gs::Section2 m(gyro, gm::LawGains{3.6, 0.005, 0.04}, gm::EarthParams{}, 4.0e-5, gm::GyroModel::single_rotor);
  const std::vector<gs::Extremum> minima = gs::condition_minima(m, kPaperBox);
  ASSERT_EQ(minima.size(), 2u);
  // Same H, K, mu, s as the paper: the same a11 and Delta as the two-rotor gyrosphere.
  const std::vector<gs::Extremum> two = gs::condition_minima(paper_model(), kPaperBox);
  EXPECT_NEAR(minima[0].value, two[0].value, 1e-15);
  EXPECT_NEAR(minima[1].value, two[1].value, 1e-18);
  EXPECT_FALSE(gs::smallest_p(m, kPaperBox).has_value());
  const gs::Extremum e = gs::max_real_eigenvalue(m, kPaperBox);
  EXPECT_LT(e.value, 0.0);
}

TEST(Section4, LargestVeMatchesTheClosedFormOfDeltaStar) {
  // Delta* = eps2^2 - (K F3 / (2 omega2 Xi))^2 > 0 <=> |F3| < 2 omega2 Xi |eps2| / K = 9.6e-4 1/s;
  // F3 = (H/Xi)(U cos phi + v_E/R) is largest at phi = 0, so v_Em = R (9.6e-4 - U). a11 and Delta
  // do not depend on v_E, so this is the whole limit.
  const gs::Section2 m = paper_model();
  const gs::BoxLimit ve = gs::largest_box(m, kPaperBox, gs::BoxAxis::ve);
  ASSERT_TRUE(ve.value.has_value());
  EXPECT_FALSE(ve.at_cap);
  const gm::EarthParams earth;
  EXPECT_NEAR(*ve.value, earth.radius * (2.0 * 0.024 * 0.072 / 3.6 - earth.rotation_rate), 1e-3);
}

TEST(Section4, LargestBoxReportsTheCapAndNone) {
  const gs::Section2 m = paper_model();
  // On the equator v_N enters only through f1 = (v_N/R) tan phi = 0: no limit below the cap.
  const gs::BoxLimit vn = gs::largest_box(m, gs::Box{0.0, 0.0, 100.0}, gs::BoxAxis::vn);
  ASSERT_TRUE(vn.value.has_value());
  EXPECT_TRUE(vn.at_cap);
  EXPECT_EQ(*vn.value, gs::kSpeedCap);
  // v_E beyond the Delta* limit (5651.6 m/s) already in the box: nothing is admissible along v_N.
  EXPECT_FALSE(gs::largest_box(m, gs::Box{10.0 * kDeg, 0.0, 6000.0}, gs::BoxAxis::vn).value.has_value());
  // Near the pole at v = 0, f2 -> 0 and Delta -> eps1^2 - (K s/(2 omega1 H))^2 =
  // -(sK/H - 2 eps1^2)^2 / (4 omega1^2) <= 0 for every s: phi_m never reaches the cap.
  const gs::BoxLimit phi = gs::largest_box(m, gs::Box{0.0, 0.0, 0.0}, gs::BoxAxis::phi);
  ASSERT_TRUE(phi.value.has_value());
  EXPECT_FALSE(phi.at_cap);
  EXPECT_LT(m.conditions(89.9 * kDeg, 0.0, 0.0)[gs::kDelta], 0.0);
  EXPECT_GT(m.conditions(*phi.value, 0.0, 0.0)[gs::kDelta], 0.0);
}

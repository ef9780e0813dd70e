// The CVODE plant: accuracy against an independent RK4, the singularities, the failure
// paths and determinism.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "gyrocosim/model/gyrosphere.hpp"
#include "gyrocosim/model/plant.hpp"

namespace {

using namespace gyrocosim::model;

constexpr double kPi = 3.14159265358979323846;

// The plant's state (alpha, beta, gamma, delta, phi) with torques and velocity held.
using State = std::array<double, 5>;

State derivative(GyroModel model, const GyroParams& gyro, const EarthParams& earth, const State& y,
                 const VehicleState& v, const Torques& m) {
  const GyroAngles x{y[0], y[1], y[2], y[3]};
  const GyroRates r = model == GyroModel::two_rotor ? two_rotor_rates(gyro, earth, x, y[4], v.vn, v.ve, m)
                                                    : single_rotor_rates(gyro, earth, x, y[4], v.vn, v.ve, m);
  return {r.alpha, r.beta, r.gamma, r.delta, v.vn / earth.radius};
}

// Classical RK4 with a tiny fixed step: error ~ (h/T)^4 with h = 1e-5 s.
State rk4(GyroModel model, const GyroParams& gyro, const EarthParams& earth, State y, const VehicleState& v,
          const Torques& m, double dt) {
  const int n = 10000;
  const double h = dt / n;
  auto axpy = [](const State& a, double s, const State& b) {
    State out;
    for (int i = 0; i < 5; ++i) out[i] = a[i] + s * b[i];
    return out;
  };
  for (int i = 0; i < n; ++i) {
    const State k1 = derivative(model, gyro, earth, y, v, m);
    const State k2 = derivative(model, gyro, earth, axpy(y, h / 2, k1), v, m);
    const State k3 = derivative(model, gyro, earth, axpy(y, h / 2, k2), v, m);
    const State k4 = derivative(model, gyro, earth, axpy(y, h, k3), v, m);
    for (int j = 0; j < 5; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return y;
}

struct Step {
  VehicleState motion;
  Torques torques;
};

// Large torques and fast motion so that every state moves by a sizeable amount per step.
void expect_plant_matches_rk4(GyroModel model, const GyroParams& gyro, std::uint64_t seed,
                              const SolverConfig& solver = SolverConfig{}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const EarthParams earth;
  const GyroAngles initial = model == GyroModel::two_rotor ? GyroAngles{0.4, -0.3, 0.2, 0.1} : GyroAngles{0.4, -0.3, 0, 0};
  const auto plant = make_plant(model, gyro, earth, initial, solver);
  State reference{initial.alpha, initial.beta, initial.gamma, initial.delta, 0.0};
  const double dt = 0.1;
  for (int k = 0; k < 5; ++k) {
    Step s;
    s.motion.lat = 0.9 + 0.1 * u(rng);
    s.motion.vn = 600 * u(rng);
    s.motion.ve = 600 * u(rng);
    s.torques = Torques{0.5 * u(rng), 0.5 * u(rng), model == GyroModel::two_rotor ? 0.3 * u(rng) : 0.0,
                        model == GyroModel::two_rotor ? 0.3 * u(rng) : 0.0};
    reference[4] = s.motion.lat;
    const State before = reference;
    reference = rk4(model, gyro, earth, reference, s.motion, s.torques, dt);
    plant->advance(s.motion, s.torques, dt);
    const GyroAngles& x = plant->state();
    const double got[] = {x.alpha, x.beta, x.gamma, x.delta};
    for (int i = 0; i < 4; ++i) {
      // rtol 1e-10 per internal step over a handful of steps: a few 1e-10 of the motion.
      EXPECT_NEAR(got[i], reference[i], 1e-9 * (1.0 + std::fabs(reference[i] - before[i]))) << "step " << k << " state " << i;
    }
    if (model == GyroModel::two_rotor) {
      EXPECT_GT(std::fabs(reference[3] - before[3]), 1e-3) << "step " << k;  // delta really moved
    } else {
      EXPECT_EQ(x.gamma, 0.0);
      EXPECT_EQ(x.delta, 0.0);
    }
    EXPECT_GT(std::fabs(reference[0] - before[0]) + std::fabs(reference[1] - before[1]), 1e-3) << "step " << k;
  }
}

TEST(Plant, TwoRotorCvodeMatchesIndependentRk4) { expect_plant_matches_rk4(GyroModel::two_rotor, GyroParams{}, 7); }

TEST(Plant, SingleRotorCvodeMatchesIndependentRk4) {
  GyroParams single;
  single.B = 0.5;
  single.epsilon = 0.0;
  single.kappa = 0.0;
  expect_plant_matches_rk4(GyroModel::single_rotor, single, 8);
}

// The first internal step after each restart only changes the cost: CVODE's own estimate
// (0) and one far too large (the error test must shrink it) give the same accuracy.
TEST(Plant, AccuracyDoesNotDependOnTheInitialStep) {
  for (double h0 : {0.0, 1e-3}) {
    SolverConfig solver;
    solver.initial_step = h0;
    SCOPED_TRACE("initial_step " + std::to_string(h0));
    expect_plant_matches_rk4(GyroModel::two_rotor, GyroParams{}, 7, solver);
  }
}

// The output is exactly at dt: one step of 0.1 s equals ten of 0.01 s (same held inputs).
TEST(Plant, OneStepEqualsManySmallerStepsWithTheSameHeldInputs) {
  const GyroParams gyro;
  const EarthParams earth;
  const GyroAngles initial{0.2, 0.1, -0.1, 0.05};
  VehicleState v;
  v.lat = 0.5;
  v.vn = 300;
  v.ve = -200;
  const Torques m{0.2, -0.1, 0.05, 0.02};
  const auto one = make_plant(GyroModel::two_rotor, gyro, earth, initial, SolverConfig{});
  const auto many = make_plant(GyroModel::two_rotor, gyro, earth, initial, SolverConfig{});
  one->advance(v, m, 0.1);
  for (int k = 0; k < 10; ++k) {
    many->advance(v, m, 0.01);
    v.lat += v.vn / earth.radius * 0.01;
  }
  EXPECT_NEAR(one->state().alpha, many->state().alpha, 1e-10);
  EXPECT_NEAR(one->state().beta, many->state().beta, 1e-10);
  EXPECT_NEAR(one->state().gamma, many->state().gamma, 1e-10);
  EXPECT_NEAR(one->state().delta, many->state().delta, 1e-10);
  EXPECT_GT(std::fabs(one->state().delta - initial.delta), 1e-3);
}

TEST(Plant, SameInputsGiveBitIdenticalStates) {
  const GyroParams gyro;
  const EarthParams earth;
  const auto a = make_plant(GyroModel::two_rotor, gyro, earth, GyroAngles{0.1, 0.2, 0.3, 0.1}, SolverConfig{});
  const auto b = make_plant(GyroModel::two_rotor, gyro, earth, GyroAngles{0.1, 0.2, 0.3, 0.1}, SolverConfig{});
  for (int k = 0; k < 200; ++k) {
    VehicleState v;
    v.lat = 0.3 + 1e-4 * k;
    v.vn = 100 * std::sin(0.1 * k);
    v.ve = 100 * std::cos(0.1 * k);
    const Torques m{0.01 * std::sin(k), 0.01 * std::cos(k), 0.001, -0.001};
    a->advance(v, m, 0.1);
    b->advance(v, m, 0.1);
    ASSERT_EQ(a->state().alpha, b->state().alpha);
    ASSERT_EQ(a->state().beta, b->state().beta);
    ASSERT_EQ(a->state().gamma, b->state().gamma);
    ASSERT_EQ(a->state().delta, b->state().delta);
  }
}

// A failed advance throws and leaves the state at t_k, finite.
template <class Error>
std::string expect_failed_advance(Plant& plant, const VehicleState& v, const Torques& m, double dt) {
  const GyroAngles before = plant.state();
  std::string message;
  try {
    plant.advance(v, m, dt);
    ADD_FAILURE() << "advance did not throw";
  } catch (const Error& e) {
    message = e.what();
  }
  const GyroAngles& after = plant.state();
  EXPECT_EQ(after.alpha, before.alpha);
  EXPECT_EQ(after.beta, before.beta);
  EXPECT_EQ(after.gamma, before.gamma);
  EXPECT_EQ(after.delta, before.delta);
  return message;
}

TEST(Plant, CvodeFailureNamesTheFlagAndKeepsTheState) {
  SolverConfig tight;
  tight.max_steps = 1;
  const auto plant = make_plant(GyroModel::two_rotor, GyroParams{}, EarthParams{}, GyroAngles{0.3, 0.2, 0.1, 0.1}, tight);
  VehicleState v;
  v.lat = 0.5;
  const std::string msg = expect_failed_advance<std::runtime_error>(*plant, v, Torques{0.5, 0.5, 0.5, 0.5}, 0.1);
  EXPECT_NE(msg.find("CV_TOO_MUCH_WORK"), std::string::npos) << msg;
  EXPECT_NE(msg.find("CVode"), std::string::npos) << msg;
}

// The trajectory runs into a singularity within the step: the plant stops with the guard's
// message instead of integrating into a NaN.
TEST(Plant, RunningIntoBetaNinetyDegreesThrowsSingularity) {
  const GyroAngles start{0.0, kPi / 2 - 1e-3, 0.0, 0.0};
  for (GyroModel model : {GyroModel::two_rotor, GyroModel::single_rotor}) {
    GyroParams gyro;
    if (model == GyroModel::single_rotor) gyro.epsilon = 0.0;
    const auto plant = make_plant(model, gyro, EarthParams{}, start, SolverConfig{});
    VehicleState v;
    v.lat = 0.5;
    // M_zeta = H* cos(beta) beta' + ...: a large M_zeta drives beta through 90 deg in ~1e-3 s.
    const std::string msg = expect_failed_advance<SingularityError>(*plant, v, Torques{5.0, 0, 0, 0}, 0.1);
    EXPECT_NE(msg.find("cos(beta)"), std::string::npos) << msg;
  }
}

TEST(Plant, RunningIntoParallelRotorsThrowsSingularity) {
  const GyroParams gyro;  // eps = 45 deg
  const auto plant = make_plant(GyroModel::two_rotor, gyro, EarthParams{}, GyroAngles{0, 0, 0, gyro.epsilon - 1e-3},
                                SolverConfig{});
  VehicleState v;
  v.lat = 0.5;
  // delta' = M_z / Xi*, with Xi* -> 0 as delta -> eps: reached within the step.
  const std::string msg = expect_failed_advance<SingularityError>(*plant, v, Torques{0, 0, 0.01, 0}, 0.1);
  EXPECT_NE(msg.find("sin(eps - delta)"), std::string::npos) << msg;
}

TEST(Plant, RunningIntoThePoleThrowsSingularity) {
  for (GyroModel model : {GyroModel::two_rotor, GyroModel::single_rotor}) {
    GyroParams gyro;
    if (model == GyroModel::single_rotor) gyro.epsilon = 0.0;
    const auto plant = make_plant(model, gyro, EarthParams{}, GyroAngles{}, SolverConfig{});
    VehicleState v;
    v.lat = kPi / 2 - 5e-6;  // 600 m/s north covers 9.4e-6 rad in 0.1 s
    v.vn = 600;
    const std::string msg = expect_failed_advance<SingularityError>(*plant, v, Torques{}, 0.1);
    EXPECT_NE(msg.find("cos(lat)"), std::string::npos) << msg;
  }
}

TEST(Plant, NonFiniteInputsThrowAndKeepTheState) {
  const auto plant = make_plant(GyroModel::two_rotor, GyroParams{}, EarthParams{}, GyroAngles{0.1, 0, 0, 0}, SolverConfig{});
  VehicleState v;
  v.lat = 0.5;
  Torques m;
  m.m_xstar = std::numeric_limits<double>::quiet_NaN();
  std::string msg = expect_failed_advance<SingularityError>(*plant, v, m, 0.1);
  EXPECT_NE(msg.find("M_x*"), std::string::npos) << msg;
  v.ve = std::numeric_limits<double>::infinity();
  msg = expect_failed_advance<SingularityError>(*plant, v, Torques{}, 0.1);
  EXPECT_NE(msg.find("v_E"), std::string::npos) << msg;
  // The plant still works afterwards.
  v.ve = 0.0;
  EXPECT_NO_THROW(plant->advance(v, Torques{}, 0.1));
  EXPECT_TRUE(std::isfinite(plant->state().alpha));
}

TEST(Plant, BadArgumentsAreRefused) {
  const auto plant = make_plant(GyroModel::two_rotor, GyroParams{}, EarthParams{}, GyroAngles{}, SolverConfig{});
  for (double dt : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(plant->advance(VehicleState{}, Torques{}, dt), std::invalid_argument) << dt;
  }
  GyroParams no_momentum;
  no_momentum.B = 0.0;
  EXPECT_THROW(make_plant(GyroModel::two_rotor, no_momentum, EarthParams{}, GyroAngles{}, SolverConfig{}),
               std::invalid_argument);
  SolverConfig bad;
  bad.rtol = -1.0;
  EXPECT_THROW(make_plant(GyroModel::two_rotor, GyroParams{}, EarthParams{}, GyroAngles{}, bad), std::invalid_argument);
  for (double h0 : {-1e-7, std::numeric_limits<double>::quiet_NaN()}) {
    SolverConfig bad_step;
    bad_step.initial_step = h0;
    EXPECT_THROW(make_plant(GyroModel::two_rotor, GyroParams{}, EarthParams{}, GyroAngles{}, bad_step),
                 std::invalid_argument)
        << h0;
  }
  GyroAngles nan_start;
  nan_start.beta = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_plant(GyroModel::two_rotor, GyroParams{}, EarthParams{}, nan_start, SolverConfig{}),
               std::invalid_argument);
}

}  // namespace

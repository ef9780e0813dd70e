#pragma once
// Plain value types shared by every core and service. SI units, radians.

namespace gyrocosim::model {

// Earth constants; the paper gives none, MODEL.md fixes these defaults.
struct EarthParams {
  double rotation_rate = 7.292115e-5;  // U [rad/s]
  double radius = 6.371e6;             // R [m]
};

// The gyrosphere's orientation relative to the geographic frame (section 1).
struct GyroAngles {
  double alpha = 0.0;  // azimuth error of the z axis (positive: z turned from north towards west)
  double beta = 0.0;   // tilt of z (rotation about the negative line of nodes x*)
  double gamma = 0.0;  // tilt of x (rotation about the gyrosphere's z axis)
  double delta = 0.0;  // rotation of one gyro housing about y1
};

// Correction torques about zeta, x*, z and the housing axis y1 [N m].
struct Torques {
  double m_zeta = 0.0;
  double m_xstar = 0.0;
  double m_z = 0.0;
  double m_y1 = 0.0;
};

// The vehicle's true motion over the Earth.
struct VehicleState {
  double lat = 0.0;     // phi [rad]
  double lon = 0.0;     // [rad]
  double vn = 0.0;      // v_N [m/s]
  double ve = 0.0;      // v_E [m/s]
  double course = 0.0;  // psi, from north, clockwise [rad]
  double speed = 0.0;   // v [m/s]
};

// What the stabilised platform measures (section 1).
struct Measurement {
  double beta = 0.0;
  double gamma = 0.0;
  double psi_plus_alpha = 0.0;
};

// What the ship's instruments tell the correction computer: speed log and latitude.
struct Instruments {
  double speed = 0.0;  // v [m/s]
  double lat = 0.0;    // phi [rad]
};

// The gyrosphere: the paper's two rotors (section 1; state alpha..delta), or one rotor
// (section 3; gamma = delta = 0, eps = 0).
enum class GyroModel { two_rotor, single_rotor };

// Constants of the correction law (1.2)-(1.3).
struct LawGains {
  double K = 3.6;
  double mu = 0.005;
  double sigma = 0.04;
};

// CVODE settings for the plant.
struct SolverConfig {
  double rtol = 1e-10;
  double atol = 1e-13;
  long max_steps = 100000;  // internal steps allowed per communication step
  // The first internal step after each restart (s); 0: CVODE estimates it. The restart at
  // every communication step (the torques jump there) begins at order 1, where CVODE's
  // estimate (~3e-6 s on the scenarios here) fails its error test at nearly every step
  // and costs its own evaluations; 1e-7 s passes it: 43 % fewer right-hand-side
  // evaluations per step, the error control unchanged (plant_test, bench).
  double initial_step = 1e-7;
};

// Gyrosphere constants (section 1): B angular momentum of each gyro, eps half the angle
// between the rotor axes at rest, kappa the antiparallelogram spring stiffness.
struct GyroParams {
  double B = 0.70710678118654752;
  double epsilon = 0.78539816339744831;
  double kappa = 0.0016;
  double H() const;   // 2B cos eps (rest value)
  double Xi() const;  // 2B sin eps (rest value)
};

}  // namespace gyrocosim::model

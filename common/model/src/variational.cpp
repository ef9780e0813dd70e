#include "gyrocosim/model/variational.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gyrocosim::model {

// (1.7) solved for the rates: each row is one equation of (1.7) with its terms moved right.
Eigen::Matrix4d variational_matrix(const GyroParams& gyro, const EarthParams& earth,
                                   const LawGains& gains, double lat, double vn, double ve) {
  const double h = gyro.H();
  const double xi = gyro.Xi();
  const double u = earth.rotation_rate;
  const double r = earth.radius;
  const double k = gains.K;
  const double tan_lat = std::tan(lat);
  const double u_cos = u * std::cos(lat);
  const double u_sin = u * std::sin(lat);

  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  // alpha' = (v_N/R) tan(phi) alpha + (K/H + U cos phi) beta - (Xi/H)(U sin phi + (v_E/R) tan phi) delta
  a(0, 0) = (vn / r) * tan_lat;
  a(0, 1) = k / h + u_cos;
  a(0, 3) = -(xi / h) * (u_sin + (ve / r) * tan_lat);
  // beta' = -U cos phi alpha - (mu K/H) beta + (Xi/H)(v_N/R) delta
  a(1, 0) = -u_cos;
  a(1, 1) = -gains.mu * k / h;
  a(1, 3) = (xi / h) * (vn / r);
  // gamma' = -(sigma K/Xi) gamma + (1/Xi)[kappa + H (U cos phi + v_E/R)] delta
  a(2, 2) = -gains.sigma * k / xi;
  a(2, 3) = (gyro.kappa + h * (u_cos + ve / r)) / xi;
  // delta' = -(K/Xi) gamma
  a(3, 2) = -k / xi;
  return a;
}

// (3.2): eps = 0, so H = 2B.
Eigen::Matrix2d single_rotor_variational_matrix(const GyroParams& gyro, const EarthParams& earth,
                                                const LawGains& gains, double lat, double vn,
                                                double /*ve*/) {
  const double h = 2.0 * gyro.B;
  const double u_cos = earth.rotation_rate * std::cos(lat);
  Eigen::Matrix2d a;
  a(0, 0) = (vn / earth.radius) * std::tan(lat);
  a(0, 1) = gains.K / h + u_cos;
  a(1, 0) = -u_cos;
  a(1, 1) = -gains.mu * gains.K / h;
  return a;
}

Eigen::Vector4cd frozen_eigenvalues(const Eigen::Matrix4d& a) {
  if (!a.allFinite()) throw std::invalid_argument("frozen_eigenvalues: the matrix is not finite");
  Eigen::EigenSolver<Eigen::Matrix4d> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("frozen_eigenvalues: Eigen::EigenSolver did not converge");
  }
  Eigen::Vector4cd values = solver.eigenvalues();
  // A fixed order (real part, then imaginary part) so that reports do not depend on the solver.
  std::sort(values.data(), values.data() + values.size(),
            [](const std::complex<double>& p, const std::complex<double>& q) {
              return p.real() != q.real() ? p.real() < q.real() : p.imag() < q.imag();
            });
  return values;
}

}  // namespace gyrocosim::model

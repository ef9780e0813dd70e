#pragma once
// The variational equations (1.7) about the equilibrium (1.6), written x' = A(t) x with
// x = (alpha, beta, gamma, delta), and their frozen-time eigenvalues.
#include <Eigen/Dense>

#include "gyrocosim/model/types.hpp"

namespace gyrocosim::model {

Eigen::Matrix4d variational_matrix(const GyroParams& gyro, const EarthParams& earth,
                                   const LawGains& gains, double lat, double vn, double ve);

// (3.2): the first two equations of (1.7) without delta, x = (alpha, beta).
Eigen::Matrix2d single_rotor_variational_matrix(const GyroParams& gyro, const EarthParams& earth,
                                                const LawGains& gains, double lat, double vn,
                                                double ve);

Eigen::Vector4cd frozen_eigenvalues(const Eigen::Matrix4d& a);

}  // namespace gyrocosim::model

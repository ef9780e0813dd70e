#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

RunTables::RunTables(const std::string& dir)
    : truth_(dir + "/truth.csv", {"step", "t", "alpha", "beta", "gamma", "delta"}),
      measurements_(dir + "/measurements.csv", {"step", "t", "beta", "gamma", "psi_plus_alpha"}),
      torques_(dir + "/torques.csv", {"step", "t", "m_zeta", "m_xstar", "m_z", "m_y1"}),
      vehicle_(dir + "/vehicle.csv", {"step", "t", "lat", "lon", "vn", "ve", "course", "speed"}) {}

void RunTables::truth(std::int64_t step, double t, const model::GyroAngles& x) {
  truth_.write_row(step, t, {x.alpha, x.beta, x.gamma, x.delta});
}

void RunTables::measurement(std::int64_t step, double t, const model::Measurement& m) {
  measurements_.write_row(step, t, {m.beta, m.gamma, m.psi_plus_alpha});
}

void RunTables::torques(std::int64_t step, double t, const model::Torques& m) {
  torques_.write_row(step, t, {m.m_zeta, m.m_xstar, m.m_z, m.m_y1});
}

void RunTables::vehicle(std::int64_t step, double t, const model::VehicleState& v) {
  vehicle_.write_row(step, t, {v.lat, v.lon, v.vn, v.ve, v.course, v.speed});
}

void RunTables::flush() {
  truth_.flush();
  measurements_.flush();
  torques_.flush();
  vehicle_.flush();
}

void RunTables::close() {
  truth_.close();
  measurements_.close();
  torques_.close();
  vehicle_.close();
}

}  // namespace gyrocosim::output

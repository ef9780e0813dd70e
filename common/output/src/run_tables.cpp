#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
enum Table : std::size_t { kTruth, kMeasurements, kTorques, kVehicle };

// The tables' columns and units, for the CSV headers and run.h5 (one list for both).
const std::vector<TableSpec>& tables() {
  static const std::vector<TableSpec> specs = {
      {"truth", {{"step", "1"}, {"t", "s"}, {"alpha", "rad"}, {"beta", "rad"}, {"gamma", "rad"}, {"delta", "rad"}}},
      {"measurements", {{"step", "1"}, {"t", "s"}, {"beta", "rad"}, {"gamma", "rad"}, {"psi_plus_alpha", "rad"}}},
      {"torques", {{"step", "1"}, {"t", "s"}, {"m_zeta", "N m"}, {"m_xstar", "N m"}, {"m_z", "N m"}, {"m_y1", "N m"}}},
      {"vehicle",
       {{"step", "1"}, {"t", "s"}, {"lat", "rad"}, {"lon", "rad"}, {"vn", "m/s"}, {"ve", "m/s"}, {"course", "rad"},
        {"speed", "m/s"}}},
  };
  return specs;
}
}  // namespace

RunTables::RunTables(const std::string& dir, const config::Scenario& scenario) {
  if (scenario.output.csv) {
    for (std::size_t i = 0; i < tables().size(); ++i) {
      std::vector<std::string> header;
      for (const Column& c : tables()[i].columns) header.emplace_back(c.name);
      csv_[i].emplace(dir + "/" + tables()[i].name + ".csv", header);
    }
  }
  if (scenario.output.hdf5) h5_ = std::make_unique<RunH5>(dir + "/run.h5", scenario, tables());
}

RunTables::~RunTables() = default;

void RunTables::row(std::size_t table, std::int64_t step, double t, std::initializer_list<double> values) {
  if (csv_[table]) csv_[table]->write_row(step, t, values);
  if (h5_) {
    h5_->append(table, step, t, values.begin(), values.size());
    if (h5_->flush_due()) flush();
  }
}

void RunTables::truth(std::int64_t step, double t, const model::GyroAngles& x) {
  row(kTruth, step, t, {x.alpha, x.beta, x.gamma, x.delta});
}

void RunTables::measurement(std::int64_t step, double t, const model::Measurement& m) {
  row(kMeasurements, step, t, {m.beta, m.gamma, m.psi_plus_alpha});
}

void RunTables::torques(std::int64_t step, double t, const model::Torques& m) {
  row(kTorques, step, t, {m.m_zeta, m.m_xstar, m.m_z, m.m_y1});
}

void RunTables::vehicle(std::int64_t step, double t, const model::VehicleState& v) {
  row(kVehicle, step, t, {v.lat, v.lon, v.vn, v.ve, v.course, v.speed});
}

void RunTables::flush() {
  for (auto& csv : csv_) {
    if (csv) csv->flush();
  }
  if (h5_) h5_->flush();
}

void RunTables::close(const std::string& status, const std::string& error) {
  for (auto& csv : csv_) {
    if (csv) csv->close();
  }
  if (h5_) h5_->close(status, error);
}

}  // namespace gyrocosim::output

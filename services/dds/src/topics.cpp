#include "gyrocosim/dds/topics.hpp"

#include <array>

namespace gyrocosim::dds {

msg::Vehicle to_msg(const model::VehicleState& v) {
  msg::Vehicle m;
  m.lat(v.lat);
  m.lon(v.lon);
  m.vn(v.vn);
  m.ve(v.ve);
  m.course(v.course);
  m.speed(v.speed);
  return m;
}

msg::Instruments to_msg(const model::Instruments& i) {
  msg::Instruments m;
  m.speed(i.speed);
  m.lat(i.lat);
  return m;
}

msg::Measurement to_msg(const model::Measurement& x) {
  msg::Measurement m;
  m.beta(x.beta);
  m.gamma(x.gamma);
  m.psi_plus_alpha(x.psi_plus_alpha);
  return m;
}

msg::Record to_msg(const StepRecord& r) {
  msg::Record m;
  m.vehicle_lat(r.vehicle.lat);
  m.vehicle_lon(r.vehicle.lon);
  m.vehicle_vn(r.vehicle.vn);
  m.vehicle_ve(r.vehicle.ve);
  m.vehicle_course(r.vehicle.course);
  m.vehicle_speed(r.vehicle.speed);
  m.truth_alpha(r.truth.alpha);
  m.truth_beta(r.truth.beta);
  m.truth_gamma(r.truth.gamma);
  m.truth_delta(r.truth.delta);
  m.measured_beta(r.measured.beta);
  m.measured_gamma(r.measured.gamma);
  m.measured_psi_plus_alpha(r.measured.psi_plus_alpha);
  m.torque_m_zeta(r.torques.m_zeta);
  m.torque_m_xstar(r.torques.m_xstar);
  m.torque_m_z(r.torques.m_z);
  m.torque_m_y1(r.torques.m_y1);
  return m;
}

msg::Torques to_msg(const model::Torques& t) {
  msg::Torques m;
  m.m_zeta(t.m_zeta);
  m.m_xstar(t.m_xstar);
  m.m_z(t.m_z);
  m.m_y1(t.m_y1);
  return m;
}

model::VehicleState from_msg(const msg::Vehicle& m) {
  model::VehicleState v;
  v.lat = m.lat();
  v.lon = m.lon();
  v.vn = m.vn();
  v.ve = m.ve();
  v.course = m.course();
  v.speed = m.speed();
  return v;
}

model::Instruments from_msg(const msg::Instruments& m) {
  model::Instruments i;
  i.speed = m.speed();
  i.lat = m.lat();
  return i;
}

model::Measurement from_msg(const msg::Measurement& m) {
  model::Measurement x;
  x.beta = m.beta();
  x.gamma = m.gamma();
  x.psi_plus_alpha = m.psi_plus_alpha();
  return x;
}

StepRecord from_msg(const msg::Record& m) {
  StepRecord r;
  r.vehicle.lat = m.vehicle_lat();
  r.vehicle.lon = m.vehicle_lon();
  r.vehicle.vn = m.vehicle_vn();
  r.vehicle.ve = m.vehicle_ve();
  r.vehicle.course = m.vehicle_course();
  r.vehicle.speed = m.vehicle_speed();
  r.truth.alpha = m.truth_alpha();
  r.truth.beta = m.truth_beta();
  r.truth.gamma = m.truth_gamma();
  r.truth.delta = m.truth_delta();
  r.measured.beta = m.measured_beta();
  r.measured.gamma = m.measured_gamma();
  r.measured.psi_plus_alpha = m.measured_psi_plus_alpha();
  r.torques.m_zeta = m.torque_m_zeta();
  r.torques.m_xstar = m.torque_m_xstar();
  r.torques.m_z = m.torque_m_z();
  r.torques.m_y1 = m.torque_m_y1();
  return r;
}

model::Torques from_msg(const msg::Torques& m) {
  model::Torques t;
  t.m_zeta = m.m_zeta();
  t.m_xstar = m.m_xstar();
  t.m_z = m.m_z();
  t.m_y1 = m.m_y1();
  return t;
}

namespace {

// The Record's data fields: name, getter, setter, in the IDL's order.
struct RecordField {
  const char* name;
  double (msg::Record::*get)() const;
  void (msg::Record::*set)(double);
};

#define GYROCOSIM_RECORD_FIELD(f) RecordField{#f, &msg::Record::f, &msg::Record::f}
const std::array<RecordField, 17> kRecordFields = {
    GYROCOSIM_RECORD_FIELD(vehicle_lat),   GYROCOSIM_RECORD_FIELD(vehicle_lon),
    GYROCOSIM_RECORD_FIELD(vehicle_vn),    GYROCOSIM_RECORD_FIELD(vehicle_ve),
    GYROCOSIM_RECORD_FIELD(vehicle_course), GYROCOSIM_RECORD_FIELD(vehicle_speed),
    GYROCOSIM_RECORD_FIELD(truth_alpha),   GYROCOSIM_RECORD_FIELD(truth_beta),
    GYROCOSIM_RECORD_FIELD(truth_gamma),   GYROCOSIM_RECORD_FIELD(truth_delta),
    GYROCOSIM_RECORD_FIELD(measured_beta), GYROCOSIM_RECORD_FIELD(measured_gamma),
    GYROCOSIM_RECORD_FIELD(measured_psi_plus_alpha),
    GYROCOSIM_RECORD_FIELD(torque_m_zeta), GYROCOSIM_RECORD_FIELD(torque_m_xstar),
    GYROCOSIM_RECORD_FIELD(torque_m_z),    GYROCOSIM_RECORD_FIELD(torque_m_y1)};
#undef GYROCOSIM_RECORD_FIELD

}  // namespace

std::array<Field, 17> BatchTraits<msg::RecordBatch>::fields(const msg::Record& m) {
  std::array<Field, 17> out{};
  for (std::size_t i = 0; i < kRecordFields.size(); ++i) {
    out[i] = {kRecordFields[i].name, (m.*kRecordFields[i].get)()};
  }
  return out;
}

void BatchTraits<msg::RecordBatch>::set(msg::Record& m, const std::string& field, double v) {
  for (const RecordField& f : kRecordFields) {
    if (field == f.name) (m.*f.set)(v);
  }
}

const char* role_name(msg::Role role) {
  switch (role) {
    case msg::ROLE_TRAJECTORY: return "trajectory";
    case msg::ROLE_PLANT: return "plant";
    case msg::ROLE_CORRECTION: return "correction";
    case msg::ROLE_LOGGER: return "logger";
  }
  return "(unknown role)";
}

const char* state_name(msg::State state) {
  switch (state) {
    case msg::STATE_STARTING: return "starting";
    case msg::STATE_READY: return "ready";
    case msg::STATE_RUNNING: return "running";
    case msg::STATE_DONE: return "done";
    case msg::STATE_FINISHED: return "finished";
    case msg::STATE_FAILED: return "failed";
    case msg::STATE_STOPPED: return "stopped";
  }
  return "(unknown state)";
}

}  // namespace gyrocosim::dds

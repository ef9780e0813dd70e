#include "gyrocosim/dds/topics.hpp"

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

msg::Truth to_msg(const model::GyroAngles& x) {
  msg::Truth m;
  m.alpha(x.alpha);
  m.beta(x.beta);
  m.gamma(x.gamma);
  m.delta(x.delta);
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

model::GyroAngles from_msg(const msg::Truth& m) {
  model::GyroAngles x;
  x.alpha = m.alpha();
  x.beta = m.beta();
  x.gamma = m.gamma();
  x.delta = m.delta();
  return x;
}

model::Torques from_msg(const msg::Torques& m) {
  model::Torques t;
  t.m_zeta = m.m_zeta();
  t.m_xstar = m.m_xstar();
  t.m_z = m.m_z();
  t.m_y1 = m.m_y1();
  return t;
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

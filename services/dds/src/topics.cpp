#include "gyrocosim/dds/topics.hpp"

#include <array>


namespace gyrocosim::dds {

namespace {

// A data field: its name as in the IDL, its getter and setter in the generated class, and
// the same quantity in the model's value type.
template <class Msg, class Value>
struct FieldMap {
  const char* name;
  double (Msg::*get)() const;
  void (Msg::*set)(double);
  double& (*value)(Value&);
};
template <class Msg, class Value, std::size_t N>
using FieldTable = std::array<FieldMap<Msg, Value>, N>;

#define GYROCOSIM_FIELD(Msg, Value, field, path) \
  FieldMap<Msg, Value> { #field, &Msg::field, &Msg::field, [](Value& x) -> double& { return x.path; } }

// One table per type, in the IDL's order.
#define F(field) GYROCOSIM_FIELD(msg::Vehicle, model::VehicleState, field, field)
const FieldTable<msg::Vehicle, model::VehicleState, 6> kVehicle = {F(lat), F(lon), F(vn), F(ve), F(course), F(speed)};
#undef F
#define F(field) GYROCOSIM_FIELD(msg::Instruments, model::Instruments, field, field)
const FieldTable<msg::Instruments, model::Instruments, 2> kInstruments = {F(speed), F(lat)};
#undef F
#define F(field) GYROCOSIM_FIELD(msg::Measurement, model::Measurement, field, field)
const FieldTable<msg::Measurement, model::Measurement, 3> kMeasurement = {F(beta), F(gamma), F(psi_plus_alpha)};
#undef F
#define F(field) GYROCOSIM_FIELD(msg::Torques, model::Torques, field, field)
const FieldTable<msg::Torques, model::Torques, 4> kTorques = {F(m_zeta), F(m_xstar), F(m_z), F(m_y1)};
#undef F
#define F(field, path) GYROCOSIM_FIELD(msg::Record, StepRecord, field, path)
const FieldTable<msg::Record, StepRecord, 17> kRecord = {
    F(vehicle_lat, vehicle.lat),     F(vehicle_lon, vehicle.lon),       F(vehicle_vn, vehicle.vn),
    F(vehicle_ve, vehicle.ve),       F(vehicle_course, vehicle.course), F(vehicle_speed, vehicle.speed),
    F(truth_alpha, truth.alpha),     F(truth_beta, truth.beta),         F(truth_gamma, truth.gamma),
    F(truth_delta, truth.delta),     F(measured_beta, measured.beta),   F(measured_gamma, measured.gamma),
    F(measured_psi_plus_alpha, measured.psi_plus_alpha),
    F(torque_m_zeta, torques.m_zeta), F(torque_m_xstar, torques.m_xstar), F(torque_m_z, torques.m_z),
    F(torque_m_y1, torques.m_y1)};
#undef F
#undef GYROCOSIM_FIELD

template <class Msg, class Value, std::size_t N>
std::array<Field, N> fields_of(const FieldTable<Msg, Value, N>& table, const Msg& m) {
  std::array<Field, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = {table[i].name, (m.*table[i].get)()};
  return out;
}

template <class Msg, class Value, std::size_t N>
void set_field(const FieldTable<Msg, Value, N>& table, Msg& m, const std::string& field, double v) {
  for (const auto& f : table) {
    if (field == f.name) (m.*f.set)(v);
  }
}

// By value: the table's accessors take the value type by reference.
template <class Msg, class Value, std::size_t N>
Msg to_msg_of(const FieldTable<Msg, Value, N>& table, Value value) {
  Msg m;
  for (const auto& f : table) (m.*f.set)(f.value(value));
  return m;
}

template <class Msg, class Value, std::size_t N>
Value from_msg_of(const FieldTable<Msg, Value, N>& table, const Msg& m) {
  Value value;
  for (const auto& f : table) f.value(value) = (m.*f.get)();
  return value;
}

}  // namespace

std::array<Field, 6> BatchTraits<msg::VehicleBatch>::fields(const msg::Vehicle& m) { return fields_of(kVehicle, m); }
void BatchTraits<msg::VehicleBatch>::set(msg::Vehicle& m, const std::string& field, double v) {
  set_field(kVehicle, m, field, v);
}
std::array<Field, 2> BatchTraits<msg::InstrumentsBatch>::fields(const msg::Instruments& m) {
  return fields_of(kInstruments, m);
}
void BatchTraits<msg::InstrumentsBatch>::set(msg::Instruments& m, const std::string& field, double v) {
  set_field(kInstruments, m, field, v);
}
std::array<Field, 3> TopicTraits<msg::Measurement>::fields(const msg::Measurement& m) {
  return fields_of(kMeasurement, m);
}
void TopicTraits<msg::Measurement>::set(msg::Measurement& m, const std::string& field, double v) {
  set_field(kMeasurement, m, field, v);
}
std::array<Field, 4> TopicTraits<msg::Torques>::fields(const msg::Torques& m) { return fields_of(kTorques, m); }
void TopicTraits<msg::Torques>::set(msg::Torques& m, const std::string& field, double v) {
  set_field(kTorques, m, field, v);
}
std::array<Field, 17> BatchTraits<msg::RecordBatch>::fields(const msg::Record& m) { return fields_of(kRecord, m); }
void BatchTraits<msg::RecordBatch>::set(msg::Record& m, const std::string& field, double v) {
  set_field(kRecord, m, field, v);
}

msg::Vehicle to_msg(const model::VehicleState& v) { return to_msg_of(kVehicle, v); }
msg::Instruments to_msg(const model::Instruments& i) { return to_msg_of(kInstruments, i); }
msg::Measurement to_msg(const model::Measurement& x) { return to_msg_of(kMeasurement, x); }
msg::Record to_msg(const StepRecord& r) { return to_msg_of(kRecord, r); }
msg::Torques to_msg(const model::Torques& t) { return to_msg_of(kTorques, t); }

model::VehicleState from_msg(const msg::Vehicle& m) { return from_msg_of(kVehicle, m); }
model::Instruments from_msg(const msg::Instruments& m) { return from_msg_of(kInstruments, m); }
model::Measurement from_msg(const msg::Measurement& m) { return from_msg_of(kMeasurement, m); }
StepRecord from_msg(const msg::Record& m) { return from_msg_of(kRecord, m); }
model::Torques from_msg(const msg::Torques& m) { return from_msg_of(kTorques, m); }

federation::WireStatus from_msg(const msg::Status& s) {
  federation::WireStatus w;
  w.protocol_version = s.protocol_version();
  w.run_id = s.run_id();
  w.scenario_hash = s.scenario_hash();
  w.role = static_cast<std::int64_t>(s.role());
  w.state = static_cast<std::int64_t>(s.state());
  w.step = s.step();
  w.steps = s.steps();
  w.instance = s.instance().to_string();
  w.message = s.message().to_string();
  return w;
}

federation::WriterId writer_id(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  federation::WriterId id;
  for (std::size_t i = 0; i < id.bytes.size(); ++i) id.bytes[i] = handle.value[i];
  return id;
}

// The names are the protocol core's (one table); an unknown value gets a name too.
const char* role_name(msg::Role role) {
  return role <= msg::ROLE_LOGGER ? federation::role_name(static_cast<federation::Role>(role)) : "(unknown role)";
}

const char* state_name(msg::State state) {
  return state <= msg::STATE_STOPPED ? federation::state_name(static_cast<federation::State>(state))
                                     : "(unknown state)";
}

}  // namespace gyrocosim::dds

#pragma once
// The five data topics: their names, who writes them, the fields checked on receipt, and
// the conversions between the generated IDL classes and the model's value types.
#include <array>
#include <cstdint>
#include <string>
#include <utility>

#include "gyrocosim_topics.h"
#include "gyrocosim_topicsPubSubTypes.h"
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::dds {

using Field = std::pair<const char*, double>;

template <class Msg>
struct TopicTraits;

template <>
struct TopicTraits<msg::Vehicle> {
  using PubSubType = msg::VehiclePubSubType;
  static constexpr const char* name = "gyrocosim/vehicle";
  static constexpr const char* label = "vehicle";
  static constexpr msg::Role producer = msg::ROLE_TRAJECTORY;
  static std::array<Field, 6> fields(const msg::Vehicle& m) {
    return {{{"lat", m.lat()}, {"lon", m.lon()}, {"vn", m.vn()}, {"ve", m.ve()},
             {"course", m.course()}, {"speed", m.speed()}}};
  }
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Vehicle& m, const std::string& field, double v) {
    if (field == "lat") m.lat(v);
    else if (field == "lon") m.lon(v);
    else if (field == "vn") m.vn(v);
    else if (field == "ve") m.ve(v);
    else if (field == "course") m.course(v);
    else if (field == "speed") m.speed(v);
  }
};

template <>
struct TopicTraits<msg::Instruments> {
  using PubSubType = msg::InstrumentsPubSubType;
  static constexpr const char* name = "gyrocosim/instruments";
  static constexpr const char* label = "instruments";
  static constexpr msg::Role producer = msg::ROLE_TRAJECTORY;
  static std::array<Field, 2> fields(const msg::Instruments& m) {
    return {{{"speed", m.speed()}, {"lat", m.lat()}}};
  }
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Instruments& m, const std::string& field, double v) {
    if (field == "speed") m.speed(v);
    else if (field == "lat") m.lat(v);
  }
};

template <>
struct TopicTraits<msg::Measurement> {
  using PubSubType = msg::MeasurementPubSubType;
  static constexpr const char* name = "gyrocosim/measurements";
  static constexpr const char* label = "measurements";
  static constexpr msg::Role producer = msg::ROLE_PLANT;
  static std::array<Field, 3> fields(const msg::Measurement& m) {
    return {{{"beta", m.beta()}, {"gamma", m.gamma()}, {"psi_plus_alpha", m.psi_plus_alpha()}}};
  }
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Measurement& m, const std::string& field, double v) {
    if (field == "beta") m.beta(v);
    else if (field == "gamma") m.gamma(v);
    else if (field == "psi_plus_alpha") m.psi_plus_alpha(v);
  }
};

template <>
struct TopicTraits<msg::Torques> {
  using PubSubType = msg::TorquesPubSubType;
  static constexpr const char* name = "gyrocosim/torques";
  static constexpr const char* label = "torques";
  static constexpr msg::Role producer = msg::ROLE_CORRECTION;
  static std::array<Field, 4> fields(const msg::Torques& m) {
    return {{{"m_zeta", m.m_zeta()}, {"m_xstar", m.m_xstar()}, {"m_z", m.m_z()}, {"m_y1", m.m_y1()}}};
  }
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Torques& m, const std::string& field, double v) {
    if (field == "m_zeta") m.m_zeta(v);
    else if (field == "m_xstar") m.m_xstar(v);
    else if (field == "m_z") m.m_z(v);
    else if (field == "m_y1") m.m_y1(v);
  }
};

// Step k of the run directory's tables, as the plant sends it to the logger.
struct StepRecord {
  model::VehicleState vehicle;
  model::GyroAngles truth;
  model::Measurement measured;
  model::Torques torques;
};

// A step's record has 17 data fields, named as in the IDL (topics.cpp: one table for both).
std::array<Field, 17> record_fields(const msg::Record& m);
// Test only (GYROCOSIM_TEST_CORRUPT): sets the record's data field of that name.
void set_record_field(msg::Record& m, const std::string& field, double v);

// The records of consecutive steps (the IDL's RecordBatch): checked, corrupted (test only)
// and counted record by record (endpoints.hpp: steps_in, check_data, set_data).
template <>
struct TopicTraits<msg::RecordBatch> {
  using PubSubType = msg::RecordBatchPubSubType;
  static constexpr const char* name = "gyrocosim/records";
  static constexpr const char* label = "records";
  static constexpr msg::Role producer = msg::ROLE_PLANT;
};
inline constexpr std::size_t kRecordBatchSteps = msg::RECORD_BATCH_STEPS;

// Model value -> sample (the header fields run_id, step, t_ns are set by Writer::write).
msg::Vehicle to_msg(const model::VehicleState& v);
msg::Instruments to_msg(const model::Instruments& i);
msg::Measurement to_msg(const model::Measurement& m);
msg::Record to_msg(const StepRecord& r);
msg::Torques to_msg(const model::Torques& t);

model::VehicleState from_msg(const msg::Vehicle& m);
model::Instruments from_msg(const msg::Instruments& m);
model::Measurement from_msg(const msg::Measurement& m);
StepRecord from_msg(const msg::Record& m);
model::Torques from_msg(const msg::Torques& m);

const char* role_name(msg::Role role);
const char* state_name(msg::State state);

}  // namespace gyrocosim::dds

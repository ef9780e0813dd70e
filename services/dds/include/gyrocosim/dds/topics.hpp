#pragma once
// The five data topics: their names, who writes them, which are batched, the fields
// checked on receipt, and the conversions between the generated IDL classes (a batch's
// elements for the batched ones) and the model's value types.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <fastdds/rtps/common/InstanceHandle.h>

#include "gyrocosim_topics.h"
#include "gyrocosim_topicsPubSubTypes.h"
#include "gyrocosim/federation/status.hpp"
#include "gyrocosim/model/types.hpp"

namespace gyrocosim::dds {

using Field = std::pair<const char*, double>;

// TopicTraits<Msg>: a topic's type, name, who writes it; for the types sent alone
// (measurements, torques) also its data fields and the test hook's setter.
// Every type's data fields are one table in topics.cpp, read by fields(), set(),
// to_msg() and from_msg() alike.
template <class Msg>
struct TopicTraits;
// BatchTraits<Batch>: for the batched topics (the IDL's *Batch types), the element type,
// the sequence that holds the elements, and the element's data fields and setter.
template <class Batch>
struct BatchTraits;

// At most this many steps per batch (the IDL's BATCH_STEPS).
inline constexpr std::size_t kBatchSteps = msg::BATCH_STEPS;

template <>
struct TopicTraits<msg::VehicleBatch> {
  using PubSubType = msg::VehicleBatchPubSubType;
  static constexpr const char* name = "gyrocosim/vehicle";
  static constexpr const char* label = "vehicle";
  static constexpr msg::Role producer = msg::ROLE_TRAJECTORY;
};
template <>
struct BatchTraits<msg::VehicleBatch> {
  using Element = msg::Vehicle;
  static std::vector<msg::Vehicle>& elements(msg::VehicleBatch& b) { return b.vehicles(); }
  static const std::vector<msg::Vehicle>& elements(const msg::VehicleBatch& b) { return b.vehicles(); }
  static std::array<Field, 6> fields(const msg::Vehicle& m);
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Vehicle& m, const std::string& field, double v);
};

template <>
struct TopicTraits<msg::InstrumentsBatch> {
  using PubSubType = msg::InstrumentsBatchPubSubType;
  static constexpr const char* name = "gyrocosim/instruments";
  static constexpr const char* label = "instruments";
  static constexpr msg::Role producer = msg::ROLE_TRAJECTORY;
};
template <>
struct BatchTraits<msg::InstrumentsBatch> {
  using Element = msg::Instruments;
  static std::vector<msg::Instruments>& elements(msg::InstrumentsBatch& b) { return b.readings(); }
  static const std::vector<msg::Instruments>& elements(const msg::InstrumentsBatch& b) { return b.readings(); }
  static std::array<Field, 2> fields(const msg::Instruments& m);
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Instruments& m, const std::string& field, double v);
};

template <>
struct TopicTraits<msg::Measurement> {
  using PubSubType = msg::MeasurementPubSubType;
  static constexpr const char* name = "gyrocosim/measurements";
  static constexpr const char* label = "measurements";
  static constexpr msg::Role producer = msg::ROLE_PLANT;
  static std::array<Field, 3> fields(const msg::Measurement& m);
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Measurement& m, const std::string& field, double v);
};

template <>
struct TopicTraits<msg::Torques> {
  using PubSubType = msg::TorquesPubSubType;
  static constexpr const char* name = "gyrocosim/torques";
  static constexpr const char* label = "torques";
  static constexpr msg::Role producer = msg::ROLE_CORRECTION;
  static std::array<Field, 4> fields(const msg::Torques& m);
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Torques& m, const std::string& field, double v);
};

// Step k of the run directory's tables, as the plant sends it to the logger.
struct StepRecord {
  model::VehicleState vehicle;
  model::GyroAngles truth;
  model::Measurement measured;
  model::Torques torques;
};

template <>
struct TopicTraits<msg::RecordBatch> {
  using PubSubType = msg::RecordBatchPubSubType;
  static constexpr const char* name = "gyrocosim/records";
  static constexpr const char* label = "records";
  static constexpr msg::Role producer = msg::ROLE_PLANT;
};
template <>
struct BatchTraits<msg::RecordBatch> {
  using Element = msg::Record;
  static std::vector<msg::Record>& elements(msg::RecordBatch& b) { return b.records(); }
  static const std::vector<msg::Record>& elements(const msg::RecordBatch& b) { return b.records(); }
  static std::array<Field, 17> fields(const msg::Record& m);
  // Test only (GYROCOSIM_TEST_CORRUPT): sets the data field of that name.
  static void set(msg::Record& m, const std::string& field, double v);
};

// Model value -> sample or batch element (a header, run_id, step, t_ns, is set by Writer::write).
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

// A Status sample as the protocol core takes it (nothing in it checked yet), and the
// writer of a sample by its GUID.
federation::WireStatus from_msg(const msg::Status& s);
federation::WriterId writer_id(const eprosima::fastrtps::rtps::InstanceHandle_t& handle);

const char* role_name(msg::Role role);
const char* state_name(msg::State state);

}  // namespace gyrocosim::dds

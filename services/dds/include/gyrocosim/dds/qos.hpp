#pragma once
// QoS comes from the XML profiles (deploy/profiles/), so users can tune it; these read a
// profile and refuse settings that would break the lockstep protocol (best effort, a
// history too short for the flow-control windows), naming profile, policy and value.
#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "gyrocosim/dds/participant.hpp"

namespace gyrocosim::dds {

eprosima::fastdds::dds::DataWriterQos data_writer_qos(Participant& participant, const std::string& topic);
eprosima::fastdds::dds::DataReaderQos data_reader_qos(Participant& participant, const std::string& topic);

// The status endpoints also get the scenario's liveliness lease (cosim.liveliness_timeout).
eprosima::fastdds::dds::DataWriterQos status_writer_qos(Participant& participant, double liveliness_timeout_s);
eprosima::fastdds::dds::DataReaderQos status_reader_qos(Participant& participant, double liveliness_timeout_s);

// An observer's reader (gyro-tap): the status or data reader profile of `topic`, made
// BEST_EFFORT, VOLATILE, KEEP_LAST kObserverDepth. A reliable writer never waits for a
// best-effort reader (no acknowledgements: it neither holds the writer's history nor
// counts in wait_for_acknowledgments), so an observer that stalls or dies cannot block
// the loop or any member's end of run. Observers write nothing.
inline constexpr std::int32_t kObserverDepth = 64;  // 2048 steps of records: ~0.15 s at full speed
eprosima::fastdds::dds::DataReaderQos observer_reader_qos(Participant& participant, const std::string& topic);

}  // namespace gyrocosim::dds

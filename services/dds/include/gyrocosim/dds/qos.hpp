#pragma once
// QoS comes from the XML profiles (deploy/profiles/), so users can tune it; these read a
// profile and refuse settings that would break the lockstep protocol (best effort, a
// history too short for the flow-control windows), naming profile, policy and value.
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

}  // namespace gyrocosim::dds

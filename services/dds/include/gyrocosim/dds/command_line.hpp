#pragma once
// The parsers of the command-line values every DDS program takes (the services, gyro-tap):
// each throws std::invalid_argument naming the option, the value and what is allowed.
#include <cstdint>
#include <string>

namespace gyrocosim::dds {

// argv[i + 1], advancing i; throws if argv[i] is the last argument.
std::string value_of(int argc, char** argv, int& i);
// A decimal integer in [lo, hi].
long long parse_integer(const std::string& option, const std::string& text, long long lo, long long hi);
// A run id: an unsigned 64-bit integer, decimal or 0x hex.
std::uint64_t parse_run_id(const std::string& text);
// A positive, finite number of seconds.
double parse_seconds(const std::string& option, const std::string& text);

}  // namespace gyrocosim::dds

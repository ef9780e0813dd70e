#include "gyrocosim/dds/test_hooks.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <stdexcept>

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include "gyrocosim/dds/error.hpp"

namespace gyrocosim::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

const char* const kLabels[] = {"vehicle", "instruments", "measurements", "records", "torques"};

[[noreturn]] void malformed(const std::string& text, const std::string& why) {
  throw std::invalid_argument(std::string(kCorruptVariable) + "=" + text + ": " + why +
                              " (expected LABEL:STEP:FIELD=VALUE or LABEL:STEP:withhold, test only)");
}

bool parse_integer(const std::string& text, long long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(text.c_str(), &end, 10);
  return *end == '\0' && errno == 0;
}

}  // namespace

std::optional<Corruption> corruption_for(const char* label, const std::vector<std::string>& fields) {
  const char* env = std::getenv(kCorruptVariable);
  if (env == nullptr || *env == '\0') return std::nullopt;
  const std::string text = env;
  const auto colon1 = text.find(':');
  const auto colon2 = colon1 == std::string::npos ? colon1 : text.find(':', colon1 + 1);
  const bool withhold = colon2 != std::string::npos && text.compare(colon2 + 1, std::string::npos, "withhold") == 0;
  const auto equals = colon2 == std::string::npos || withhold ? std::string::npos : text.find('=', colon2 + 1);
  if (equals == std::string::npos && !withhold) malformed(text, "missing ':' or '='");
  const std::string topic = text.substr(0, colon1);
  const std::string step_text = text.substr(colon1 + 1, colon2 - colon1 - 1);
  if (std::find(std::begin(kLabels), std::end(kLabels), topic) == std::end(kLabels)) {
    malformed(text, "unknown topic '" + topic + "'");
  }
  if (topic != label) return std::nullopt;
  Corruption c;
  long long step = 0;
  if (!parse_integer(step_text, step) || step < 0) malformed(text, "STEP must be an integer >= 0");
  c.step = step;
  c.withhold = withhold;
  if (withhold) return c;
  const std::string field = text.substr(colon2 + 1, equals - colon2 - 1);
  const std::string value = text.substr(equals + 1);
  c.field = field;
  if (field == "step" || field == "run_id") {
    long long header = 0;
    if (!parse_integer(value, header)) malformed(text, "the value of " + field + " must be an integer");
    c.header = static_cast<std::uint64_t>(header);
    return c;
  }
  if (std::find(fields.begin(), fields.end(), field) == fields.end()) {
    malformed(text, "topic '" + topic + "' has no field '" + field + "'");
  }
  if (value == "nan") {
    c.value = std::numeric_limits<double>::quiet_NaN();
  } else if (value == "inf") {
    c.value = std::numeric_limits<double>::infinity();
  } else if (value == "-inf") {
    c.value = -std::numeric_limits<double>::infinity();
  } else {
    char* end = nullptr;
    c.value = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0') malformed(text, "VALUE must be nan, inf, -inf or a number");
  }
  return c;
}

void hang_if_asked() noexcept {
  const char* env = std::getenv(kHangStopVariable);
  if (env == nullptr || std::string(env) != "1") return;
  std::cerr << "TEST ONLY (" << kHangStopVariable << "): hanging on the way out\n";
  for (;;) ::pause();  // until the exit watchdog's alarm
}

void report_corruption(const char* topic, const Corruption& c) {
  if (c.withhold) {
    std::cerr << "TEST ONLY (" << kCorruptVariable << "): sending nothing more on topic '" << topic
              << "' from step " << c.step << " on\n";
    return;
  }
  std::cerr << "TEST ONLY (" << kCorruptVariable << "): sending a corrupted sample of topic '" << topic
            << "' at step " << c.step << ": " << c.field << " = ";
  if (c.field == "step" || c.field == "run_id") {
    std::cerr << c.header << "\n";
  } else {
    std::cerr << c.value << "\n";
  }
}


// What the lossy test transport did: datagrams carrying user data, and how many it
// dropped; said when the participant that used it is gone.
class LossyTransport {
 public:
  LossyTransport(std::string participant, unsigned drop_percent)
      : participant_(std::move(participant)), percent(drop_percent) {}
  ~LossyTransport() {
    std::cerr << participant_ << ": TEST ONLY (" << kDropPercentVariable << "): dropped " << dropped.load() << " of "
              << datagrams.load() << " datagrams with user data\n";
  }
  LossyTransport(const LossyTransport&) = delete;
  LossyTransport& operator=(const LossyTransport&) = delete;

 private:
  std::string participant_;

 public:
  const unsigned percent;
  std::atomic<std::uint64_t> datagrams{0};
  std::atomic<std::uint64_t> dropped{0};
};

namespace {

// -1 when the variable is not set; else the percentage, or DdsError naming it.
int drop_percent_from_environment() {
  const char* text = std::getenv(kDropPercentVariable);
  if (text == nullptr) return -1;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*text == '\0' || *end != '\0' || value < 0 || value > 100) {
    throw DdsError(std::string(kDropPercentVariable) + "=" + text + ": expected an integer in [0, 100] (test only)");
  }
  return static_cast<int>(value);
}

// True if the RTPS message holds a DATA submessage of a user-defined writer (the data and
// status topics); discovery and liveliness writers are builtin entities (kind 0xC_).
bool carries_user_data(const unsigned char* b, std::uint32_t length) {
  constexpr unsigned char kData = 0x15, kPad = 0x01, kInfoTs = 0x09;
  if (length < 20 || b[0] != 'R' || b[1] != 'T' || b[2] != 'P' || b[3] != 'S') return false;
  std::uint32_t pos = 20;  // after the RTPS header
  while (pos + 4 <= length) {
    const unsigned char id = b[pos];
    const bool little = (b[pos + 1] & 1) != 0;
    const std::uint32_t size = little ? (b[pos + 2] | (b[pos + 3] << 8)) : ((b[pos + 2] << 8) | b[pos + 3]);
    const std::uint32_t body = pos + 4;
    // DATA: extraFlags(2) octetsToInlineQos(2) readerId(4) writerId(4); the kind is writerId's last octet.
    if (id == kData && body + 12 <= length && (b[body + 11] & 0xC0) == 0) return true;
    if (size == 0 && id != kPad && id != kInfoTs) break;  // the last submessage
    pos = body + size;
  }
  return false;
}

// TEST ONLY: the lossy UDPv4 test transport on loopback instead of the profile's transports.
// It drops every (100 / P)-th datagram that carries user data, whatever else it carries.
// Not dropDataMessagesPercentage: that one drops the whole datagram as soon as one of its
// DATA submessages comes up, so at 30 % every datagram with 4 or more samples (the
// repairs after a loss) is dropped, and a reliable writer can never catch up - an
// artefact of the shim; a network loses datagrams whatever they hold.
void use_lossy_transport(fdds::DomainParticipantQos& qos, const std::shared_ptr<LossyTransport>& stats) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->messages_filter_ = [stats](eprosima::fastrtps::rtps::CDRMessage_t& message) {
    if (!carries_user_data(message.buffer, message.length)) return false;
    const std::uint64_t n = stats->datagrams.fetch_add(1) + 1;
    const bool drop = n * stats->percent / 100 != (n - 1) * stats->percent / 100;
    if (drop) stats->dropped.fetch_add(1);
    return drop;
  };
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);
  qos.transport().use_builtin_transports = false;
}

}  // namespace

std::shared_ptr<LossyTransport> use_lossy_transport_if_asked(fdds::DomainParticipantQos& qos,
                                                             const std::string& participant) {
  const int percent = drop_percent_from_environment();
  if (percent < 0) return nullptr;
  auto stats = std::make_shared<LossyTransport>(participant, static_cast<unsigned>(percent));
  use_lossy_transport(qos, stats);
  std::cerr << participant << ": TEST ONLY (" << kDropPercentVariable << "): UDPv4 on 127.0.0.1 dropping " << percent
            << " % of the datagrams with user data, shared memory off\n";
  return stats;
}

}  // namespace gyrocosim::dds

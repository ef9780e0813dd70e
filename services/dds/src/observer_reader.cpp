#include "gyrocosim/dds/observer_reader.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace gyrocosim::dds {

std::string record_batch_error(const msg::RecordBatch& batch, std::int64_t steps, std::int64_t dt_ns) {
  const std::size_t n = batch.records().size();
  const std::int64_t step = batch.step();
  const auto last = step + static_cast<std::int64_t>(n) - 1;
  if (n < 1 || n > kBatchSteps) {
    return "a batch of " + std::to_string(n) + " steps (1 to " + std::to_string(kBatchSteps) + " allowed)";
  }
  if (step < 0 || last > steps) {
    return "steps " + std::to_string(step) + " to " + std::to_string(last) + " (this run has steps 0 to " +
           std::to_string(steps) + ")";
  }
  const std::int64_t t_ns = batch.t_ns();
  const bool time_ok = step == 0 ? t_ns == 0 : t_ns > 0 && t_ns % step == 0 && (dt_ns == 0 || t_ns / step == dt_ns);
  if (!time_ok) {
    return "step " + std::to_string(step) + ": t_ns = " + std::to_string(t_ns) + " is not step * dt_ns" +
           (dt_ns > 0 ? " (dt_ns = " + std::to_string(dt_ns) + ")" : std::string());
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (const Field& f : BatchTraits<msg::RecordBatch>::fields(batch.records()[i])) {
      if (!std::isfinite(f.second)) {
        return "step " + std::to_string(step + static_cast<std::int64_t>(i)) + ": field '" + f.first + "' is " +
               format("%g", f.second);
      }
    }
  }
  return {};
}

std::string format(const char* spec, ...) {
  char text[256];
  va_list args;
  va_start(args, spec);
  std::vsnprintf(text, sizeof text, spec, args);
  va_end(args);
  return text;
}

std::string hex_id(std::uint64_t id) { return format("0x%016llx", static_cast<unsigned long long>(id)); }

}  // namespace gyrocosim::dds

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "gyrocosim/config/json.hpp"
#include "gyrocosim/model/time.hpp"
#include "gyrocosim/output/run_directory.hpp"

namespace gyrocosim::output {

namespace {
constexpr double kRadToDeg = 57.295779513082320876;
}

std::string program_version() { return GYROCOSIM_VERSION; }

void AlphaTracker::add(double t, double alpha) {
  const double a = std::fabs(alpha);
  if (first_) {
    first_ = false;
    alpha0_ = a;
  }
  max_abs_ = std::max(max_abs_, a);
  last_ = alpha;
  if (alpha0_ == 0.0) return;
  if (!t_1e_ && a <= alpha0_ / std::exp(1.0)) t_1e_ = t;
  if (a >= 0.01 * alpha0_) {
    above_1pct_ = true;
    settle_t_.reset();
  } else if (above_1pct_) {
    above_1pct_ = false;
    settle_t_ = t;
  }
}

AlphaStats AlphaTracker::stats() const {
  AlphaStats s;
  s.max_abs_alpha_deg = max_abs_ * kRadToDeg;
  s.final_alpha_deg = last_ * kRadToDeg;
  s.t_1e_s = t_1e_;
  s.t_1pct_settle_s = settle_t_;
  return s;
}

void RunSummary::take_tables(const RunTables* tables, const config::Scenario& scenario) {
  last_step = tables != nullptr ? tables->last_step() : -1;
  alpha = tables != nullptr ? tables->alpha() : AlphaTracker().stats();
  certificate = tables != nullptr ? tables->certificate() : stability::CertificateTracker(scenario).certificate();
}

double RunSummary::simulated_s(std::int64_t dt_ns) const { return model::step_time_s(std::max<std::int64_t>(last_step, 0), dt_ns); }

std::string summary_json(const config::Scenario& scenario, const RunSummary& r) {
  using config::json_number;
  using config::json_quote;
  std::ostringstream o;
  o << "{\n  \"scenario\": " << json_quote(scenario.name) << ",\n  \"program\": \"gyrocosim\""
    << ",\n  \"version\": " << json_quote(program_version()) << ",\n  \"mode\": " << json_quote(r.mode)
    << ",\n  \"status\": " << json_quote(r.status);
  o << ",\n  \"error\": " << (r.error.empty() ? "null" : json_quote(r.error));
  const double simulated_s = r.simulated_s(scenario.cosim.dt_ns);
  o << ",\n  \"steps\": " << r.steps << ",\n  \"rows\": " << r.rows() << ",\n  \"last_step\": " << r.last_step
    << ",\n  \"simulated_s\": " << json_number(simulated_s) << ",\n  \"wall_s\": " << json_number(r.wall_s)
    << ",\n  \"real_time_factor\": " << json_number(r.wall_s > 0.0 ? simulated_s / r.wall_s : NAN);
  o << ",\n  \"samples_per_topic\": {";
  bool first = true;
  for (const auto& kv : r.samples_per_topic) {
    o << (first ? "" : ", ") << json_quote(kv.first) << ": " << kv.second;
    first = false;
  }
  o << "}";
  o << ",\n  \"max_abs_alpha_deg\": " << json_number(r.alpha.max_abs_alpha_deg)
    << ",\n  \"final_alpha_deg\": " << json_number(r.alpha.final_alpha_deg)
    << ",\n  \"t_1e_s\": " << json_number(r.alpha.t_1e_s)
    << ",\n  \"t_1pct_settle_s\": " << json_number(r.alpha.t_1pct_settle_s);
  o << ",\n  \"stability_certificate\": " << stability::certificate_json(r.certificate);
  o << ",\n  \"configuration\": " << config::resolved_json(scenario) << ",\n  \"scenario_yaml\": "
    << json_quote(scenario.yaml_text) << "\n}\n";
  return o.str();
}

namespace {
// Room for what the summary's text does not hold at the start: the error, the numbers, the
// certificate's figures (a few hundred bytes each at most).
constexpr std::size_t kSummaryMargin = 16384;

std::string errno_text() { return std::strerror(errno); }

// Writes all of `text` at `offset`; false (errno set) on a failure.
bool write_at(int fd, const std::string& text, off_t offset) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::pwrite(fd, text.data() + done, text.size() - done, offset + static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}
}  // namespace

SummaryFile::SummaryFile(const std::string& dir, const config::Scenario& scenario)
    : path_(dir + "/summary.json"), tmp_(path_ + ".tmp") {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw WriteError(tmp_ + ": cannot create (the space of summary.json): " + errno_text());
  RunSummary empty;
  const std::size_t size = summary_json(scenario, empty).size() + kSummaryMargin;
  // fallocate allocates the blocks at once, without the fsync (a journal commit: 1-2 ms, far
  // more while other writers are busy) that the written reservation needs where it is not
  // supported: a file system with delayed allocation allocates written blocks at write-back.
  bool ok = ::fallocate(fd_, 0, 0, static_cast<off_t>(size)) == 0;
  if (!ok && errno == EOPNOTSUPP) ok = write_at(fd_, std::string(size, ' '), 0) && ::fsync(fd_) == 0;
  if (!ok) {
    const std::string why = errno_text();
    ::close(fd_);
    fd_ = -1;
    ::unlink(tmp_.c_str());
    throw WriteError(tmp_ + ": cannot reserve the space of summary.json (" + std::to_string(size) + " bytes): " + why);
  }
}

SummaryFile::~SummaryFile() {
  if (fd_ >= 0) ::close(fd_);  // summary.json.tmp stays: the run did not say how it ended
}

void SummaryFile::write(const config::Scenario& scenario, const RunSummary& summary) {
  if (fd_ < 0) throw std::logic_error(path_ + ": written twice");
  const std::string text = summary_json(scenario, summary);
  const int fd = fd_;
  fd_ = -1;
  // Into the reserved space, then cut to the text's length and renamed over summary.json.
  const bool ok = write_at(fd, text, 0) && ::ftruncate(fd, static_cast<off_t>(text.size())) == 0 && ::fsync(fd) == 0;
  const std::string why = ok ? std::string() : errno_text();
  ::close(fd);
  if (!ok) throw WriteError(tmp_ + ": cannot write the summary: " + why);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    throw WriteError(path_ + ": cannot rename " + tmp_ + " to it: " + errno_text());
  }
}

}  // namespace gyrocosim::output

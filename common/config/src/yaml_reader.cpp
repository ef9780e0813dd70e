#include "yaml_reader.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "gyrocosim/config/error.hpp"
#include "gyrocosim/config/json.hpp"

namespace gyrocosim::config::detail {

namespace {
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

bool Range::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::describe() const {
  if (lo && hi) {
    return std::string(lo_open ? "(" : "[") + fmt(*lo) + ", " + fmt(*hi) + (hi_open ? ")" : "]");
  }
  if (lo) return std::string(lo_open ? "> " : ">= ") + fmt(*lo);
  if (hi) return std::string(hi_open ? "< " : "<= ") + fmt(*hi);
  return "any finite number";
}

Range positive() { return Range{0.0, std::nullopt, true, false}; }
Range non_negative() { return Range{0.0, std::nullopt, false, false}; }
Range any() { return Range{}; }
Range open(double lo, double hi) { return Range{lo, hi, true, true}; }

MapReader::MapReader(const YAML::Node& node, std::string path, const std::string* source)
    : node_(node), path_(std::move(path)), source_(source) {
  if (!node_.IsMap()) {
    fail_at(node_, path_.empty() ? "(top level)" : path_, "must be a mapping of keys to values");
  }
}

std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::fail_at(const YAML::Node& at, const std::string& key_path,
                        const std::string& message) const {
  std::ostringstream out;
  out << *source_;
  if (at.IsDefined() && at.Mark().line >= 0) out << ":" << at.Mark().line + 1;
  out << ": " << key_path << ": " << message;
  throw ConfigError(out.str());
}

void MapReader::fail(const std::string& key, const std::string& message) const {
  const YAML::Node child = node_[key];
  fail_at(child.IsDefined() ? child : node_, key_path(key), message);
}

bool MapReader::has(const std::string& key) const {
  const YAML::Node child = node_[key];
  return child.IsDefined() && !child.IsNull();
}

std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return "null";
}

double to_number(const YAML::Node& node, const MapReader& owner, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v)) {
    owner.fail(key, "must be a number (got " + scalar_text(node) + ")");
  }
  if (!std::isfinite(v)) owner.fail(key, "must be a finite number (got " + node.Scalar() + ")");
  return v;
}

double MapReader::number(const std::string& key, const Range& range) const {
  read_.insert(key);
  if (!has(key)) fail_at(node_, key_path(key), "missing required key (allowed " + range.describe() + ")");
  const double v = to_number(node_[key], *this, key);
  if (!range.contains(v)) {
    fail(key, "value " + node_[key].Scalar() + " is out of range (allowed " + range.describe() + ")");
  }
  return v;
}

double MapReader::number_or(const std::string& key, double fallback, const Range& range) const {
  read_.insert(key);
  if (!has(key)) return fallback;
  return number(key, range);
}

long MapReader::integer_or(const std::string& key, long fallback, const Range& range) const {
  read_.insert(key);
  if (!has(key)) return fallback;
  const double v = number(key, range);
  if (v != std::floor(v) || std::fabs(v) > 1e15) fail(key, "must be a whole number (got " + node_[key].Scalar() + ")");
  return static_cast<long>(v);
}

std::string MapReader::text(const std::string& key, const std::vector<std::string>& allowed) const {
  read_.insert(key);
  std::string choices;
  for (const auto& a : allowed) choices += (choices.empty() ? "" : ", ") + a;
  if (!has(key)) {
    fail_at(node_, key_path(key),
            "missing required key" + (choices.empty() ? std::string() : " (one of: " + choices + ")"));
  }
  const YAML::Node child = node_[key];
  if (!child.IsScalar()) fail(key, "must be a string (got " + scalar_text(child) + ")");
  const std::string v = child.Scalar();
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == v;
    if (!ok) fail(key, "unknown value '" + v + "' (one of: " + choices + ")");
  }
  return v;
}

std::string MapReader::text_or(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) const {
  read_.insert(key);
  if (!has(key)) return fallback;
  return text(key, allowed);
}

MapReader MapReader::map(const std::string& key) const {
  read_.insert(key);
  if (!has(key)) fail_at(node_, key_path(key), "missing required section");
  const YAML::Node child = node_[key];
  if (!child.IsMap()) fail(key, "must be a mapping (got " + scalar_text(child) + ")");
  return MapReader(child, key_path(key), source_);
}

YAML::Node MapReader::node(const std::string& key) const {
  read_.insert(key);
  return node_[key];
}

void MapReader::reject_unknown_keys() const {
  std::string known;
  for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (read_.count(key) == 0) {
      fail_at(kv.first, key_path(key), "unknown key (known keys here: " + known + ")");
    }
  }
}

}  // namespace gyrocosim::config::detail

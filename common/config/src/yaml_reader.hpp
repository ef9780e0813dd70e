#pragma once
// Reads one YAML mapping, key by key, with errors that name the file, the key path,
// the value and what is allowed; remembers which keys it read so that unknown keys
// are errors too.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gyrocosim::config::detail {

// An interval of allowed values; bounds may be open or closed, or absent.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;  // e.g. "(0, 90)" or ">= 0"
};
Range positive();
Range non_negative();
Range any();
Range open(double lo, double hi);

class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const std::string* source);

  bool has(const std::string& key) const;
  double number(const std::string& key, const Range& range) const;
  double number_or(const std::string& key, double fallback, const Range& range) const;
  long integer_or(const std::string& key, long fallback, const Range& range) const;
  std::string text(const std::string& key, const std::vector<std::string>& allowed = {}) const;
  std::string text_or(const std::string& key, const std::string& fallback,
                      const std::vector<std::string>& allowed = {}) const;
  MapReader map(const std::string& key) const;
  YAML::Node node(const std::string& key) const;  // a raw child, marked as read
  // Throws if the mapping has keys that were never read.
  void reject_unknown_keys() const;

  std::string key_path(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& key_path,
                            const std::string& message) const;

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* source_;
  mutable std::set<std::string> read_;
};

std::string scalar_text(const YAML::Node& node);
double to_number(const YAML::Node& node, const MapReader& owner, const std::string& key);

}  // namespace gyrocosim::config::detail

#pragma once
// Minimal JSON text helpers for the metadata files (no JSON library in the dependency set).
#include <optional>
#include <string>

namespace gyrocosim::config {

std::string json_quote(const std::string& text);
// 17 significant digits so the value reads back exactly; non-finite values become null.
std::string json_number(double value);
std::string json_number(const std::optional<double>& value);

}  // namespace gyrocosim::config

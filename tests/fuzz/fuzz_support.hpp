#pragma once
// What every fuzz target shares: the input as text, and parsing it as JSON the way the
// commands do (a syntax error is a normal rejection, not a finding).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace fuzz {

inline std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

inline std::optional<nlohmann::json> json_of(const uint8_t* data, size_t size) {
  try {
    return nlohmann::json::parse(text(data, size));
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace fuzz

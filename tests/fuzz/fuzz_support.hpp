#pragma once
// What every fuzz target shares: the input as text, and parsing it as JSON the way the
// commands do, within the limits of core/util/json_limits.hpp (a syntax error or a text
// past a limit is a normal rejection, not a finding).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/util/json_limits.hpp"

namespace fuzz {

inline std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

inline std::optional<nlohmann::json> json_of(const uint8_t* data, size_t size) {
  try {
    return rotorlab::parse_json(text(data, size));
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace fuzz

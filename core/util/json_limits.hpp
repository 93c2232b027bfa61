#pragma once
// The limits every JSON text rotorlab reads is held to, whatever reads it (configurations,
// models, gains, sweeps, run files, a checkpoint's embedded configuration, the page's
// messages): nesting and size. Past them a reader stops with a parse error that names the
// limit, where a crafted file would otherwise exhaust the stack (the checks and error
// messages walk values recursively) or the memory. Every real input is far inside them.
#include <cstddef>
#include <istream>
#include <nlohmann/json.hpp>
#include <string>

namespace rotorlab {

constexpr int kMaxJsonDepth = 100;                  // levels of nested arrays and objects
constexpr std::size_t kMaxJsonBytes = 64u << 20;   // 64 MiB of text

// nlohmann::json::parse within the limits; throws nlohmann::json::parse_error (like a
// syntax error) for a text nested deeper than kMaxJsonDepth or longer than kMaxJsonBytes.
nlohmann::json parse_json(const std::string& text);
nlohmann::json parse_json(std::istream& in);

// A text input (JSON, a sweep file, waypoints, a policy header) read whole, but never more
// than `limit` + 1 bytes: a caller that gets more than `limit` refuses the input naming the
// limit, and a device or a pipe that never ends (/dev/zero) is not read forever.
std::string read_at_most(std::istream& in, std::size_t limit = kMaxJsonBytes);

}  // namespace rotorlab

#include "core/util/json_limits.hpp"

#include <vector>

namespace rotorlab {

namespace {

using json = nlohmann::json;

[[noreturn]] void over_limit(std::size_t byte, const std::string& what) {
  throw json::parse_error::create(101, byte, what, nullptr);
}

}  // namespace

json parse_json(const std::string& text) {
  if (text.size() > kMaxJsonBytes)
    over_limit(kMaxJsonBytes, "the text is longer than " + std::to_string(kMaxJsonBytes >> 20) +
                                  " MiB, rotorlab's limit for JSON input");
  // The callback sees each value's depth as it is parsed, before anything deeper is built,
  // and each key, so that a number too large for a double names its field.
  std::string field;
  const json::parser_callback_t guard = [&field](int depth, json::parse_event_t event, json& parsed) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      over_limit(0, "values are nested deeper than " + std::to_string(kMaxJsonDepth) +
                        " levels, rotorlab's limit for JSON input");
    if (event == json::parse_event_t::key) field = parsed.get<std::string>();
    return true;
  };
  try {
    return json::parse(text, guard);
  } catch (const json::out_of_range& e) {
    if (e.id != 406) throw;
    // A parse error like any other, for every reader: "number overflow parsing '1e400'".
    const std::string what = e.what();
    const size_t at = what.find("number overflow");
    over_limit(0, (at == std::string::npos ? what : what.substr(at)) +
                      (field.empty() ? std::string() : " (the value of field \"" + field + "\")") +
                      ": beyond the range of a double");
  }
}

json parse_json(std::istream& in) { return parse_json(read_at_most(in)); }  // refuses a text over the limit

std::string read_at_most(std::istream& in, std::size_t limit) {
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (text.size() <= limit &&
         (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0))
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  if (text.size() > limit) text.resize(limit + 1);
  return text;
}

}  // namespace rotorlab

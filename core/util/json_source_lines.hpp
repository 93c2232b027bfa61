#pragma once
// Where things are in a JSON text, for error messages that point into a file the user
// wrote: nlohmann::json keeps no source positions, so this scans the (already parsed,
// hence valid) text once and records the line of every value by its JSON pointer.
#include <map>
#include <string>

namespace rotorlab {

class JsonSourceLines {
 public:
  // `text` must be valid JSON (parse it with nlohmann::json first).
  explicit JsonSourceLines(const std::string& text);

  // The line (1-based) of the value at `pointer` ("/configurations/2/overrides"), or of
  // its deepest enclosing value that exists (a missing field is reported where it was
  // expected).
  int line(const std::string& pointer) const;

 private:
  std::map<std::string, int> lines_;
};

// The 1-based line of a byte offset, e.g. nlohmann::json::parse_error::byte - 1.
int line_of_offset(const std::string& text, size_t offset);

// "/a/b" + "c" with JSON pointer escaping (~ and /).
std::string json_pointer_child(const std::string& pointer, const std::string& key);

}  // namespace rotorlab

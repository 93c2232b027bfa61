#include "core/util/json_source_lines.hpp"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

namespace rotorlab {
namespace {

// A recursive descent over valid JSON that only tracks positions: strings are decoded
// (keys become pointer tokens), every other scalar is skipped to its end.
class Scanner {
 public:
  Scanner(const std::string& text, std::map<std::string, int>& lines) : text_(text), lines_(lines) {}

  void value(const std::string& pointer) {
    skip_space();
    lines_[pointer] = line_;
    if (at_end()) return;
    const char c = text_[pos_];
    if (c == '{') {
      ++pos_;
      while (true) {
        skip_space();
        if (at_end() || text_[pos_] == '}') break;
        if (text_[pos_] == ',') { ++pos_; continue; }
        const std::string key = string();
        skip_space();
        ++pos_;  // ':'
        value(json_pointer_child(pointer, key));
      }
      ++pos_;
    } else if (c == '[') {
      ++pos_;
      for (int index = 0;; ++index) {
        skip_space();
        if (at_end() || text_[pos_] == ']') break;
        value(json_pointer_child(pointer, std::to_string(index)));
        skip_space();
        if (!at_end() && text_[pos_] == ',') ++pos_;
      }
      ++pos_;
    } else if (c == '"') {
      string();
    } else {
      while (!at_end() && !std::strchr(",]} \t\r\n", text_[pos_])) ++pos_;
    }
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }

  void skip_space() {
    while (!at_end() && std::strchr(" \t\r\n", text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  // Lets nlohmann decode the escapes, so keys match exactly what the parsed value holds.
  std::string string() {
    const size_t start = pos_++;
    while (!at_end() && text_[pos_] != '"') pos_ += text_[pos_] == '\\' ? 2 : 1;
    ++pos_;
    return nlohmann::json::parse(text_.substr(start, pos_ - start)).get<std::string>();
  }

  const std::string& text_;
  std::map<std::string, int>& lines_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

JsonSourceLines::JsonSourceLines(const std::string& text) { Scanner(text, lines_).value(""); }

int JsonSourceLines::line(const std::string& pointer) const {
  for (std::string p = pointer;; p.resize(p.rfind('/'))) {
    const auto it = lines_.find(p);
    if (it != lines_.end()) return it->second;
    if (p.empty()) return 1;
  }
}

int line_of_offset(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

std::string json_pointer_child(const std::string& pointer, const std::string& key) {
  std::string escaped;
  for (const char c : key) {
    if (c == '~') escaped += "~0";
    else if (c == '/') escaped += "~1";
    else escaped += c;
  }
  return pointer + "/" + escaped;
}

}  // namespace rotorlab

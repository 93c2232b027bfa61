#pragma once
// Plain-data structs as strict JSON, from one field list per struct, for every layer's
// configuration (the MDP's, the trainers', the run's). A struct opts in with
//   template <class V> void visit_fields(S& s, V&& v) { v("name", s.member); ... }
// beside it (found by argument-dependent lookup); a member that is neither such a struct
// nor a bool or number (an enum, a tagged value) brings
//   nlohmann::json field_to_json(const T&);  void field_from_json(const nlohmann::json&, const std::string& field, T&);
// Reading starts from the struct's values and overrides what the JSON names; an unknown
// field, a wrong type or a number out of the member's range throws FieldError naming the
// dotted field ("mdp.reward.scale"). One list serves writing, reading and the known names.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace rotorlab {

struct FieldError : std::runtime_error {
  explicit FieldError(const std::string& what, std::string field = {}) : std::runtime_error(what), field(std::move(field)) {}
  // The offending field as a dotted path ("mdp.action_history"), empty when the error is
  // not about one field; lets a caller point into its own file (the sweep file's lines).
  std::string field;
};

[[noreturn]] inline void field_error(const std::string& field, const std::string& what) {
  throw FieldError("config field \"" + field + "\": " + what, field);
}

// The range checks the configurations share, naming the field.
inline void require_positive(const std::string& field, double x) {
  if (!(x > 0)) field_error(field, "must be positive, got " + std::to_string(x));
}
inline void require_non_negative(const std::string& field, double x) {
  if (!(x >= 0)) field_error(field, "must not be negative, got " + std::to_string(x));
}
inline void require_unit_interval(const std::string& field, double x) {
  if (!(x >= 0 && x <= 1)) field_error(field, "must be in [0, 1], got " + std::to_string(x));
}

namespace json_fields {

struct Probe {
  template <class U>
  void operator()(const char*, U&) const {}
};
template <class T, class = void>
struct has_fields : std::false_type {};
template <class T>
struct has_fields<T, std::void_t<decltype(visit_fields(std::declval<T&>(), Probe{}))>> : std::true_type {};

// A number member from `v`: integers without wrapping, floats within float range (the
// training computes in float: a larger value would become infinity there).
template <class T>
void read_number(const nlohmann::json& v, const std::string& field, T& value) {
  if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) field_error(field, "must be an integer, got " + v.dump());
    const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= uint64_t(std::numeric_limits<T>::max())
                                             : v.get<int64_t>() >= int64_t(std::numeric_limits<T>::min()) &&
                                                   (std::is_unsigned_v<T> || v.get<int64_t>() <= int64_t(std::numeric_limits<T>::max()));
    if (!fits)
      field_error(field, "must be an integer from " + std::to_string(std::numeric_limits<T>::min()) + " to " +
                             std::to_string(std::numeric_limits<T>::max()) + ", got " + v.dump());
    value = v.get<T>();
  } else {
    if (!v.is_number()) field_error(field, "must be a number, got " + v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) field_error(field, "must be finite, got " + v.dump());
    if (std::abs(x) > FLT_MAX) field_error(field, "must be at most 3.4e38 in magnitude (a float), got " + v.dump());
    value = static_cast<T>(x);
  }
}

struct Writer {
  nlohmann::json& out;
  template <class T>
  void operator()(const char* name, T& value) {
    if constexpr (has_fields<T>::value) {
      nlohmann::json nested = nlohmann::json::object();
      visit_fields(value, Writer{nested});
      out[name] = nested;
    } else if constexpr (std::is_arithmetic_v<T>) {
      out[name] = value;
    } else {
      out[name] = field_to_json(value);
    }
  }
};

struct Reader {
  const nlohmann::json& in;
  std::string where;

  static void check_known(const nlohmann::json& in, const std::string& where, const std::set<std::string>& known) {
    if (!in.is_object()) field_error(where, "must be an object, got " + in.dump());
    for (const auto& item : in.items())
      if (!known.count(item.key())) field_error(where.empty() ? item.key() : where + "." + item.key(), "unknown field");
  }

  template <class S>
  static void read(const nlohmann::json& in, const std::string& where, S& s) {
    std::set<std::string> known;
    visit_fields(s, [&](const char* name, auto&) { known.insert(name); });
    check_known(in, where, known);
    visit_fields(s, Reader{in, where});
  }

  template <class T>
  void operator()(const char* name, T& value) {
    if (!in.contains(name)) return;
    const nlohmann::json& v = in.at(name);
    const std::string field = where.empty() ? name : where + "." + name;
    if constexpr (has_fields<T>::value) {
      read(v, field, value);
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) field_error(field, "must be true or false, got " + v.dump());
      value = v.get<bool>();
    } else if constexpr (std::is_arithmetic_v<T>) {
      read_number(v, field, value);
    } else {
      field_from_json(v, field, value);
    }
  }
};

}  // namespace json_fields

// `s` as a JSON object of its fields, and back (throws FieldError; `where` the dotted path of
// `in` for the errors, "" at the top).
template <class S>
nlohmann::json fields_to_json(S s) {
  nlohmann::json out = nlohmann::json::object();
  visit_fields(s, json_fields::Writer{out});
  return out;
}
template <class S>
void fields_from_json(const nlohmann::json& in, const std::string& where, S& s) {
  json_fields::Reader::read(in, where, s);
}

}  // namespace rotorlab

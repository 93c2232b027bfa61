#include "core/control/controller_gains_json.hpp"
#include "core/util/json_limits.hpp"

#include <cmath>
#include <fstream>
#include <set>

namespace rotorlab {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw GainsError("gains field \"" + field + "\": " + what);
}

template <class Gains>
json to_json(Gains g) {
  json j = json::object();
  g.visit([&](const char* name, const auto& value) { j[name] = value; });
  return j;
}

template <class Gains>
Gains from_json(const json& j) {
  if (!j.is_object()) throw GainsError("gains must be a JSON object, got " + j.dump());
  Gains g;
  std::set<std::string> known;
  g.visit([&](const char* name, auto& value) {
    known.insert(name);
    if (!j.contains(name)) fail(name, "missing");
    const json& v = j.at(name);
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, bool>) {
      if (!v.is_boolean()) fail(name, "must be true or false, got " + v.dump());
      value = v.get<bool>();
    } else {
      if (!v.is_number()) fail(name, "must be a number, got " + v.dump());
      value = v.get<double>();
      if (!std::isfinite(value) || value < 0) fail(name, "must be a finite number >= 0, got " + v.dump());
    }
  });
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) fail(key, "unknown field");
  return g;
}

void positive(const char* field, double value) {
  if (!(value > 0)) fail(field, "must be positive, got " + json(value).dump());
}

void tilt_limit(const char* field, double value) {
  if (!(value > 0 && value < 1.5707963267948966))
    fail(field, "must be a tilt in (0, pi/2) rad, got " + json(value).dump());
}

}  // namespace

json gains_to_json(PidGains g) { return to_json(g); }
json gains_to_json(GeometricGains g) { return to_json(g); }
json gains_to_json(NonlinearGains g) { return to_json(g); }
json gains_to_json(IndiGains g) { return to_json(g); }

PidGains pid_gains_from_json(const json& j) {
  const auto g = from_json<PidGains>(j);
  tilt_limit("max_tilt", g.max_tilt);
  return g;
}

GeometricGains geometric_gains_from_json(const json& j) {
  const auto g = from_json<GeometricGains>(j);
  tilt_limit("max_tilt", g.max_tilt);
  return g;
}

NonlinearGains nonlinear_gains_from_json(const json& j) {
  const auto g = from_json<NonlinearGains>(j);
  positive("position_time_constant_xy", g.position_time_constant_xy);
  positive("position_time_constant_z", g.position_time_constant_z);
  positive("tilt_time_constant", g.tilt_time_constant);
  positive("yaw_time_constant", g.yaw_time_constant);
  positive("rate_time_constant_roll_pitch", g.rate_time_constant_roll_pitch);
  positive("rate_time_constant_yaw", g.rate_time_constant_yaw);
  if (!(g.collective_max > g.collective_min))
    fail("collective_max", "must exceed collective_min (" + json(g.collective_min).dump() + "), got " +
                               json(g.collective_max).dump());
  return g;
}

IndiGains indi_gains_from_json(const json& j, double control_hz) {
  const auto g = from_json<IndiGains>(j);
  tilt_limit("max_tilt", g.max_tilt);
  if (!(g.filter_cutoff_hz > 0 && g.filter_cutoff_hz < control_hz / 2))
    fail("filter_cutoff_hz", "must be in (0, " + json(control_hz / 2).dump() + ") Hz (below Nyquist), got " +
                                 json(g.filter_cutoff_hz).dump());
  return g;
}

json load_gains_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw GainsError("cannot open gains file " + path);
  try {
    return parse_json(in);
  } catch (const json::parse_error& e) {
    throw GainsError("gains file " + path + " is not valid JSON: " + e.what());
  }
}

}  // namespace rotorlab

#include "core/sim/quadrotor_model_json.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {
namespace {

// The physical ranges a model is held to: far beyond any multirotor rotorlab flies (the
// Crazyflies: 27-43 g, 21,700 RPM, a 0.06-0.15 s rotor lag, 10 ms steps), short of the
// values that break the simulation instead of describing a vehicle.
constexpr double kMaxMass = 100;               // kg
constexpr double kMaxDt = 0.1;                 // s
constexpr double kMaxMotorTimeConstant = 10;   // s
constexpr double kMaxRpm = 200000;
constexpr double kMaxGravity = 100;            // m/s^2

using nlohmann::json;

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw ModelError("model field \"" + field + "\": " + what);
}

std::string show(const json& value) { return value.dump(); }

void expect_fields(const json& object, const std::string& where, const std::set<std::string>& fields,
                   const std::set<std::string>& optional = {}) {
  if (!object.is_object()) fail(where, "must be an object, got " + show(object));
  for (const auto& [key, value] : object.items())
    if (!fields.count(key) && !optional.count(key)) fail(where.empty() ? key : where + "." + key, "unknown field");
  for (const auto& f : fields)
    if (!object.contains(f)) fail(where.empty() ? f : where + "." + f, "missing");
}

// The name ends up in the firmware header's comment and string literal and in file names.
void check_name(const json& value) {
  if (!value.is_string()) fail("name", "must be a string, got " + show(value));
  const std::string name = value.get<std::string>();
  const bool allowed = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
  if (!allowed) fail("name", "must be 1 to 64 letters, digits, '_', '-' or '.', got " + show(value));
}

// A number the simulator can hold: it steps in float, so a finite double beyond float's
// range (1e39) would turn into an infinity there.
double checked_number(const json& v, const std::string& field) {
  if (!v.is_number()) fail(field, "must be a number, got " + show(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "must be finite, got " + show(v));
  if (std::abs(x) > std::numeric_limits<float>::max())
    fail(field, "must be within float range (|x| <= 3.4e38), got " + show(v));
  return x;
}

double number(const json& object, const std::string& key, const std::string& field) {
  return checked_number(object.at(key), field);
}

double element(const json& array, int i, const std::string& field) { return checked_number(array[i], field); }

// Where the physics stays a multirotor's the simulator steps well: a value outside its
// range fails here, naming it, and not as a diverged training later.
void within(double x, double lo, double hi, const char* field, const char* unit, const json& shown) {
  if (!(x >= lo && x <= hi)) {
    char range[96];
    std::snprintf(range, sizeof range, "must be from %g to %g%s, got ", lo, hi, unit);
    fail(field, range + show(shown));
  }
}

template <int N>
Eigen::Matrix<double, N, 1> vector_of(const json& v, const std::string& field) {
  if (!v.is_array() || v.size() != N)
    fail(field, "must be an array of " + std::to_string(N) + " numbers, got " + show(v));
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) out[i] = element(v, i, field + "[" + std::to_string(i) + "]");
  return out;
}

json to_array(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

json model_to_json(const QuadrotorModel& m) {
  json rotors = json::array();
  for (const auto& r : m.rotors)
    rotors.push_back({{"position", to_array(r.position)},
                      {"thrust_direction", to_array(r.thrust_direction)},
                      {"torque_direction", to_array(r.torque_direction)}});
  json inertia = json::array();
  for (int i = 0; i < 3; ++i) inertia.push_back(to_array(m.inertia.row(i).transpose()));
  json out = {{"name", m.name},
          {"mass", m.mass},
          {"inertia", inertia},
          {"gravity", to_array(m.gravity)},
          {"rotors", rotors},
          {"thrust_curve", m.thrust_curve},
          {"torque_constant", m.torque_constant},
          {"rpm_range", {m.rpm_min, m.rpm_max}},
          {"motor_time_constant", m.motor_time_constant},
          {"dt", m.dt}};
  if (!m.source.empty()) out["source"] = m.source;
  return out;
}

QuadrotorModel model_from_json(const json& j) {
  expect_fields(j, "", {"name", "mass", "inertia", "gravity", "rotors", "thrust_curve", "torque_constant",
                        "rpm_range", "motor_time_constant", "dt"},
                {"source"});
  QuadrotorModel m;
  check_name(j.at("name"));
  m.name = j.at("name").get<std::string>();
  if (j.contains("source")) {
    if (!j.at("source").is_string()) fail("source", "must be a string, got " + show(j.at("source")));
    m.source = j.at("source").get<std::string>();
  }

  const auto positive = [&](const char* key) {
    const double x = number(j, key, key);
    if (!(x > 0)) fail(key, "must be positive, got " + show(j.at(key)));
    return x;
  };
  m.mass = positive("mass");
  m.motor_time_constant = positive("motor_time_constant");
  m.dt = positive("dt");
  within(m.mass, 0, kMaxMass, "mass", " kg", j.at("mass"));
  within(m.dt, 0, kMaxDt, "dt", " s", j.at("dt"));
  // The rotor lag is integrated with the RK4 step: stable for a time constant down to
  // dt / 2.78, so at least half a step.
  within(m.motor_time_constant, m.dt / 2, kMaxMotorTimeConstant, "motor_time_constant", " s (at least dt / 2)",
         j.at("motor_time_constant"));
  m.torque_constant = number(j, "torque_constant", "torque_constant");

  const json& inertia = j.at("inertia");
  if (!inertia.is_array() || inertia.size() != 3) fail("inertia", "must be a 3x3 array, got " + show(inertia));
  for (int i = 0; i < 3; ++i)
    m.inertia.row(i) = vector_of<3>(inertia[i], "inertia[" + std::to_string(i) + "]").transpose();
  const double scale = m.inertia.cwiseAbs().maxCoeff();
  if (!(m.inertia - m.inertia.transpose()).isZero(1e-9 * scale))
    fail("inertia", "must be symmetric, got " + show(inertia));
  if (Eigen::LLT<Eigen::Matrix3d>(m.inertia).info() != Eigen::Success || !(scale > 0))
    fail("inertia", "must be positive definite, got " + show(inertia));

  m.gravity = vector_of<3>(j.at("gravity"), "gravity");
  within(m.gravity.norm(), 0, kMaxGravity, "gravity", " m/s^2 in magnitude", j.at("gravity"));

  const json& rotors = j.at("rotors");
  if (!rotors.is_array() || rotors.size() != kRotors)
    fail("rotors", "must be an array of " + std::to_string(kRotors) + " rotors, got " + show(rotors));
  for (int i = 0; i < kRotors; ++i) {
    const std::string where = "rotors[" + std::to_string(i) + "]";
    expect_fields(rotors[i], where, {"position", "thrust_direction", "torque_direction"});
    auto& r = m.rotors[i];
    r.position = vector_of<3>(rotors[i].at("position"), where + ".position");
    r.thrust_direction = vector_of<3>(rotors[i].at("thrust_direction"), where + ".thrust_direction");
    r.torque_direction = vector_of<3>(rotors[i].at("torque_direction"), where + ".torque_direction");
    if (std::abs(r.thrust_direction.norm() - 1) > 1e-6)
      fail(where + ".thrust_direction", "must be a unit vector, got " + show(rotors[i].at("thrust_direction")));
    if (!(r.thrust_direction.z() > 0))
      fail(where + ".thrust_direction", "must point upwards in the body frame (z > 0), got " +
                                            show(rotors[i].at("thrust_direction")));
  }

  const Eigen::Vector3d k = vector_of<3>(j.at("thrust_curve"), "thrust_curve");
  m.thrust_curve = {k[0], k[1], k[2]};
  const Eigen::Vector2d range = vector_of<2>(j.at("rpm_range"), "rpm_range");
  m.rpm_min = range[0];
  m.rpm_max = range[1];
  if (m.rpm_min < 0 || !(m.rpm_max > m.rpm_min) || m.rpm_max > kMaxRpm)
    fail("rpm_range", "must be [min, max] with 0 <= min < max <= " + std::to_string(static_cast<int>(kMaxRpm)) +
                          ", got " + show(j.at("rpm_range")));
  if (!(m.thrust(m.rpm_max) > m.thrust(m.rpm_min)))
    fail("thrust_curve", "must give more thrust at the top of the RPM range than at the bottom, got " +
                             show(j.at("thrust_curve")));
  return m;
}

QuadrotorModel load_model_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError("cannot open model file " + path);
  json j;
  try {
    j = parse_json(in);
  } catch (const json::exception& e) {
    throw ModelError("model file " + path + " is not valid JSON: " + e.what());
  }
  return model_from_json(j);
}

void save_model_file(const QuadrotorModel& model, const std::string& path) {
  write_file_atomically(path, model_to_json(model).dump(2) + "\n");
}

}  // namespace rotorlab

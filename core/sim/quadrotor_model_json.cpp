#include "core/sim/quadrotor_model_json.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {
namespace {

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

double number(const json& object, const std::string& key, const std::string& field) {
  const json& v = object.at(key);
  if (!v.is_number()) fail(field, "must be a number, got " + show(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "must be finite, got " + show(v));
  return x;
}

double element(const json& array, int i, const std::string& field) {
  const json& v = array[i];
  if (!v.is_number()) fail(field, "must be a number, got " + show(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "must be finite, got " + show(v));
  return x;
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
  }

  const Eigen::Vector3d k = vector_of<3>(j.at("thrust_curve"), "thrust_curve");
  m.thrust_curve = {k[0], k[1], k[2]};
  const Eigen::Vector2d range = vector_of<2>(j.at("rpm_range"), "rpm_range");
  m.rpm_min = range[0];
  m.rpm_max = range[1];
  if (m.rpm_min < 0 || !(m.rpm_max > m.rpm_min))
    fail("rpm_range", "must be [min, max] with 0 <= min < max, got " + show(j.at("rpm_range")));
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
  } catch (const json::parse_error& e) {
    throw ModelError("model file " + path + " is not valid JSON: " + e.what());
  }
  return model_from_json(j);
}

void save_model_file(const QuadrotorModel& model, const std::string& path) {
  write_file_atomically(path, model_to_json(model).dump(2) + "\n");
}

}  // namespace rotorlab

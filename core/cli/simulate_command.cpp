// `rotorlab simulate`: replays action sequences from given initial states through the
// dynamics (no noise, no disturbance), for system identification and model checks.
// Input: JSON Lines, one rollout per line; output: one JSON line per rollout.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/cli/commands.hpp"
#include "core/cli/simulate_line.hpp"
#include "core/sim/quadrotor_dynamics.hpp"
#include "core/sim/quadrotor_model_json.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab::cli {
namespace {

using nlohmann::json;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void read_numbers(const json& v, const std::string& field, float* out, size_t n) {
  if (!v.is_array() || v.size() != n)
    throw InputError("field " + field + " must be an array of " + std::to_string(n) + " numbers, got " + v.dump());
  for (size_t i = 0; i < n; ++i) {
    const std::string where = field + "[" + std::to_string(i) + "]";
    if (!v[i].is_number()) throw InputError("field " + where + " must be a number, got " + v[i].dump());
    const double x = v[i].get<double>();
    if (!std::isfinite(x)) throw InputError("field " + where + " must be finite, got " + v[i].dump());
    out[i] = static_cast<float>(x);
  }
}

void append(std::string& out, float x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, result.ptr);
}

}  // namespace

std::string simulate_line(const std::string& line, const DynamicsConstants<float>& constants) {
  json rollout;
  try {
    rollout = parse_json(line);
  } catch (const json::exception& e) {  // syntax errors, and numbers beyond double range
    throw InputError(std::string("malformed JSON: ") + e.what());
  }
  if (!rollout.is_object()) throw InputError("a rollout must be a JSON object");
  for (const auto& [key, value] : rollout.items())
    if (key != "state" && key != "actions") throw InputError("unknown field " + key);
  if (!rollout.contains("state")) throw InputError("field state is missing");
  const json& st = rollout.at("state");
  if (!st.is_object()) throw InputError("field state must be an object");
  for (const auto& [key, value] : st.items())
    if (key != "position" && key != "orientation" && key != "linear_velocity" && key != "angular_velocity" &&
        key != "rpm")
      throw InputError("unknown field state." + key);
  QuadrotorState<float> s;
  const auto field = [&](const char* key, float* out, size_t n) {
    if (!st.contains(key)) throw InputError(std::string("field state.") + key + " is missing");
    read_numbers(st.at(key), std::string("state.") + key, out, n);
  };
  field("position", s.position(), 3);
  field("orientation", s.orientation(), 4);
  field("linear_velocity", s.linear_velocity(), 3);
  field("angular_velocity", s.angular_velocity(), 3);
  field("rpm", s.rpm(), 4);
  const float norm = std::sqrt(s.orientation()[0] * s.orientation()[0] + s.orientation()[1] * s.orientation()[1] +
                               s.orientation()[2] * s.orientation()[2] + s.orientation()[3] * s.orientation()[3]);
  if (std::abs(norm - 1) > 1e-3f)
    throw InputError("field state.orientation must be a unit quaternion (w, x, y, z), its norm is " +
                     std::to_string(norm));
  for (int i = 0; i < 4; ++i) s.orientation()[i] /= norm;
  // The dynamics clamp rotor speeds to the model's range after each step; a start outside
  // it is not a state the model can be in.
  for (int i = 0; i < 4; ++i)
    if (!(s.rpm()[i] >= constants.rpm_min && s.rpm()[i] <= constants.rpm_max))
      throw InputError("field state.rpm[" + std::to_string(i) + "] must be within the model's RPM range [" +
                       std::to_string(static_cast<int>(constants.rpm_min)) + ", " +
                       std::to_string(static_cast<int>(constants.rpm_max)) + "], got " + std::to_string(s.rpm()[i]));

  if (!rollout.contains("actions")) throw InputError("field actions is missing");
  const json& actions = rollout.at("actions");
  if (!actions.is_array()) throw InputError("field actions must be an array of [a0, a1, a2, a3]");
  const Disturbance<float> none{};
  std::string out = "{\"states\":[";
  for (size_t t = 0; t < actions.size(); ++t) {
    float a[4];
    read_numbers(actions[t], "actions[" + std::to_string(t) + "]", a, 4);
    rk4_step(constants, s, a, none);
    // JSON has no inf or NaN: a state that overflowed is an error, not output.
    for (int k = 0; k < QuadrotorState<float>::kSize; ++k)
      if (!std::isfinite(s[k]))
        throw InputError("the state after actions[" + std::to_string(t) +
                         "] is not finite: the simulation diverged (rotor speeds or velocities beyond float range)");
    out += t ? ",[" : "[";
    for (int k = 0; k < QuadrotorState<float>::kSize; ++k) {
      if (k) out += ',';
      append(out, s[k]);
    }
    out += ']';
  }
  return out + "]}";
}

namespace {

int run_simulate(const std::string& input, const std::string& model_path) {
  const QuadrotorModel model = model_path.empty() ? crazyflie_model() : model_option(model_path);
  const DynamicsConstants<float> constants(model);
  std::ifstream file;
  if (!input.empty() && input != "-") {
    if (std::filesystem::is_directory(input)) throw CommandError("cannot read " + input + ": it is a folder");
    file.open(input);
    if (!file) throw CommandError("cannot open " + input);
  }
  std::istream& in = file.is_open() ? file : std::cin;
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      std::cout << simulate_line(line, constants) << '\n';
    } catch (const std::exception& e) {
      std::cout.flush();
      throw CommandError("line " + std::to_string(number) + ": " + e.what());
    }
    if (!std::cout) throw CommandError("cannot write the output after line " + std::to_string(number) + " (disk full?)");
  }
  // getline's failure is also how a read error ends the loop; only end of input is success.
  if (in.bad() || !in.eof() || (&in == &std::cin && std::ferror(stdin))) throw CommandError("cannot read " + (input.empty() ? std::string("standard input") : input));
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Replay action sequences from given states (JSON Lines in, JSON Lines out)");
  static std::string input, model;
  cmd->add_option("input", input, "JSON Lines file (default: standard input)");
  cmd->add_option("--model", model, "Airframe: a preset (rotorlab model list) or a model JSON file (default: crazyflie)");
  cmd->callback([] { run_simulate(input, model); });
}

}  // namespace rotorlab::cli

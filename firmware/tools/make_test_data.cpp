// Writes the inputs of the firmware cross-check (firmware_qemu_matches_host):
//   --header FILE  a policy header: a random 146 -> 64 -> 64 -> 4 actor through
//                  rotorlab::write_policy_header (until a trained one is available), or a copy
//                  of --policy FILE (e.g. DIR/policy.h from `rotorlab train`);
//   --data FILE    rotorlab_test_data.h: a recorded input sequence for the controller (1 kHz
//                  estimator/gyro/setpoint/motor samples with trigger packets), and
//                  observations recorded by running the portable controller over it;
//   --airframe NAME  the airframe of the random header and of the recording (crazyflie or
//                  crazyflie_brushless, default crazyflie).
// The input sequence is a synthetic flight (no simulator is linked here) that walks the
// controller through every mode: warm-up from the ground, policy, clipping, trigger timeout,
// in-air hand-over and a NaN fault. A later software-in-the-loop recording can replace it.
#include "core/nn/policy_header.hpp"

extern "C" {
#include "rotorlab_controller.h"
}

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

// Column layout of rotorlab_test_inputs; mirrored as #defines in the generated file.
enum Field {
  kTrigger = 0,
  kPosition = 1,
  kVelocity = 4,
  kQuaternion = 7,
  kGyro = 11,
  kHasSetpoint = 14,
  kSetpointPosition = 15,
  kSetpointVelocity = 18,
  kStockMotor = 21,
  kFields = 25,
};

constexpr int kTicks = 1200;          // 1.2 s at the stabiliser's 1 kHz
constexpr int kObservationStride = 8; // every 8th policy call is kept as a recorded observation

std::string c_float(float value) {
  if (std::isnan(value)) return "NAN";
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "-INFINITY";
  char buffer[48];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 9);
  std::string text(buffer, result.ptr);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text + "f";
}

rotorlab::PolicyHeaderInfo random_policy(std::uint32_t seed, const rotorlab_airframe_t& airframe) {
  std::mt19937 rng(seed);
  rotorlab::PolicyHeaderInfo info;
  info.action_history = 32;
  info.observation_dim = 18 + 4 * 32;
  info.seed = seed;
  info.steps = 0;
  info.airframe = airframe.name;
  info.rpm_min = airframe.rpm_min;
  info.rpm_max = airframe.rpm_max;
  info.activation = rotorlab::PolicyActivation::fast_tanh;
  // The recipe's integral action, so the cross-check runs the firmware's layout-2 path.
  info.position_integral_gain = 0.25f;
  info.position_integral_limit = 0.3f;
  const int sizes[] = {146, 64, 64, 4};
  for (int l = 0; l < 3; ++l) {
    rotorlab::PolicyHeaderLayer layer;
    layer.inputs = sizes[l];
    layer.outputs = sizes[l + 1];
    // The trainer's initialisation U(+-1/sqrt(fan_in)).
    std::uniform_real_distribution<float> u(-1.0f / std::sqrt(static_cast<float>(layer.inputs)),
                                            1.0f / std::sqrt(static_cast<float>(layer.inputs)));
    for (int i = 0; i < layer.inputs * layer.outputs; ++i) layer.weight.push_back(u(rng));
    for (int i = 0; i < layer.outputs; ++i) layer.bias.push_back(u(rng));
    info.layers.push_back(layer);
  }
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int i = 0; i < info.observation_dim; ++i) info.test_observation.push_back(u(rng));
  info.test_action = rotorlab::policy_header_forward(info, info.test_observation.data(), info.test_observation.size());
  return info;
}

// One synthetic flight sample per tick (see the file comment for the script).
std::vector<std::vector<float>> synthetic_inputs(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::vector<std::vector<float>> rows;
  const double two_pi = 6.283185307179586;
  for (int tick = 0; tick < kTicks; ++tick) {
    std::vector<float> row(kFields, 0.0f);
    const double t = tick * 1e-3;
    // Trigger packets every 50 ms: first episode 20..720 (warm-up from the ground, then the
    // policy; the trigger times out at 921), second episode from 1000 (in the air).
    const bool first = tick >= 20 && tick <= 720 && (tick - 20) % 50 == 0;
    const bool second = tick >= 1000 && (tick - 1000) % 50 == 0;
    row[kTrigger] = (first || second) ? 1.0f : 0.0f;

    const double sp[3] = {0.0, 0.0, 1.0};
    double offset[3] = {0.15 * std::sin(two_pi * 0.5 * t), 0.1 * std::cos(two_pi * 0.7 * t) - 0.1,
                        0.08 * std::sin(two_pi * 0.3 * t)};
    double velocity[3] = {0.15 * two_pi * 0.5 * std::cos(two_pi * 0.5 * t), -0.1 * two_pi * 0.7 * std::sin(two_pi * 0.7 * t),
                          0.08 * two_pi * 0.3 * std::cos(two_pi * 0.3 * t)};
    if (tick >= 600 && tick < 650) offset[0] += 0.7;   // beyond the 0.5 m clip
    if (tick >= 650 && tick < 700) velocity[1] -= 3.0; // beyond the 2 m/s clip
    for (int i = 0; i < 3; ++i) {
      row[kPosition + i] = static_cast<float>(sp[i] + offset[i] + 1e-3 * noise(rng));
      row[kVelocity + i] = static_cast<float>(velocity[i] + 2e-3 * noise(rng));
      row[kSetpointPosition + i] = static_cast<float>(sp[i]);
      row[kSetpointVelocity + i] = 0.0f;
    }
    row[kHasSetpoint] = 1.0f;

    const double roll = 0.3 * std::sin(two_pi * 0.8 * t);
    const double pitch = 0.25 * std::cos(two_pi * 0.6 * t);
    const double yaw = 0.5 * t;
    const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
    const double cp = std::cos(pitch / 2), sp_ = std::sin(pitch / 2);
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    row[kQuaternion + 0] = static_cast<float>(cr * cp * cy + sr * sp_ * sy);
    row[kQuaternion + 1] = static_cast<float>(sr * cp * cy - cr * sp_ * sy);
    row[kQuaternion + 2] = static_cast<float>(cr * sp_ * cy + sr * cp * sy);
    row[kQuaternion + 3] = static_cast<float>(cr * cp * sy - sr * sp_ * cy);
    if (tick == 1160) row[kQuaternion + 0] = NAN;  // a broken estimate: the policy must cut the motors

    const double rad_to_deg = 57.29577951308232;
    row[kGyro + 0] = static_cast<float>(rad_to_deg * 0.3 * two_pi * 0.8 * std::cos(two_pi * 0.8 * t) + 0.5 * noise(rng));
    row[kGyro + 1] = static_cast<float>(-rad_to_deg * 0.25 * two_pi * 0.6 * std::sin(two_pi * 0.6 * t) + 0.5 * noise(rng));
    row[kGyro + 2] = static_cast<float>(rad_to_deg * 0.5 + 0.5 * noise(rng));

    // On the ground (motors off) for the first episode, stock controller hovering (motors
    // near hover) before the second.
    const float stock = tick >= 940 ? 42000.0f : 0.0f;
    for (int k = 0; k < 4; ++k) row[kStockMotor + k] = stock + (stock > 0 ? 150.0f * k : 0.0f);
    rows.push_back(row);
  }
  return rows;
}

// Runs the portable controller over the inputs with a stand-in policy and keeps the
// observations it builds: realistic histories (shifted at 100 Hz, means of 500 Hz outputs).
struct Recorder {
  static std::vector<std::vector<float>>* observations;
  static int observation_dim;
  static int calls;
  static void eval(const float* observation, float* action) {
    if (calls % kObservationStride == 0) observations->emplace_back(observation, observation + observation_dim);
    for (int i = 0; i < 4; ++i) action[i] = 0.334f + 0.05f * std::sin(0.07f * static_cast<float>(calls) + static_cast<float>(i));
    ++calls;
  }
};
std::vector<std::vector<float>>* Recorder::observations = nullptr;
int Recorder::observation_dim = 0;
int Recorder::calls = 0;

// The header's observation layout and integral action, so the recording runs what the
// firmware will.
struct Layout {
  int layout;
  float gain, limit;
};

std::vector<std::vector<float>> record_observations(const std::vector<std::vector<float>>& inputs, int action_history,
                                                    int control_hz, const rotorlab_airframe_t& airframe,
                                                    const Layout& layout) {
  std::vector<std::vector<float>> observations;
  Recorder::observations = &observations;
  Recorder::observation_dim = 18 + 4 * action_history;
  Recorder::calls = 0;
  rotorlab_policy_t policy{&Recorder::eval,  Recorder::observation_dim, action_history, control_hz,
                           airframe.name,     airframe.rpm_min,          airframe.rpm_max,
                           layout.layout,     layout.gain,               layout.limit};
  rotorlab_config_t config;
  rotorlab_config_default(&config);
  config.airframe = &airframe;
  rotorlab_controller_t controller;
  if (rotorlab_controller_init(&controller, &config, &policy) != 0) throw std::runtime_error("controller init failed");
  for (std::size_t tick = 0; tick < inputs.size(); ++tick) {
    const std::vector<float>& row = inputs[tick];
    rotorlab_input_t input{};
    input.now_us = static_cast<std::uint32_t>(tick * 1000);
    for (int i = 0; i < 3; ++i) {
      input.state.position[i] = row[kPosition + i];
      input.state.velocity[i] = row[kVelocity + i];
      input.state.gyro_deg_s[i] = row[kGyro + i];
      input.setpoint_position[i] = row[kSetpointPosition + i];
      input.setpoint_velocity[i] = row[kSetpointVelocity + i];
    }
    for (int i = 0; i < 4; ++i) {
      input.state.quaternion[i] = row[kQuaternion + i];
      input.stock_motor[i] = static_cast<std::uint16_t>(row[kStockMotor + i]);
    }
    input.has_setpoint = row[kHasSetpoint] != 0.0f;
    if (row[kTrigger] != 0.0f) rotorlab_controller_trigger(&controller, input.now_us);
    rotorlab_output_t output;
    rotorlab_controller_step(&controller, &input, &output);
  }
  return observations;
}

int read_define(const std::string& text, const std::string& name) {
  const std::regex pattern("#define " + name + " ([0-9]+)");
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) throw std::runtime_error("policy header has no " + name);
  return std::stoi(match[1]);
}

float read_float_define(const std::string& text, const std::string& name) {
  const std::regex pattern("#define " + name + " ([-+0-9.eE]+)f?");
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) throw std::runtime_error("policy header has no " + name);
  return std::stof(match[1]);
}

Layout read_layout(const std::string& header) {
  return {read_define(header, "ROTORLAB_POLICY_OBSERVATION_LAYOUT"),
          read_float_define(header, "ROTORLAB_POLICY_POSITION_INTEGRAL_GAIN"),
          read_float_define(header, "ROTORLAB_POLICY_POSITION_INTEGRAL_LIMIT")};
}

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << file.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << text;
    if (!file) throw std::runtime_error("cannot write " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename to " + path);
}

void write_matrix(std::ostream& out, const std::string& name, const std::string& rows, const std::string& columns,
                  const std::vector<std::vector<float>>& values) {
  out << "static const float " << name << "[" << rows << "][" << columns << "] = {\n";
  for (const auto& row : values) {
    out << "  {";
    for (std::size_t i = 0; i < row.size(); ++i) out << (i % 8 == 0 && i > 0 ? "\n   " : " ") << c_float(row[i]) << ",";
    out << "},\n";
  }
  out << "};\n\n";
}

std::string test_data_header(const std::vector<std::vector<float>>& inputs,
                             const std::vector<std::vector<float>>& observations, int observation_dim) {
  std::ostringstream out;
  out << "/* Written by rotorlab_firmware_make_test_data: recorded inputs of the firmware cross-check. */\n"
         "#ifndef ROTORLAB_TEST_DATA_H\n#define ROTORLAB_TEST_DATA_H\n\n#include <math.h>\n\n"
      << "#define ROTORLAB_TEST_IN_TRIGGER " << kTrigger << "\n"
      << "#define ROTORLAB_TEST_IN_POSITION " << kPosition << "\n"
      << "#define ROTORLAB_TEST_IN_VELOCITY " << kVelocity << "\n"
      << "#define ROTORLAB_TEST_IN_QUATERNION " << kQuaternion << "\n"
      << "#define ROTORLAB_TEST_IN_GYRO " << kGyro << "\n"
      << "#define ROTORLAB_TEST_IN_HAS_SETPOINT " << kHasSetpoint << "\n"
      << "#define ROTORLAB_TEST_IN_SETPOINT_POSITION " << kSetpointPosition << "\n"
      << "#define ROTORLAB_TEST_IN_SETPOINT_VELOCITY " << kSetpointVelocity << "\n"
      << "#define ROTORLAB_TEST_IN_STOCK_MOTOR " << kStockMotor << "\n"
      << "#define ROTORLAB_TEST_IN_FIELDS " << kFields << "\n"
      << "#define ROTORLAB_TEST_INPUT_COUNT " << inputs.size() << "u\n"
      << "#define ROTORLAB_TEST_OBSERVATION_COUNT " << observations.size() << "u\n"
      << "#define ROTORLAB_TEST_OBSERVATION_DIM " << observation_dim << "\n\n";
  out << "/* one row per 1 kHz tick: trigger, position[3], velocity[3], quaternion wxyz[4], gyro deg/s[3],\n"
         " * has_setpoint, setpoint position[3], setpoint velocity[3], stock motor M1..M4[4] */\n";
  write_matrix(out, "rotorlab_test_inputs", "ROTORLAB_TEST_INPUT_COUNT", "ROTORLAB_TEST_IN_FIELDS", inputs);
  out << "/* observations the controller built from those inputs (every " << kObservationStride << "th policy call) */\n";
  write_matrix(out, "rotorlab_test_observations", "ROTORLAB_TEST_OBSERVATION_COUNT", "ROTORLAB_TEST_OBSERVATION_DIM",
               observations);
  out << "#endif /* ROTORLAB_TEST_DATA_H */\n";
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string header_path, data_path, policy_path;
  const rotorlab_airframe_t* airframe = &rotorlab_airframe_crazyflie;
  std::uint32_t seed = 2024;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "missing value for " << arg << "\n";
      return 2;
    }
    if (arg == "--header") {
      header_path = argv[++i];
    } else if (arg == "--data") {
      data_path = argv[++i];
    } else if (arg == "--policy") {
      policy_path = argv[++i];
    } else if (arg == "--airframe") {
      const std::string name = argv[++i];
      if (name == rotorlab_airframe_crazyflie_brushless.name) airframe = &rotorlab_airframe_crazyflie_brushless;
      else if (name != rotorlab_airframe_crazyflie.name) {
        std::cerr << "unknown airframe " << name << " (crazyflie or crazyflie_brushless)\n";
        return 2;
      }
    } else if (arg == "--seed") {
      seed = static_cast<std::uint32_t>(std::stoul(argv[++i]));
    } else {
      std::cerr << "unknown argument " << arg << "\n";
      return 2;
    }
  }
  if (header_path.empty() || data_path.empty()) {
    std::cerr << "usage: " << argv[0] << " --header OUT.h --data OUT.h [--policy TRAINED.h] [--airframe NAME] [--seed N]\n";
    return 2;
  }
  try {
    std::string header;
    if (policy_path.empty()) {
      header = rotorlab::write_policy_header(random_policy(seed, *airframe));
    } else {
      header = read_text(policy_path);
    }
    const int history = read_define(header, "ROTORLAB_POLICY_ACTION_HISTORY");
    const int control_hz = read_define(header, "ROTORLAB_POLICY_CONTROL_HZ");
    const auto inputs = synthetic_inputs(seed);
    const auto observations = record_observations(inputs, history, control_hz, *airframe, read_layout(header));
    write_text(header_path, header);
    write_text(data_path, test_data_header(inputs, observations, 18 + 4 * history));
  } catch (const std::exception& e) {
    std::cerr << "rotorlab_firmware_make_test_data: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

#include "core/nn/policy_header.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/util/atomic_file.hpp"

namespace rotorlab {
namespace {

// The pair must agree with the header's forward pass; the trainer's own pass (Eigen, other
// summation order, maybe another tanh kernel) differs by ~1e-6, a wrong layer order or
// activation by far more.
constexpr float kTestPairTolerance = 1e-4f;
constexpr int kMaxControlHz = 1000000;

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("write_policy_header: " + what);
}

std::string layer_name(std::size_t l) { return "layers[" + std::to_string(l) + "]"; }

void check_finite(const std::vector<float>& values, const std::string& field) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream s;
      s << field << "[" << i << "] is not finite (" << values[i] << ")";
      fail(s.str());
    }
  }
}

// A name that lands inside a comment (and the airframe's also in a string literal): kept to
// characters that can break neither ("*/", quotes, backslashes and newlines would).
void validate_name(const char* field, const std::string& name) {
  if (name.size() > 64) fail(std::string(field) + " is longer than 64 characters");
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) fail(std::string(field) + " \"" + name + "\" may only contain letters, digits, '_', '-' and '.'");
  }
}

float activate(PolicyActivation activation, float x) {
  if (activation == PolicyActivation::tanh) return std::tanh(x);
  // Same operations, same order as the header's rotorlab_policy_activation.
  if (x > 3.0f) {
    x = 3.0f;
  } else if (x < -3.0f) {
    x = -3.0f;
  }
  return x * (27.0f + x * x) / (27.0f + 9.0f * x * x);
}

void validate(const PolicyHeaderInfo& info) {
  if (info.action_dim <= 0) fail("action_dim must be positive (got " + std::to_string(info.action_dim) + ")");
  if (info.action_history < 0) fail("action_history must not be negative (got " + std::to_string(info.action_history) + ")");
  // The reader's range too (read_policy_header): the firmware's control loop runs at most at 1 MHz.
  if (info.control_hz <= 0 || info.control_hz > kMaxControlHz)
    fail("control_hz must be 1 to " + std::to_string(kMaxControlHz) + " (got " + std::to_string(info.control_hz) + ")");
  if (info.steps < 0) fail("steps must not be negative (got " + std::to_string(info.steps) + ")");
  // The header documents the actor layout 18 + N_H * action_dim; a different size means the
  // comment block (and the firmware's observation builder) would lie.
  const long expected_obs = 18L + static_cast<long>(info.action_dim) * info.action_history;
  if (info.observation_dim != expected_obs) {
    fail("observation_dim (" + std::to_string(info.observation_dim) + ") must be 18 + action_dim * action_history = " +
         std::to_string(expected_obs));
  }
  if (info.airframe.empty()) fail("airframe is empty");
  validate_name("airframe", info.airframe);
  validate_name("algorithm", info.algorithm);
  if (info.notes.size() > static_cast<size_t>(kMaxPolicyHeaderNotes))
    fail("notes: at most " + std::to_string(kMaxPolicyHeaderNotes) + " lines, got " + std::to_string(info.notes.size()));
  for (const std::string& note : info.notes) {
    // Inside the comment block: nothing that ends it or starts a line of its own.
    bool printable = note.size() <= 300 && note.rfind("Network: ", 0) != 0 && note.find("*/") == std::string::npos;
    for (char c : note) printable = printable && c >= 0x20 && c < 0x7f;
    if (!printable)
      fail("notes: a line must be printable ASCII of at most 300 characters without \"*/\" (got \"" +
           note.substr(0, 60) + "\")");
  }
  if (!(std::isfinite(info.rpm_min) && std::isfinite(info.rpm_max) && info.rpm_min >= 0 && info.rpm_max > info.rpm_min))
    fail("rpm_min, rpm_max must be finite with 0 <= rpm_min < rpm_max (got " + std::to_string(info.rpm_min) + ", " +
         std::to_string(info.rpm_max) + ")");
  if (!(info.position_integral_gain >= 0) || !std::isfinite(info.position_integral_gain))
    fail("position_integral_gain must be finite and not negative (got " + std::to_string(info.position_integral_gain) + ")");
  if (info.position_integral_gain > 0 &&
      (!(info.position_integral_limit > 0) || !std::isfinite(info.position_integral_limit)))
    fail("position_integral_limit must be positive and finite with integral action (got " +
         std::to_string(info.position_integral_limit) + ")");
  if (info.activation != PolicyActivation::fast_tanh && info.activation != PolicyActivation::tanh) {
    fail("activation is not a known PolicyActivation");
  }
  if (info.layers.empty()) fail("layers is empty");
  for (std::size_t l = 0; l < info.layers.size(); ++l) {
    const PolicyHeaderLayer& layer = info.layers[l];
    const std::string name = layer_name(l);
    if (layer.inputs <= 0) fail(name + ".inputs must be positive (got " + std::to_string(layer.inputs) + ")");
    if (layer.outputs <= 0) fail(name + ".outputs must be positive (got " + std::to_string(layer.outputs) + ")");
    if (l == 0 && layer.inputs != info.observation_dim) {
      fail(name + ".inputs (" + std::to_string(layer.inputs) + ") must equal observation_dim (" +
           std::to_string(info.observation_dim) + ")");
    }
    if (l > 0 && layer.inputs != info.layers[l - 1].outputs) {
      fail(name + ".inputs (" + std::to_string(layer.inputs) + ") must equal " + layer_name(l - 1) + ".outputs (" +
           std::to_string(info.layers[l - 1].outputs) + ")");
    }
    const std::size_t weights = static_cast<std::size_t>(layer.inputs) * static_cast<std::size_t>(layer.outputs);
    if (layer.weight.size() != weights) {
      fail(name + ".weight has " + std::to_string(layer.weight.size()) + " values, expected outputs * inputs = " +
           std::to_string(weights));
    }
    if (layer.bias.size() != static_cast<std::size_t>(layer.outputs)) {
      fail(name + ".bias has " + std::to_string(layer.bias.size()) + " values, expected outputs = " +
           std::to_string(layer.outputs));
    }
    check_finite(layer.weight, name + ".weight");
    check_finite(layer.bias, name + ".bias");
  }
  if (info.layers.back().outputs != info.action_dim) {
    fail(layer_name(info.layers.size() - 1) + ".outputs (" + std::to_string(info.layers.back().outputs) +
         ") must equal action_dim (" + std::to_string(info.action_dim) + ")");
  }
  if (info.test_observation.size() != static_cast<std::size_t>(info.observation_dim)) {
    fail("test_observation has " + std::to_string(info.test_observation.size()) + " values, expected observation_dim = " +
         std::to_string(info.observation_dim));
  }
  if (info.test_action.size() != static_cast<std::size_t>(info.action_dim)) {
    fail("test_action has " + std::to_string(info.test_action.size()) + " values, expected action_dim = " +
         std::to_string(info.action_dim));
  }
  check_finite(info.test_observation, "test_observation");
  check_finite(info.test_action, "test_action");
  const std::vector<float> action = policy_header_forward(info, info.test_observation.data(), info.test_observation.size());
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (std::fabs(action[i] - info.test_action[i]) > kTestPairTolerance) {
      std::ostringstream s;
      s.precision(9);
      s << "test_action[" << i << "] (" << info.test_action[i] << ") differs from the network's output for "
        << "test_observation (" << action[i] << "): wrong layer order, activation or test pair";
      fail(s.str());
    }
  }
}

// Shortest text that reads back as the same float: %.9g digits always round-trip a float.
// std::to_chars is used because it ignores the C locale (a ',' decimal point would break C).
// libc++ before 14 (Emscripten 3.1.6) has no floating-point to_chars; its libc knows only
// the "C" locale, so snprintf is as safe there.
std::string c_float(float value) {
  char buffer[48];
#if defined(_LIBCPP_VERSION) && _LIBCPP_VERSION < 14000
  const int n = std::snprintf(buffer, sizeof(buffer), "%.9g", static_cast<double>(value));
  if (n <= 0 || n >= static_cast<int>(sizeof(buffer))) throw std::runtime_error("write_policy_header: cannot format a float");
  std::string text(buffer, static_cast<std::size_t>(n));
#else
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 9);
  if (result.ec != std::errc()) throw std::runtime_error("write_policy_header: cannot format a float");
  std::string text(buffer, result.ptr);
#endif
  // "1" or "-0" would read as integers; a float literal needs a '.' or an exponent.
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text + "f";
}

void write_array(std::ostream& out, const std::string& name, const std::string& size_expr,
                 const std::vector<float>& values, int row_length, const char* row_label) {
  out << "static const float " << name << "[" << size_expr << "] ROTORLAB_POLICY_MAYBE_UNUSED = {\n";
  constexpr int kPerLine = 8;
  for (std::size_t start = 0; start < values.size(); start += static_cast<std::size_t>(row_length)) {
    if (row_label != nullptr) out << "  /* " << row_label << " " << start / static_cast<std::size_t>(row_length) << " */\n";
    const std::size_t end = std::min(values.size(), start + static_cast<std::size_t>(row_length));
    for (std::size_t i = start; i < end; i += kPerLine) {
      out << " ";
      for (std::size_t j = i; j < std::min(end, i + kPerLine); ++j) out << " " << c_float(values[j]) << ",";
      out << "\n";
    }
  }
  out << "};\n\n";
}

const char* activation_name(PolicyActivation activation) {
  return activation == PolicyActivation::tanh ? "tanh" : "fast_tanh";
}

void write_comment_block(std::ostream& out, const PolicyHeaderInfo& info, long parameters) {
  const int nh = info.action_history;
  const int ad = info.action_dim;
  out << "/*\n"
         " * rotorlab policy header, written by rotorlab::write_policy_header. Do not edit by hand.\n"
         " * Self-contained C99 (also valid C++): no dynamic memory, no other file needed";
  out << (info.activation == PolicyActivation::tanh ? " (math.h for tanhf).\n" : ".\n");
  out << " *\n"
         " * Training run: ";
  if (!info.algorithm.empty()) out << info.algorithm << ", ";
  out << "seed " << info.seed << ", " << info.steps << " steps, airframe \"" << info.airframe << "\".\n";
  for (const std::string& note : info.notes) out << " * " << note << "\n";
  out << " * Network: ";
  out << info.layers.front().inputs;
  for (const PolicyHeaderLayer& layer : info.layers) out << " -> " << layer.outputs;
  out << " (" << parameters << " float parameters), dense layers y = act(W x + b),\n"
      << " * activation " << activation_name(info.activation) << " after every layer, hidden and output";
  if (info.activation == PolicyActivation::fast_tanh) {
    out << ":\n * fast tanh = x clamped to [-3, 3], then x * (27 + x*x) / (27 + 9*x*x).\n";
  } else {
    out << " (tanhf).\n";
  }
  out << " * Weights are row-major [out][in]: element (o, i) of layer k at rotorlab_policy_layerK_weight[o * in + i].\n"
         " *\n"
         " * Observation, ROTORLAB_POLICY_OBS_DIM = "
      << info.observation_dim
      << " floats, in this order (world frame z up; body frame x forward, y left, z up):\n"
      << (info.position_integral_gain > 0
              ? " *   [0..2]    p + s  position error = position - target, m, world frame, plus the\n"
                " *                integral action s: each control step s += GAIN * dt * p, then s is\n"
                " *                clamped to +-LIMIT per axis (ROTORLAB_POLICY_POSITION_INTEGRAL_*), s = 0\n"
                " *                when the policy takes over; p is the clipped error (layout 2)\n"
              : " *   [0..2]    p  position error = position - target, m, world frame (layout 1)\n")
      << " *   [3..11]   R  rotation matrix R(q) body to world, row-major (R00 R01 R02 R10 ... R22),\n"
         " *                q = (w, x, y, z) Hamilton, as the state estimator reports it\n"
         " *   [12..14]  v  linear velocity (minus target velocity), m/s, world frame\n"
         " *   [15..17]  w  angular velocity, rad/s, body frame (the gyro, converted from deg/s)\n";
  if (nh > 0) {
    out << " *   [18.." << info.observation_dim - 1 << "] H  action history, " << nh << " x " << ad
        << ", oldest first, newest last, each in [-1, 1], one entry per\n"
           " *                1/"
        << info.control_hz << " s step; the newest entry is the previous step's action (no noise on it)\n";
  } else {
    out << " *   (no action history: N_H = 0)\n";
  }
  out << " * Training covered |p_i| <= 0.6 m; deploy with p clipped to +-0.5 m and v to +-2 m/s.\n"
         " *\n"
         " * Action, ROTORLAB_POLICY_ACTION_DIM = "
      << ad << " floats in [-1, 1], one per rotor, at " << info.control_hz
      << " Hz:\n"
         " *   rotor speed setpoint [RPM] = RPM_MIN + (a + 1) / 2 * (RPM_MAX - RPM_MIN), range ["
      << c_float(info.rpm_min) << ", " << c_float(info.rpm_max)
      << "] RPM\n"
         " *   on the Crazyflie: motor PWM ratio = setpoint / RPM_MAX * 65535   (RPM assumed proportional to PWM)\n"
         " *   The firmware (firmware/) refuses at boot a header whose ROTORLAB_POLICY_AIRFRAME is not the\n"
         " *   airframe it was built for.\n"
         " *\n"
         " * Rotor order (body frame), thrust along +z, yaw torque direction:\n"
         " *   a[0]  r0  front-right (+x, -y)  yaw -z   Crazyflie M1\n"
         " *   a[1]  r1  back-right  (-x, -y)  yaw +z   Crazyflie M2\n"
         " *   a[2]  r2  back-left   (-x, +y)  yaw -z   Crazyflie M3\n"
         " *   a[3]  r3  front-left  (+x, +y)  yaw +z   Crazyflie M4\n"
         " *\n"
         " * Use: float action[ROTORLAB_POLICY_ACTION_DIM]; rotorlab_policy_eval(obs, action);\n"
         " * rotorlab_policy_self_test(1e-5f) checks rotorlab_policy_test_obs against\n"
         " * rotorlab_policy_test_action (the trainer's own output) on the target.\n"
         " */\n\n";
}

}  // namespace

std::vector<float> policy_header_forward(const PolicyHeaderInfo& info, const float* observation,
                                         std::size_t observation_size) {
  if (info.layers.empty()) throw std::invalid_argument("policy_header_forward: no layers");
  if (observation_size != static_cast<std::size_t>(info.layers.front().inputs)) {
    throw std::invalid_argument("policy_header_forward: observation has " + std::to_string(observation_size) +
                                " values, the first layer takes " + std::to_string(info.layers.front().inputs));
  }
  std::vector<float> input(observation, observation + observation_size);
  std::vector<float> output;
  for (const PolicyHeaderLayer& layer : info.layers) {
    output.assign(static_cast<std::size_t>(layer.outputs), 0.0f);
    for (int o = 0; o < layer.outputs; ++o) {
      const float* row = layer.weight.data() + static_cast<std::size_t>(o) * static_cast<std::size_t>(layer.inputs);
      float acc = layer.bias[static_cast<std::size_t>(o)];
      for (int i = 0; i < layer.inputs; ++i) acc += row[i] * input[static_cast<std::size_t>(i)];
      output[static_cast<std::size_t>(o)] = activate(info.activation, acc);
    }
    input.swap(output);
  }
  return input;
}

std::string write_policy_header(const PolicyHeaderInfo& info) {
  validate(info);

  long parameters = 0;
  int max_hidden = 0;
  for (std::size_t l = 0; l < info.layers.size(); ++l) {
    parameters += static_cast<long>(info.layers[l].inputs) * info.layers[l].outputs + info.layers[l].outputs;
    if (l + 1 < info.layers.size()) max_hidden = std::max(max_hidden, info.layers[l].outputs);
  }
  const std::size_t n_layers = info.layers.size();

  std::ostringstream out;
  write_comment_block(out, info, parameters);
  out << "#ifndef ROTORLAB_POLICY_H\n#define ROTORLAB_POLICY_H\n\n";
  if (info.activation == PolicyActivation::tanh) out << "#include <math.h>\n\n";

  out << "#define ROTORLAB_POLICY_OBS_DIM " << info.observation_dim << "\n"
      << "#define ROTORLAB_POLICY_ACTION_DIM " << info.action_dim << "\n"
      << "#define ROTORLAB_POLICY_ACTION_HISTORY " << info.action_history << "\n"
      << "#define ROTORLAB_POLICY_CONTROL_HZ " << info.control_hz << "\n"
      << "#define ROTORLAB_POLICY_NUM_LAYERS " << n_layers << "\n";
  for (std::size_t l = 0; l < n_layers; ++l) {
    out << "#define ROTORLAB_POLICY_LAYER" << l << "_INPUTS " << info.layers[l].inputs << "\n"
        << "#define ROTORLAB_POLICY_LAYER" << l << "_OUTPUTS " << info.layers[l].outputs << "\n";
  }
  out << "#define ROTORLAB_POLICY_MAX_HIDDEN " << max_hidden << " /* widest hidden layer: eval's stack buffers */\n"
      << "#define ROTORLAB_POLICY_NUM_PARAMETERS " << parameters << "\n"
      << "#define ROTORLAB_POLICY_FAST_TANH " << (info.activation == PolicyActivation::fast_tanh ? 1 : 0) << "\n"
      << "#define ROTORLAB_POLICY_SEED " << info.seed << "ULL\n"
      << "#define ROTORLAB_POLICY_STEPS " << info.steps << "LL\n";
  if (!info.algorithm.empty()) out << "#define ROTORLAB_POLICY_ALGORITHM \"" << info.algorithm << "\"\n";
  out << "#define ROTORLAB_POLICY_AIRFRAME \"" << info.airframe << "\"\n"
      << "#define ROTORLAB_POLICY_RPM_MIN " << c_float(info.rpm_min) << "\n"
      << "#define ROTORLAB_POLICY_RPM_MAX " << c_float(info.rpm_max) << "\n"
      << "/* what observation[0..2] holds: 1 p, 2 p + s (integral action); a firmware refuses others */\n"
      << "#define ROTORLAB_POLICY_OBSERVATION_LAYOUT " << (info.position_integral_gain > 0 ? 2 : 1) << "\n"
      << "#define ROTORLAB_POLICY_POSITION_INTEGRAL_GAIN " << c_float(info.position_integral_gain) << " /* 1/s */\n"
      << "#define ROTORLAB_POLICY_POSITION_INTEGRAL_LIMIT " << c_float(info.position_integral_limit) << " /* m */\n\n";

  // C warns about unused static const arrays (-Wunused-const-variable is part of -Wall for C),
  // and a file that only needs the test pair, or only eval, must still build with -Werror.
  out << "#if defined(__GNUC__) || defined(__clang__)\n"
         "#define ROTORLAB_POLICY_MAYBE_UNUSED __attribute__((unused))\n"
         "#else\n"
         "#define ROTORLAB_POLICY_MAYBE_UNUSED\n"
         "#endif\n\n";
  // A microcontroller task stack can be smaller than eval's two hidden-layer buffers.
  out << "/* Storage class of eval's hidden-layer buffers (2 x ROTORLAB_POLICY_MAX_HIDDEN floats): on the\n"
         " * stack by default (reentrant). Define it as static before including this header to move\n"
         " * them to .bss on a small task stack; eval is then not reentrant. */\n"
         "#ifndef ROTORLAB_POLICY_BUFFER_STORAGE\n"
         "#define ROTORLAB_POLICY_BUFFER_STORAGE\n"
         "#endif\n\n";

  for (std::size_t l = 0; l < n_layers; ++l) {
    const PolicyHeaderLayer& layer = info.layers[l];
    const std::string prefix = "rotorlab_policy_layer" + std::to_string(l);
    const std::string in = "ROTORLAB_POLICY_LAYER" + std::to_string(l) + "_INPUTS";
    const std::string outs = "ROTORLAB_POLICY_LAYER" + std::to_string(l) + "_OUTPUTS";
    out << "/* layer " << l << ": " << layer.inputs << " -> " << layer.outputs << " */\n";
    write_array(out, prefix + "_weight", outs + " * " + in, layer.weight, layer.inputs, "output");
    write_array(out, prefix + "_bias", outs, layer.bias, layer.outputs, nullptr);
  }
  out << "/* test pair: a real observation and the trainer's action for it */\n";
  write_array(out, "rotorlab_policy_test_obs", "ROTORLAB_POLICY_OBS_DIM", info.test_observation, info.observation_dim,
              nullptr);
  write_array(out, "rotorlab_policy_test_action", "ROTORLAB_POLICY_ACTION_DIM", info.test_action, info.action_dim,
              nullptr);

  out << "static inline float rotorlab_policy_activation(float x)\n{\n";
  if (info.activation == PolicyActivation::tanh) {
    out << "  return tanhf(x);\n";
  } else {
    out << "  /* fast tanh, exactly as in training; NaN passes through so callers can detect it */\n"
           "  if (x > 3.0f) {\n    x = 3.0f;\n  } else if (x < -3.0f) {\n    x = -3.0f;\n  }\n"
           "  return x * (27.0f + x * x) / (27.0f + 9.0f * x * x);\n";
  }
  out << "}\n\n";

  out << "/* out[o] = act(bias[o] + sum_i weight[o * inputs + i] * in[i]) */\n"
         "static inline void rotorlab_policy_dense(const float *weight, const float *bias, int inputs, int outputs,\n"
         "                                         const float *in, float *out)\n{\n"
         "  int o;\n"
         "  int i;\n"
         "  for (o = 0; o < outputs; ++o) {\n"
         "    const float *row = weight + o * inputs;\n"
         "    float acc = bias[o];\n"
         "    for (i = 0; i < inputs; ++i) {\n"
         "      acc += row[i] * in[i];\n"
         "    }\n"
         "    out[o] = rotorlab_policy_activation(acc);\n"
         "  }\n"
         "}\n\n";

  out << "/* obs: ROTORLAB_POLICY_OBS_DIM floats (layout above); action: ROTORLAB_POLICY_ACTION_DIM floats in [-1, 1] */\n"
         "static inline void rotorlab_policy_eval(const float *obs, float *action)\n{\n";
  // Two ping-pong buffers on the stack, only as many as the depth needs.
  if (n_layers >= 2) out << "  ROTORLAB_POLICY_BUFFER_STORAGE float buffer_a[ROTORLAB_POLICY_MAX_HIDDEN];\n";
  if (n_layers >= 3) out << "  ROTORLAB_POLICY_BUFFER_STORAGE float buffer_b[ROTORLAB_POLICY_MAX_HIDDEN];\n";
  for (std::size_t l = 0; l < n_layers; ++l) {
    const std::string src = l == 0 ? "obs" : ((l - 1) % 2 == 0 ? "buffer_a" : "buffer_b");
    const std::string dst = l + 1 == n_layers ? "action" : (l % 2 == 0 ? "buffer_a" : "buffer_b");
    out << "  rotorlab_policy_dense(rotorlab_policy_layer" << l << "_weight, rotorlab_policy_layer" << l
        << "_bias, ROTORLAB_POLICY_LAYER" << l << "_INPUTS,\n"
        << "                        ROTORLAB_POLICY_LAYER" << l << "_OUTPUTS, " << src << ", " << dst << ");\n";
  }
  out << "}\n\n";

  out << "/* 1 when rotorlab_policy_eval reproduces the test pair to within tolerance (NaN fails) */\n"
         "static inline int rotorlab_policy_self_test(float tolerance)\n{\n"
         "  float action[ROTORLAB_POLICY_ACTION_DIM];\n"
         "  int i;\n"
         "  rotorlab_policy_eval(rotorlab_policy_test_obs, action);\n"
         "  for (i = 0; i < ROTORLAB_POLICY_ACTION_DIM; ++i) {\n"
         "    const float difference = action[i] - rotorlab_policy_test_action[i];\n"
         "    if (!(difference <= tolerance && difference >= -tolerance)) {\n"
         "      return 0;\n"
         "    }\n"
         "  }\n"
         "  return 1;\n"
         "}\n\n"
         "#endif /* ROTORLAB_POLICY_H */\n";
  return out.str();
}

void save_policy_header(const PolicyHeaderInfo& info, const std::string& path) {
  write_file_atomically(path, write_policy_header(info));  // every file rotorlab writes goes this way
}

namespace {

[[noreturn]] void unreadable(const std::string& what) {
  throw std::invalid_argument("not a rotorlab policy header: " + what);
}

// The value text of `#define NAME value` (up to a comment or the line's end).
std::string define_value(const std::string& text, const std::string& name) {
  const std::string key = "\n#define " + name + " ";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) unreadable("it has no " + name);
  const std::size_t start = at + key.size();
  std::size_t end = text.find('\n', start);
  if (end == std::string::npos) end = text.size();
  std::string value = text.substr(start, end - start);
  const std::size_t comment = value.find(" /*");
  if (comment != std::string::npos) value.resize(comment);
  return value;
}

std::string define_string(const std::string& text, const std::string& name) {
  const std::string v = define_value(text, name);
  if (v.size() < 2 || v.front() != '"' || v.back() != '"') unreadable(name + " is not a string");
  return v.substr(1, v.size() - 2);
}

long long define_integer(const std::string& text, const std::string& name, long long lo, long long hi) {
  const std::string v = define_value(text, name);
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  if (end == v.c_str() || errno != 0 || n < lo || n > hi) unreadable(name + " is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]: " + v);
  return n;
}

float parse_c_float(const std::string& token, const std::string& where) {
  if (token.empty() || token.back() != 'f') unreadable(where + " holds \"" + token + "\", not a float literal");
  char* end = nullptr;
  const float v = std::strtof(token.c_str(), &end);
  if (end != token.c_str() + token.size() - 1) unreadable(where + " holds \"" + token + "\", not a float literal");
  return v;
}

// The numbers of `static const float NAME[...] ... = { ... };`, comments skipped.
std::vector<float> array_values(const std::string& text, const std::string& name, std::size_t count) {
  const std::size_t at = text.find("static const float " + name + "[");
  if (at == std::string::npos) unreadable("it has no array " + name);
  const std::size_t open = text.find("= {", at), close = text.find("};", at);
  if (open == std::string::npos || close == std::string::npos || close < open) unreadable("array " + name + " is not closed");
  std::vector<float> values;
  values.reserve(count);
  std::string token;
  for (std::size_t i = open + 3; i < close; ++i) {
    const char c = text[i];
    if (c == '/' && i + 1 < close && text[i + 1] == '*') {
      const std::size_t end = text.find("*/", i + 2);
      if (end == std::string::npos || end > close) unreadable("array " + name + " has an open comment");
      i = end + 1;
    } else if (c == ',') {
      values.push_back(parse_c_float(token, name));
      token.clear();
      if (values.size() > count) unreadable("array " + name + " holds more than " + std::to_string(count) + " values");
    } else if (!std::isspace(static_cast<unsigned char>(c))) {
      token += c;
    }
  }
  if (!token.empty() || values.size() != count)
    unreadable("array " + name + " holds " + std::to_string(values.size()) + " values, its size says " + std::to_string(count));
  return values;
}

}  // namespace

PolicyHeaderInfo read_policy_header(const std::string& text) {
  if (text.rfind("/*\n * rotorlab policy header", 0) != 0) unreadable("it does not start with rotorlab's comment block");
  PolicyHeaderInfo info;
  constexpr long long kMaxDim = 1 << 20;
  info.observation_dim = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_OBS_DIM", 1, kMaxDim));
  info.action_dim = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_ACTION_DIM", 1, 64));
  info.action_history = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_ACTION_HISTORY", 0, kMaxDim));
  info.control_hz = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_CONTROL_HZ", 1, kMaxControlHz));
  const int layers = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_NUM_LAYERS", 1, 64));
  info.activation = define_integer(text, "ROTORLAB_POLICY_FAST_TANH", 0, 1) ? PolicyActivation::fast_tanh : PolicyActivation::tanh;
  const std::string seed = define_value(text, "ROTORLAB_POLICY_SEED");
  info.seed = std::strtoull(seed.c_str(), nullptr, 10);
  info.steps = define_integer(text, "ROTORLAB_POLICY_STEPS", 0, std::numeric_limits<long long>::max());
  // The lines between the training run's and the network's (headers written before notes have none).
  {
    const std::size_t run = text.find("\n * Training run: ");
    const std::size_t first = run == std::string::npos ? run : text.find('\n', run + 1);
    const std::size_t network = text.find("\n * Network: ");
    if (first != std::string::npos && network != std::string::npos && first <= network)
      for (std::size_t at = first; at < network && static_cast<int>(info.notes.size()) <= kMaxPolicyHeaderNotes;) {
        const std::size_t end = text.find('\n', at + 1);
        const std::string line = text.substr(at + 1, end - at - 1);
        if (line.rfind(" * ", 0) != 0) unreadable("its comment block has a line that is not part of it");
        info.notes.push_back(line.substr(3));
        at = end;
      }
  }
  // Headers written before the algorithm was recorded have none.
  if (text.find("\n#define ROTORLAB_POLICY_ALGORITHM ") != std::string::npos)
    info.algorithm = define_string(text, "ROTORLAB_POLICY_ALGORITHM");
  info.airframe = define_string(text, "ROTORLAB_POLICY_AIRFRAME");
  info.rpm_min = parse_c_float(define_value(text, "ROTORLAB_POLICY_RPM_MIN"), "ROTORLAB_POLICY_RPM_MIN");
  info.rpm_max = parse_c_float(define_value(text, "ROTORLAB_POLICY_RPM_MAX"), "ROTORLAB_POLICY_RPM_MAX");
  info.position_integral_gain =
      parse_c_float(define_value(text, "ROTORLAB_POLICY_POSITION_INTEGRAL_GAIN"), "ROTORLAB_POLICY_POSITION_INTEGRAL_GAIN");
  info.position_integral_limit =
      parse_c_float(define_value(text, "ROTORLAB_POLICY_POSITION_INTEGRAL_LIMIT"), "ROTORLAB_POLICY_POSITION_INTEGRAL_LIMIT");
  for (int l = 0; l < layers; ++l) {
    const std::string k = std::to_string(l);
    PolicyHeaderLayer layer;
    layer.inputs = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_LAYER" + k + "_INPUTS", 1, kMaxDim));
    layer.outputs = static_cast<int>(define_integer(text, "ROTORLAB_POLICY_LAYER" + k + "_OUTPUTS", 1, kMaxDim));
    layer.weight = array_values(text, "rotorlab_policy_layer" + k + "_weight",
                                static_cast<std::size_t>(layer.inputs) * static_cast<std::size_t>(layer.outputs));
    layer.bias = array_values(text, "rotorlab_policy_layer" + k + "_bias", static_cast<std::size_t>(layer.outputs));
    info.layers.push_back(std::move(layer));
  }
  info.test_observation = array_values(text, "rotorlab_policy_test_obs", static_cast<std::size_t>(info.observation_dim));
  info.test_action = array_values(text, "rotorlab_policy_test_action", static_cast<std::size_t>(info.action_dim));
  // The writer validates (dimensions, finite values, the test pair) and renders: a header
  // it wrote comes back byte for byte, so any difference is an edit or damage.
  std::string again;
  try {
    again = write_policy_header(info);
  } catch (const std::invalid_argument& e) {
    unreadable(e.what());
  }
  if (again != text) {
    std::size_t at = 0;
    while (at < again.size() && at < text.size() && again[at] == text[at]) ++at;
    const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
    unreadable("it differs from what rotorlab writes for the same values from line " + std::to_string(line) +
               " on (edited by hand, or damaged)");
  }
  return info;
}

}  // namespace rotorlab

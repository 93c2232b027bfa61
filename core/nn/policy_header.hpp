// Policy export to a firmware-ready C header: the contract between the trainer (and the
// browser's download button) and the Crazyflie firmware in firmware/.
//
// The writer is deliberately independent of the network classes: whoever holds a trained
// actor copies its layers into PolicyHeaderInfo and calls write_policy_header. That keeps
// the header format testable on its own and lets the firmware build against a header
// without linking any of the training code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rotorlab {

// One dense layer y = act(W x + b).
struct PolicyHeaderLayer {
  int inputs = 0;
  int outputs = 0;
  std::vector<float> weight;  // row-major [outputs][inputs]: element (o, i) at o * inputs + i
  std::vector<float> bias;    // [outputs]
};

// The actor applies the same tanh-like activation after every layer, hidden and output.
enum class PolicyActivation {
  fast_tanh,  // the reference's rational approximation: clamp x to [-3, 3], x (27 + x^2) / (27 + 9 x^2)
  tanh,       // exact tanh (tanhf in the header)
};

struct PolicyHeaderInfo {
  int observation_dim = 0;  // 18 + action_dim * action_history
  int action_dim = 4;
  int action_history = 0;   // N_H, entries of action_dim each
  int control_hz = 100;     // rate the policy was trained at (the history's rate)
  uint64_t seed = 0;
  int64_t steps = 0;
  std::string algorithm;     // what trained it, the configuration's name ("td3", "sac"); may be empty
  // Lines for the comment block after the training run's (e.g. the flight readiness table):
  // printable ASCII, no "*/", at most kMaxPolicyHeaderNotes lines of 300 characters.
  std::vector<std::string> notes;
  std::string airframe;      // the model's name, e.g. "crazyflie_brushless"; letters, digits, '_', '-', '.'
  float rpm_min = 0, rpm_max = 21702;  // the model's rotor speed range: a = -1 and a = 1 command these
  PolicyActivation activation = PolicyActivation::fast_tanh;
  // Integral action (core/mdp/position_integral.hpp): gain k_i in 1/s, 0 for none, and the
  // bound on the shift in m. With it the header's observation layout is 2 (p + s), else 1.
  float position_integral_gain = 0;
  float position_integral_limit = 0;
  std::vector<PolicyHeaderLayer> layers;  // first takes observation_dim, last gives action_dim
  std::vector<float> test_observation;    // a real observation ...
  std::vector<float> test_action;         // ... and the trainer's own action for it
};

constexpr int kMaxPolicyHeaderNotes = 100;

// Renders the header. Validates first (dimensions chain, array sizes, finite values, the
// test pair agreeing with the network) and throws std::invalid_argument naming the field.
std::string write_policy_header(const PolicyHeaderInfo& info);

// write_policy_header to a file, atomically (temporary file, then rename), so a reader never
// sees half a header. Throws std::invalid_argument on bad input, std::runtime_error on I/O.
void save_policy_header(const PolicyHeaderInfo& info, const std::string& path);

// A header's contents back from its text, e.g. a file downloaded from the page, so that the
// trainer can fly exactly what the drone will (`rotorlab eval --header`). Only a header this
// writer produced reads: the parsed contents are written again and must give the same text,
// so a hand-edited or truncated file is refused (std::invalid_argument, saying where).
PolicyHeaderInfo read_policy_header(const std::string& text);

// The forward pass the header implements, in the header's own float arithmetic and order.
// Used by the writer to check the test pair and by host tools that need the header's
// actions without compiling it. Expects a validated layout (throws if observation is short).
std::vector<float> policy_header_forward(const PolicyHeaderInfo& info, const float* observation,
                                         std::size_t observation_size);

}  // namespace rotorlab

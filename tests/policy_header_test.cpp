// The exported C header is the contract with the firmware: it must compile warning-free as
// strict C99 and as C++, store every float exactly, and compute what the trainer computes.
// These tests write a header, compile it with the system's cc and c++ into a tiny program,
// run it and compare against a reference forward pass written here, independently of the
// writer's own.
#include "core/nn/policy_header.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rotorlab::PolicyActivation;
using rotorlab::PolicyHeaderInfo;
using rotorlab::PolicyHeaderLayer;

float reference_activation(PolicyActivation activation, float x) {
  if (activation == PolicyActivation::tanh) return std::tanh(x);
  const float c = std::fmin(3.0f, std::fmax(-3.0f, x));
  return c * (27.0f + c * c) / (27.0f + 9.0f * c * c);
}

// Accumulates in double: an independent check of the header's float arithmetic, which must
// land within 1e-5 of the exact result.
std::vector<float> reference_forward(const PolicyHeaderInfo& info, const std::vector<float>& obs) {
  std::vector<float> x = obs;
  for (const PolicyHeaderLayer& layer : info.layers) {
    std::vector<float> y(static_cast<std::size_t>(layer.outputs));
    for (int o = 0; o < layer.outputs; ++o) {
      double acc = layer.bias[static_cast<std::size_t>(o)];
      for (int i = 0; i < layer.inputs; ++i) {
        acc += static_cast<double>(layer.weight[static_cast<std::size_t>(o * layer.inputs + i)]) * x[static_cast<std::size_t>(i)];
      }
      y[static_cast<std::size_t>(o)] = reference_activation(info.activation, static_cast<float>(acc));
    }
    x = y;
  }
  return x;
}

PolicyHeaderLayer random_layer(std::mt19937& rng, int inputs, int outputs) {
  PolicyHeaderLayer layer;
  layer.inputs = inputs;
  layer.outputs = outputs;
  // The trainer's initialisation, scaled up so that some pre-activations leave [-3, 3] and
  // the fast tanh's clamp is exercised.
  const float bound = 2.5f / std::sqrt(static_cast<float>(inputs));
  std::uniform_real_distribution<float> u(-bound, bound);
  for (int i = 0; i < inputs * outputs; ++i) layer.weight.push_back(u(rng));
  for (int i = 0; i < outputs; ++i) layer.bias.push_back(u(rng));
  return layer;
}

std::vector<float> random_observation(std::mt19937& rng, int dim) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> obs(static_cast<std::size_t>(dim));
  for (float& v : obs) v = u(rng);
  return obs;
}

PolicyHeaderInfo random_policy(PolicyActivation activation, std::uint32_t seed) {
  std::mt19937 rng(seed);
  PolicyHeaderInfo info;
  info.action_history = 32;
  info.observation_dim = 18 + 4 * 32;
  info.seed = seed;
  info.steps = 300000;
  info.airframe = "crazyflie";
  info.activation = activation;
  info.layers.push_back(random_layer(rng, 146, 64));
  info.layers.push_back(random_layer(rng, 64, 64));
  info.layers.push_back(random_layer(rng, 64, 4));
  info.test_observation = random_observation(rng, info.observation_dim);
  info.test_action = reference_forward(info, info.test_observation);
  return info;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(ROTORLAB_BINARY_DIR) / "policy_header_test" / name;
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  ASSERT_TRUE(file.good()) << "cannot write " << path;
}

std::string read_file(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream s;
  s << file.rdbuf();
  return s.str();
}

// Reads observations from stdin and prints the actions; with argument "params", prints every
// layer-0 weight instead, to check that the header stores floats exactly.
const char* kProgram = R"(#include <stdio.h>
#include <string.h>
#include "rotorlab_policy.h"

int main(int argc, char **argv)
{
  float obs[ROTORLAB_POLICY_OBS_DIM];
  float action[ROTORLAB_POLICY_ACTION_DIM];
  int i;
  if (argc > 1 && strcmp(argv[1], "params") == 0) {
    for (i = 0; i < ROTORLAB_POLICY_LAYER0_INPUTS * ROTORLAB_POLICY_LAYER0_OUTPUTS; ++i) {
      printf("%.9g\n", (double)rotorlab_policy_layer0_weight[i]);
    }
    return 0;
  }
  if (!rotorlab_policy_self_test(1e-5f)) {
    fprintf(stderr, "self test failed\n");
    return 2;
  }
  for (;;) {
    for (i = 0; i < ROTORLAB_POLICY_OBS_DIM; ++i) {
      if (scanf("%f", &obs[i]) != 1) {
        return i == 0 ? 0 : 3;
      }
    }
    rotorlab_policy_eval(obs, action);
    for (i = 0; i < ROTORLAB_POLICY_ACTION_DIM; ++i) {
      printf("%.9g ", (double)action[i]);
    }
    printf("\n");
  }
}
)";

struct Compiler {
  std::string name;
  std::string command;  // compiler and flags; source and output are appended
  std::string source;   // file name of the program
};

std::vector<Compiler> compilers() {
  // The Crazyflie firmware builds with -Wdouble-promotion; -Wshadow and -Wconversion keep the
  // header clean for projects stricter than ours.
  const std::string warnings = " -Wall -Wextra -Werror -Wdouble-promotion -Wshadow -Wconversion ";
  return {
      {"c99", "cc -std=c99 -pedantic" + warnings + "-O2", "main.c"},
      {"cxx17", "c++ -std=c++17" + warnings + "-O2", "main.cpp"},
      // As the firmware includes it: GNU C, -Os, hidden-layer buffers moved off the stack.
      {"gnu11_static", "cc -std=gnu11 -Os -DROTORLAB_POLICY_BUFFER_STORAGE=static" + warnings, "main_static.c"},
  };
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return status;
}

// Compiles the program against the header in dir; returns the path of the binary.
fs::path build_program(const fs::path& dir, const Compiler& compiler) {
  write_file(dir / compiler.source, kProgram);
  const fs::path binary = dir / ("prog_" + compiler.name);
  const fs::path log = dir / ("build_" + compiler.name + ".log");
  const std::string command = compiler.command + " -I" + dir.string() + " " + (dir / compiler.source).string() +
                              " -o " + binary.string() + " -lm > " + log.string() + " 2>&1";
  const int status = run(command);
  EXPECT_EQ(status, 0) << command << "\n" << read_file(log);
  return binary;
}

std::vector<std::vector<float>> parse_rows(const std::string& text) {
  std::vector<std::vector<float>> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream values(line);
    std::vector<float> row;
    float v;
    while (values >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

void expect_header_reproduces_reference(PolicyActivation activation, const std::string& name) {
  const PolicyHeaderInfo info = random_policy(activation, 17);
  const fs::path dir = scratch_dir(name);
  write_file(dir / "rotorlab_policy.h", rotorlab::write_policy_header(info));

  std::mt19937 rng(99);
  std::vector<std::vector<float>> observations;
  for (int n = 0; n < 200; ++n) {
    std::vector<float> obs = random_observation(rng, info.observation_dim);
    if (n % 4 == 0) {
      for (float& v : obs) v *= 4.0f;  // saturates layers: the clamp and the tails of tanh
    }
    observations.push_back(obs);
  }
  std::ostringstream input;
  input.precision(9);
  for (const auto& obs : observations) {
    for (float v : obs) input << v << " ";
    input << "\n";
  }
  write_file(dir / "observations.txt", input.str());

  for (const Compiler& compiler : compilers()) {
    SCOPED_TRACE(compiler.name);
    const fs::path binary = build_program(dir, compiler);
    const fs::path output = dir / ("actions_" + compiler.name + ".txt");
    ASSERT_EQ(run(binary.string() + " < " + (dir / "observations.txt").string() + " > " + output.string()), 0);
    const auto actions = parse_rows(read_file(output));
    ASSERT_EQ(actions.size(), observations.size());
    for (std::size_t n = 0; n < observations.size(); ++n) {
      const std::vector<float> expected = reference_forward(info, observations[n]);
      ASSERT_EQ(actions[n].size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_NEAR(actions[n][i], expected[i], 1e-5) << "observation " << n << " action " << i;
        EXPECT_LE(std::fabs(actions[n][i]), 1.0f);
      }
    }
  }
}

TEST(PolicyHeader, FastTanhHeaderCompilesStrictlyAndMatchesReference) {
  expect_header_reproduces_reference(PolicyActivation::fast_tanh, "fast_tanh");
}

TEST(PolicyHeader, ExactTanhHeaderCompilesStrictlyAndMatchesReference) {
  expect_header_reproduces_reference(PolicyActivation::tanh, "tanh");
}

TEST(PolicyHeader, StoresEveryFloatExactly) {
  PolicyHeaderInfo info = random_policy(PolicyActivation::fast_tanh, 5);
  // Values whose text form is awkward: integers (need ".0"), negative zero, subnormals, the
  // largest float, and 9-significant-digit values. None may change on the way through C.
  std::vector<float>& w = info.layers[0].weight;
  w[0] = 1.0f;
  w[1] = -0.0f;
  w[2] = 1e-40f;
  w[3] = -3.40282347e38f;
  w[4] = 0.1f;
  w[5] = std::nextafter(1.0f, 2.0f);
  w[6] = 16777217.0f;  // rounds to 16777216 as float; must stay exactly that
  w[7] = -2.0f;
  // The extreme weights would saturate layer 0 for the test observation; zero its inputs.
  for (int i = 0; i < 8; ++i) info.test_observation[static_cast<std::size_t>(i)] = 0.0f;
  info.test_action = reference_forward(info, info.test_observation);

  const fs::path dir = scratch_dir("exact_floats");
  write_file(dir / "rotorlab_policy.h", rotorlab::write_policy_header(info));
  const fs::path binary = build_program(dir, compilers()[0]);
  const fs::path output = dir / "params.txt";
  ASSERT_EQ(run(binary.string() + " params > " + output.string()), 0);
  std::istringstream values(read_file(output));
  std::string token;
  std::size_t n = 0;
  while (values >> token) {
    ASSERT_LT(n, w.size());
    const float parsed = std::strtof(token.c_str(), nullptr);
    EXPECT_EQ(parsed, w[n]) << "weight " << n << " printed as " << token;
    EXPECT_EQ(std::signbit(parsed), std::signbit(w[n])) << "weight " << n;
    ++n;
  }
  EXPECT_EQ(n, w.size());
}

TEST(PolicyHeader, DocumentsContractInHeader) {
  const PolicyHeaderInfo info = random_policy(PolicyActivation::fast_tanh, 3);
  const std::string text = rotorlab::write_policy_header(info);
  for (const char* needle : {"#define ROTORLAB_POLICY_OBS_DIM 146", "#define ROTORLAB_POLICY_ACTION_DIM 4",
                             "#define ROTORLAB_POLICY_ACTION_HISTORY 32", "#define ROTORLAB_POLICY_CONTROL_HZ 100",
                             "static inline void rotorlab_policy_eval(const float *obs, float *action)",
                             "static const float rotorlab_policy_test_obs[", "static const float rotorlab_policy_test_action[",
                             "seed 3, 300000 steps, airframe \"crazyflie\"", "#define ROTORLAB_POLICY_AIRFRAME \"crazyflie\"",
                             "#define ROTORLAB_POLICY_RPM_MIN 0.0f", "#define ROTORLAB_POLICY_RPM_MAX 21702.0f",
                             "RPM_MIN + (a + 1) / 2 * (RPM_MAX - RPM_MIN)", "setpoint / RPM_MAX * 65535",
                             "front-right", "oldest first, newest last", "body frame", "world frame", "#ifndef ROTORLAB_POLICY_H"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << "missing: " << needle;
  }
  // No dynamic memory and nothing but math.h (for exact tanh) may be pulled in.
  EXPECT_EQ(text.find("malloc"), std::string::npos);
  EXPECT_EQ(text.find("#include"), std::string::npos);
}

TEST(PolicyHeader, SaysItsObservationLayoutAndIntegralAction) {
  PolicyHeaderInfo info = random_policy(PolicyActivation::fast_tanh, 3);
  std::string text = rotorlab::write_policy_header(info);
  EXPECT_NE(text.find("#define ROTORLAB_POLICY_OBSERVATION_LAYOUT 1\n"), std::string::npos);
  EXPECT_NE(text.find("(layout 1)"), std::string::npos);
  info.position_integral_gain = 0.25f;
  info.position_integral_limit = 0.3f;
  text = rotorlab::write_policy_header(info);
  for (const char* needle : {"#define ROTORLAB_POLICY_OBSERVATION_LAYOUT 2\n",
                             "#define ROTORLAB_POLICY_POSITION_INTEGRAL_GAIN 0.25f",
                             "#define ROTORLAB_POLICY_POSITION_INTEGRAL_LIMIT 0.300000012f", "p + s", "(layout 2)"})
    EXPECT_NE(text.find(needle), std::string::npos) << "missing: " << needle;
}

void expect_invalid(const PolicyHeaderInfo& info, const std::string& needle) {
  try {
    rotorlab::write_policy_header(info);
    ADD_FAILURE() << "no exception; expected one naming " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

TEST(PolicyHeader, RejectsMismatchedDimensions) {
  const PolicyHeaderInfo good = random_policy(PolicyActivation::fast_tanh, 11);
  ASSERT_NO_THROW(rotorlab::write_policy_header(good));

  PolicyHeaderInfo info = good;
  info.layers[1].inputs = 32;
  expect_invalid(info, "layers[1].inputs");

  info = good;
  info.layers[2].outputs = 3;
  info.layers[2].weight.resize(3 * 64);
  info.layers[2].bias.resize(3);
  expect_invalid(info, "action_dim");

  info = good;
  info.layers[0].weight.pop_back();
  expect_invalid(info, "layers[0].weight");

  info = good;
  info.layers[1].bias.push_back(0.0f);
  expect_invalid(info, "layers[1].bias");

  info = good;
  info.observation_dim = 145;
  expect_invalid(info, "observation_dim");

  info = good;
  info.action_history = 16;
  expect_invalid(info, "observation_dim");

  info = good;
  info.test_observation.pop_back();
  expect_invalid(info, "test_observation");

  info = good;
  info.test_action.push_back(0.0f);
  expect_invalid(info, "test_action");

  info = good;
  info.layers.clear();
  expect_invalid(info, "layers");

  info = good;
  info.control_hz = 0;
  expect_invalid(info, "control_hz");

  info = good;
  info.position_integral_gain = -0.5f;
  expect_invalid(info, "position_integral_gain");

  info = good;
  info.position_integral_gain = 0.5f;
  info.position_integral_limit = 0.0f;
  expect_invalid(info, "position_integral_limit");
}

TEST(PolicyHeader, RejectsNonFiniteValues) {
  const PolicyHeaderInfo good = random_policy(PolicyActivation::fast_tanh, 12);

  PolicyHeaderInfo info = good;
  info.layers[0].weight[5] = std::nanf("");
  expect_invalid(info, "layers[0].weight[5]");

  info = good;
  info.layers[2].bias[1] = INFINITY;
  expect_invalid(info, "layers[2].bias[1]");

  info = good;
  info.test_observation[7] = -INFINITY;
  expect_invalid(info, "test_observation[7]");

  info = good;
  info.test_action[0] = std::nanf("");
  expect_invalid(info, "test_action[0]");
}

TEST(PolicyHeader, RejectsTestPairThatDisagreesWithNetwork) {
  PolicyHeaderInfo info = random_policy(PolicyActivation::fast_tanh, 13);
  info.test_action[2] += 0.01f;
  expect_invalid(info, "test_action[2]");

  // The pair computed with one activation does not fit a header declaring the other.
  info = random_policy(PolicyActivation::fast_tanh, 13);
  info.activation = PolicyActivation::tanh;
  expect_invalid(info, "test_action");
}

TEST(PolicyHeader, RejectsNamesThatWouldBreakTheCommentAndAnEmptyRpmRange) {
  PolicyHeaderInfo info = random_policy(PolicyActivation::fast_tanh, 14);
  info.airframe = "paper */ int x;";
  expect_invalid(info, "airframe");
  info.airframe = "";
  expect_invalid(info, "airframe");
  info = random_policy(PolicyActivation::fast_tanh, 14);
  info.algorithm = "sac */ int x;";
  expect_invalid(info, "algorithm");
  info = random_policy(PolicyActivation::fast_tanh, 14);
  info.notes = {"fine", "ends */ the comment"};
  expect_invalid(info, "notes");
  info.notes = {"a\nnew line"};
  expect_invalid(info, "notes");
  info.notes = std::vector<std::string>(rotorlab::kMaxPolicyHeaderNotes + 1, "x");
  expect_invalid(info, "notes");
  info = random_policy(PolicyActivation::fast_tanh, 14);
  info.rpm_min = 22000;
  expect_invalid(info, "rpm_min, rpm_max");
}

TEST(PolicyHeader, SaveWritesTheSameTextAtomically) {
  const PolicyHeaderInfo info = random_policy(PolicyActivation::fast_tanh, 15);
  const fs::path dir = scratch_dir("save");
  const fs::path path = dir / "policy.h";
  rotorlab::save_policy_header(info, path.string());
  EXPECT_EQ(read_file(path), rotorlab::write_policy_header(info));
  EXPECT_FALSE(fs::exists(dir / "policy.h.tmp"));
}

}  // namespace

TEST(PolicyHeader, ReadsBackWhatItWroteAndRefusesAnEditedOrCutHeader) {
  for (const PolicyActivation activation : {PolicyActivation::fast_tanh, PolicyActivation::tanh}) {
    PolicyHeaderInfo info = random_policy(activation, 7);
    info.airframe = "crazyflie_brushless";
    info.seed = 18446744073709551615ull;
    info.steps = 123457;
    info.position_integral_gain = 0.25f;
    info.position_integral_limit = 0.3f;
    info.algorithm = "sac";
    info.notes = {"| condition | passes |", "| nominal | yes |", "ready: 1 of 1 conditions pass"};
    const std::string text = rotorlab::write_policy_header(info);
    EXPECT_NE(text.find("\n * | nominal | yes |\n"), std::string::npos);
    const PolicyHeaderInfo back = rotorlab::read_policy_header(text);
    EXPECT_EQ(rotorlab::write_policy_header(back), text);
    EXPECT_EQ(back.notes, info.notes);
    EXPECT_EQ(back.algorithm, "sac");
    EXPECT_EQ(back.seed, info.seed);
    EXPECT_EQ(back.steps, info.steps);
    EXPECT_EQ(back.airframe, info.airframe);
    EXPECT_EQ(back.activation, activation);
    ASSERT_EQ(back.layers.size(), info.layers.size());
    for (size_t l = 0; l < info.layers.size(); ++l) {
      EXPECT_EQ(back.layers[l].weight, info.layers[l].weight);  // every float, bit for bit
      EXPECT_EQ(back.layers[l].bias, info.layers[l].bias);
    }
    // One changed weight, a cut file and another file are refused, saying why.
    std::string edited = text;
    const size_t at = edited.find("_weight[");
    const size_t digit = edited.find_first_of("123456789", edited.find("= {", at) + 3);
    edited[digit] = edited[digit] == '9' ? '8' : static_cast<char>(edited[digit] + 1);
    EXPECT_THROW(
        {
          try {
            rotorlab::read_policy_header(edited);
          } catch (const std::invalid_argument& e) {
            // the network no longer gives the trainer's own test action
            EXPECT_NE(std::string(e.what()).find("differs from the network's output"), std::string::npos) << e.what();
            throw;
          }
        },
        std::invalid_argument);
    EXPECT_THROW(rotorlab::read_policy_header(text.substr(0, text.size() / 2)), std::invalid_argument);
    // The same values in other text (a comment changed) are refused too: not what rotorlab wrote.
    std::string retitled = text;
    retitled.replace(retitled.find("Do not edit by hand."), 20, "Edited by hand.     ");
    try {
      rotorlab::read_policy_header(retitled);
      ADD_FAILURE() << "an edited header was read";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("from line 2 on (edited by hand, or damaged)"), std::string::npos) << e.what();
    }
    EXPECT_THROW(rotorlab::read_policy_header("int main() { return 0; }\n"), std::invalid_argument);
  }
}

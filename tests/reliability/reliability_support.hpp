#pragma once
// What the reliability tests share: a fresh folder per test, file helpers, the rotorlab
// runner and a short training schedule that still updates the critics and the actor.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/rotorlab_cli.hpp"

namespace reliability {

namespace fs = std::filesystem;

using rotorlab_cli_test::run;
using rotorlab_cli_test::run_env;

inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(ROTORLAB_BINARY_DIR) / "reliability_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_file(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

inline const char* kSmallTd3 = R"({"td3": {"critic_warmup": 500, "actor_warmup": 1000, "batch_size": 32, "hidden_units": 16}})";

// `rotorlab train` of `steps` steps into `out` with the small schedule; returns the exit code.
inline int train_small(const fs::path& out, int seed, int steps, std::string* output = nullptr,
                       const std::string& td3 = kSmallTd3) {
  const fs::path config = out.parent_path() / (out.filename().string() + "_config.json");
  write_file(config, td3);
  return run("train --out " + out.string() + " --config " + config.string() + " --seed " + std::to_string(seed) +
                 " --steps " + std::to_string(steps) + " --eval-interval 1000 --eval-episodes 4 --checkpoint-interval 1000",
             output);
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace reliability

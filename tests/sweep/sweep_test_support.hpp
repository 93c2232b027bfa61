#pragma once
// What the sweep tests share: the executable, the test sweep, a folder per test under
// the build directory (the local sweep's table is read by the resume and Slurm tests),
// and running a command for its exit code and output.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/rotorlab_cli.hpp"

namespace sweep_test {

namespace fs = std::filesystem;

using rotorlab_cli_test::kRotorlab;

inline const std::string kSmallSweep = std::string(ROTORLAB_SOURCE_DIR) + "/tests/sweep/small_sweep.json";
// The local sweep's report.md, the table the other paths must reproduce.
inline const fs::path kState = fs::path(ROTORLAB_BINARY_DIR) / "sweep_tests";
inline const fs::path kLocalTable = kState / "local_table.md";

inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir = kState / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `rotorlab ARGS` (through the shell, arguments as written) with stderr merged.
inline int rotorlab_cli(const std::string& args, std::string* output = nullptr) {
  return rotorlab_cli_test::run(args, output);
}

inline fs::path run_dir(const fs::path& sweep_dir, const std::string& configuration, int seed) {
  return sweep_dir / "runs" / configuration / ("seed_" + std::to_string(seed));
}

}  // namespace sweep_test

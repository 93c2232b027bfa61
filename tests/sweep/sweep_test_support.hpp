#pragma once
// What the sweep tests share: the executable, the test sweep, a folder per test under
// the build directory (the local sweep's table is read by the resume and Slurm tests),
// and running a command for its exit code and output.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sweep_test {

namespace fs = std::filesystem;

inline const std::string kRotorlab = std::string(ROTORLAB_BINARY_DIR) + "/rotorlab";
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
  FILE* pipe = popen((kRotorlab + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  if (output) *output = out;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline fs::path run_dir(const fs::path& sweep_dir, const std::string& configuration, int seed) {
  return sweep_dir / "runs" / configuration / ("seed_" + std::to_string(seed));
}

}  // namespace sweep_test

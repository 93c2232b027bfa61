#pragma once
// Runs the built rotorlab binary for the command-line tests: exit code (128 + the signal
// for a killed process), and standard output and error together.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace rotorlab_cli_test {

const std::string kRotorlab = std::string(ROTORLAB_BINARY_DIR) + "/rotorlab";

// `environment`: assignments for rotorlab alone ("NAME=VALUE ..."). `stdout_to`, when
// given, is where standard output goes instead ("/dev/full", "&-"); the output returned is
// then standard error alone.
inline int run_env(const std::string& environment, const std::string& args, std::string* output = nullptr,
                   const std::string& stdout_to = "") {
  const std::string program = environment.empty() ? kRotorlab : environment + " " + kRotorlab;
  const std::string command = stdout_to.empty() ? program + " " + args + " 2>&1"
                                                : "{ " + program + " " + args + " >" + stdout_to + "; } 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  if (output) *output = out;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline int run(const std::string& args, std::string* output = nullptr, const std::string& stdout_to = "") {
  return run_env("", args, output, stdout_to);
}

// An empty directory of the test's own (named for the process, as ctest runs tests in parallel).
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace rotorlab_cli_test

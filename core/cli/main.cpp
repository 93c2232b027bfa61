// rotorlab: train, evaluate, simulate and benchmark Crazyflie policies from the shell,
// and run sweeps of trainings.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "core/cli/commands.hpp"

namespace {

// Output is complete or the command fails: a full disk or a closed pipe on standard
// output must not end in exit code 0 (std::cout shares stdout's buffer).
bool output_complete() {
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout) {
    std::cerr << "rotorlab: cannot write the output: " << std::strerror(errno ? errno : EIO) << "\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rotorlab: learning to fly a Crazyflie in seconds"};
  app.require_subcommand(1);
  rotorlab::cli::add_simulate_command(app);
  rotorlab::cli::add_train_command(app);
  rotorlab::cli::add_eval_command(app);
  rotorlab::cli::add_export_command(app);
  rotorlab::cli::add_track_command(app);
  rotorlab::cli::add_sweep_command(app);
  rotorlab::cli::add_bench_command(app);
  rotorlab::cli::add_model_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // --help's text goes to standard output, which must take it too
    return output_complete() ? code : 1;
  } catch (const std::exception& e) {
    std::cerr << "rotorlab: " << e.what() << "\n";
    return 1;
  }
  return output_complete() ? 0 : 1;
}

// rotorlab: train, evaluate, simulate and benchmark Crazyflie policies from the shell,
// and run sweeps of trainings.
#include <iostream>

#include "core/cli/commands.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "rotorlab: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

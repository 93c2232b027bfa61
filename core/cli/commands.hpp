#pragma once
// Each rotorlab subcommand registers itself on the application; one file per command.
#include <CLI/CLI.hpp>

#include "core/sim/quadrotor_model.hpp"

namespace rotorlab::cli {

void add_simulate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_bench_gemm_command(CLI::App& bench);  // `bench gemm`, on the bench command
void add_train_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_model_command(CLI::App& app);

// Thrown by a command to end with this message and exit code 1 (bad input, I/O errors).
struct CommandError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `--model NAME|FILE` (model_command.cpp): a preset by name or a model JSON file; throws
// CommandError naming the presets.
QuadrotorModel model_option(const std::string& name_or_file);

}  // namespace rotorlab::cli

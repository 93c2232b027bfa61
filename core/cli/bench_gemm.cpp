// `rotorlab bench gemm`: the matrix kernels on the trainer's shapes beside the one-thread
// FMA peak (core/rl/gemm_benchmark.hpp), as a table or JSON.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/cli/commands.hpp"
#include "core/cli/number_options.hpp"
#include "core/rl/gemm_benchmark.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab::cli {
namespace {

void bench_gemm(const TrainingConfig& config, int repeats, bool as_json) {
  const nlohmann::json r = gemm_benchmark(config, repeats);
  if (as_json) {
    std::cout << r.dump() << "\n";
    return;
  }
  const double peak = r.at("peak_gflops").get<double>();
  std::printf("rotorlab bench gemm: fp32 kernels on the trainer's shapes, one thread (%s, %d lanes; median of %d)\n",
              r.at("simd").get<std::string>().c_str(), r.at("lanes").get<int>(), repeats);
  std::printf("  peak, register-only FMA loop: %.1f GFLOP/s (each kernel's share: over the peak sampled beside it)\n", peak);
  std::printf("  %-7s %-9s %6s  %-24s %8s %9s %8s  %s\n", "network", "layer", "batch", "pass", "MFLOP", "GFLOP/s",
              "of peak", "calls per critic / actor update");
  for (const auto& k : r.at("kernels")) {
    const int rows = k.at("input_rows").get<int>();
    std::string pass = k.at("pass").get<std::string>();
    if (pass == "input gradient" && rows < k.at("inputs").get<int>()) pass += " (" + std::to_string(rows) + " rows)";
    std::printf("  %-7s %-9s %6d  %-24s %8.3f %9.1f %7.0f %%  %d / %d\n", k.at("network").get<std::string>().c_str(),
                k.at("layer").get<std::string>().c_str(), k.at("batch").get<int>(), pass.c_str(),
                k.at("flops").get<double>() * 1e-6, k.at("gflops").get<double>(),
                100 * k.at("fraction_of_peak").get<double>(), k.at("per_critic_update").get<int>(),
                k.at("per_actor_update").get<int>());
  }
  const auto line = [&](const char* name, const nlohmann::json& t) {
    std::printf("  %s: %.1f MFLOP in %.3f ms, %.1f GFLOP/s, %.0f %% of peak\n", name, t.at("flops").get<double>() * 1e-6,
                t.at("seconds").get<double>() * 1e3, t.at("gflops").get<double>(),
                100 * t.at("fraction_of_peak").get<double>());
  };
  line("critic update's products (both critics)", r.at("critic_update"));
  line("actor update's products (both halves)  ", r.at("actor_update"));
}

}  // namespace

void add_bench_gemm_command(CLI::App& bench) {
  auto* gemm = bench.add_subcommand("gemm", "GFLOP/s of the matrix kernels on the trainer's shapes beside the FMA peak");
  static int repeats = 7;
  static std::string config_file;
  static bool as_json = false;
  gemm->add_option("--repeats", repeats, "Samples of each kernel; the median is reported")->check(whole_number(1, kMaxBenchRepeats));
  gemm->add_option("--config", config_file, "Training configuration JSON whose shapes to measure (default: the recipe)");
  gemm->add_flag("--json", as_json, "Print one JSON object");
  gemm->callback([] {
    const TrainingConfig config = config_file.empty() ? TrainingConfig{} : load_training_config_file(config_file);
    bench_gemm(config, repeats, as_json);
  });
}

}  // namespace rotorlab::cli

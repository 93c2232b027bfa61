// `rotorlab bench ...`: measured speed of the simulator (and later the trainer), each
// figure the median of several repeats in one process.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "core/cli/commands.hpp"
#include "core/cli/number_options.hpp"
#include "core/mdp/batch_environment.hpp"
#include "core/mdp/environment.hpp"
#include "core/nn/fma_peak.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/trainer.hpp"
#include "core/rl/training_config.hpp"

#include <sys/resource.h>
#include <cmath>

namespace rotorlab::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// Hover command with a small alternating offset, so the drone moves and episodes end
// and restart as they do in training.
constexpr float kHoverAction = 0.334f;

// One environment: step (dynamics, reward, termination) + actor observation, resetting
// finished episodes; returns steps per second.
double single_env_rate(long steps, uint64_t seed) {
  const MdpConfig config;
  Environment env(crazyflie_model(), config);
  Rng rng(seed);
  std::vector<float> obs(static_cast<size_t>(env.actor_observation_dim()));
  env.reset(rng);
  float action[4] = {kHoverAction, kHoverAction, kHoverAction, kHoverAction};
  float checksum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long t = 0; t < steps; ++t) {
    action[t & 3] = kHoverAction + ((t & 64) ? 0.05f : -0.05f);
    const StepResult r = env.step(action, config.reward.weights.target);
    if (r.terminated || r.truncated) env.reset(rng);
    env.observe(obs.data(), nullptr, rng);
    checksum += obs[0] + r.reward;
  }
  const double rate = steps / seconds_since(start);
  if (checksum == 12345.678f) std::puts("");  // keeps the loop's results alive
  return rate;
}

// `threads` batches of `width` environments, one per thread; returns total steps/s.
double batched_rate(long steps_per_env, int width, int threads, uint64_t seed) {
  const MdpConfig config;
  std::vector<double> seconds(threads);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      BatchEnvironment batch(crazyflie_model(), config, width, seed, static_cast<uint64_t>(t));
      std::vector<float> actions(4 * static_cast<size_t>(batch.width()), kHoverAction);
      const auto start = std::chrono::steady_clock::now();
      for (long s = 0; s < steps_per_env; ++s) {
        for (int i = 0; i < batch.width(); ++i) actions[(s & 3) * batch.width() + i] = kHoverAction + ((s & 64) ? 0.05f : -0.05f);
        batch.step(actions.data(), config.reward.weights.target);
      }
      seconds[t] = seconds_since(start);
    });
  for (auto& w : workers) w.join();
  return static_cast<double>(steps_per_env) * width * threads / *std::max_element(seconds.begin(), seconds.end());
}

void bench_sim(int repeats, long steps, int width, bool as_json) {
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  std::vector<double> single, batched_one, batched_all;
  for (int r = 0; r < repeats; ++r) {
    single.push_back(single_env_rate(steps, r));
    batched_one.push_back(batched_rate(steps / width * 4, width, 1, r));
    batched_all.push_back(batched_rate(steps / width * 4, width, cores, r));
  }
  const double s = median(single), b1 = median(batched_one), b = median(batched_all);
  if (as_json) {
    std::cout << nlohmann::json{{"single_env_steps_per_s", s},
                                {"batched_single_thread_steps_per_s", b1},
                                {"batched_steps_per_s", b},
                                {"threads", cores},
                                {"batch_width", width},
                                {"repeats", repeats}}
                     .dump()
              << "\n";
    return;
  }
  std::printf("rotorlab bench sim: environment steps per second (median of %d)\n", repeats);
  std::printf("  %-34s %8s %14s\n", "path", "threads", "steps/s");
  std::printf("  %-34s %8d %14.3e\n", "single environment", 1, s);
  std::printf("  %-34s %8d %14.3e\n", ("batched, " + std::to_string(width) + " envs per thread").c_str(), 1, b1);
  std::printf("  %-34s %8d %14.3e\n", ("batched, " + std::to_string(width) + " envs per thread").c_str(), cores, b);
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

// Training runs without evaluation of one configuration: their times and the breakdown of
// the run closest to the median.
struct TrainBench {
  std::vector<double> seconds;
  std::vector<TrainingTiming> timings;
  std::vector<long> taken_back;  // the helper's tasks its caller ran, per run (WorkerThread)
  double flops = 0;  // matrix-product FLOPs of one run (the same every run)
  double median_seconds() const { return median(seconds); }
  const TrainingTiming& median_timing() const {
    const double s = median_seconds();
    return timings[static_cast<size_t>(std::min_element(seconds.begin(), seconds.end(), [&](double a, double b) {
                                         return std::abs(a - s) < std::abs(b - s);
                                       }) - seconds.begin())];
  }
  void run(TrainingConfig config, int64_t steps, bool single_thread, uint64_t seed) {
    config.total_steps = steps;
    config.threads = single_thread ? 1 : 2;
    config.seed = seed;
    const std::unique_ptr<Trainer> trainer = make_trainer(config);
    const auto start = std::chrono::steady_clock::now();
    trainer->run(steps);
    seconds.push_back(seconds_since(start));
    timings.push_back(trainer->timing());
    taken_back.push_back(trainer->helper().taken_back());
    flops = trainer->work().flops;
  }
  double gflops() const { return flops / median_seconds() * 1e-9; }
  nlohmann::json to_json(int64_t steps) const {
    const TrainingTiming& t = median_timing();
    const double s = median_seconds();
    return {{"seconds", s},
            {"steps_per_s", steps / s},
            {"runs_seconds", seconds},
            {"runs_helper_tasks_taken_back", taken_back},
            {"flops", flops},
            {"gflops", gflops()},
            {"breakdown_seconds",
             {{"simulation", t.simulation},
              {"action_inference", t.action_inference},
              {"critic_updates", t.critic_updates},
              {"actor_updates", t.actor_updates},
              {"curriculum", t.curriculum}}}};
  }
};

// rotorlab's recipe (the defaults, or the configuration given) and the paper's preset, run
// alternately so that both see the same machine: the recipe must not cost more time than
// the paper's training.
void bench_train(const TrainingConfig& config, const char* label, int repeats, int64_t steps, bool single_thread, bool as_json) {
  TrainBench recipe, paper;
  std::vector<double> peaks;  // one thread's FMA peak, between the runs
  for (int r = 0; r < repeats; ++r) {
    peaks.push_back(nn::fma_peak_gflops(3));
    recipe.run(config, steps, single_thread, static_cast<uint64_t>(r + 1));
    paper.run(paper_training_config(), steps, single_thread, static_cast<uint64_t>(r + 1));
  }
  const double ratio = recipe.median_seconds() / paper.median_seconds();
  // The updates run on two threads (one unless parallel), so that many peaks are the limit.
  const int threads = single_thread ? 1 : 2;
  const double limit = threads * median(peaks);
  if (as_json) {
    nlohmann::json out = recipe.to_json(steps);  // the defaults' numbers at the top level
    out["steps"] = steps;
    out["repeats"] = repeats;
    out["peak_rss_mb"] = peak_rss_mb();
    out["paper"] = paper.to_json(steps);
    out["recipe_to_paper_time_ratio"] = ratio;
    out["peak_gflops_per_thread"] = median(peaks);
    out["threads"] = threads;
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("rotorlab bench train: %lld steps, no evaluation (median of %d, the two alternating)\n",
              static_cast<long long>(steps), repeats);
  std::printf("  %-18s %14s %14s\n", "", label, "paper preset");
  const auto row = [&](const char* name, double a, double b) { std::printf("  %-18s %12.2f s %12.2f s\n", name, a, b); };
  const TrainingTiming &a = recipe.median_timing(), &b = paper.median_timing();
  row("wall clock", recipe.median_seconds(), paper.median_seconds());
  row("simulation", a.simulation, b.simulation);
  row("action inference", a.action_inference, b.action_inference);
  row("critic updates", a.critic_updates, b.critic_updates);
  row("actor updates", a.actor_updates, b.actor_updates);
  row("curriculum", a.curriculum, b.curriculum);
  std::printf("  %-18s %6.1f GFLOP/s %6.1f GFLOP/s   (%.2f TFLOP of matrix products per run)\n", "achieved",
              recipe.gflops(), paper.gflops(), recipe.flops * 1e-12);
  std::printf("  %-18s %12.0f %% %12.0f %%   of %d x %.1f GFLOP/s (one thread's FMA peak)\n", "of the limit",
              100 * recipe.gflops() / limit, 100 * paper.gflops() / limit, threads, limit / threads);
  std::printf("  recipe / paper time %.3f; peak memory %.1f MB\n", ratio, peak_rss_mb());
}
}  // namespace

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Measure speed");
  bench->require_subcommand(1);
  auto* sim = bench->add_subcommand("sim", "Simulator steps per second, single and batched");
  static int repeats = 5, width = 256;
  static long steps = 4000000;
  static bool as_json = false;
  // The same limits as train's and eval's (a batch is an evaluation's width), checked
  // before anything is allocated.
  sim->add_option("--repeats", repeats, "Repeats; the median is reported")->check(whole_number(1, kMaxBenchRepeats));
  sim->add_option("--steps", steps, "Steps per repeat for the single environment")->check(whole_number(1, kMaxTotalSteps));
  sim->add_option("--width", width, "Environments per batch")->check(whole_number(1, kMaxEvaluationEpisodes));
  sim->add_flag("--json", as_json, "Print one JSON object");
  sim->callback([] { bench_sim(repeats, steps, width, as_json); });

  auto* train = bench->add_subcommand("train", "Training runs of the recipe and the paper preset (no evaluation): time, memory, breakdown");
  static int train_repeats = 3;
  static int64_t train_steps = TrainingConfig{}.total_steps;
  static bool train_json = false;
  static int train_threads = 2;
  static std::string train_config;
  train->add_option("--config", train_config, "Training configuration JSON to time in the recipe's place (default: the recipe)");
  train->add_option("--repeats", train_repeats, "Runs; the median is reported")->check(whole_number(1, kMaxBenchRepeats));
  train->add_option("--steps", train_steps, "Environment steps per run")->check(whole_number(1, kMaxTotalSteps));
  train->add_option("--threads", train_threads, kThreadsHelp)->check(whole_number(1, 2));
  train->add_flag("--json", train_json, "Print one JSON object");
  train->callback([] {
    const TrainingConfig config = train_config.empty() ? TrainingConfig{} : load_training_config_file(train_config);
    bench_train(config, train_config.empty() ? "recipe" : "--config", train_repeats, train_steps, train_threads == 1, train_json);
  });

  add_bench_gemm_command(*bench);
}

}  // namespace rotorlab::cli

// `rotorlab train`: one training run into a folder that holds everything about it
// (core/run/run_folder.hpp lists the files and the order they are written in). This file
// holds the flags and the progress display; core/run/folder_run.hpp does the rest.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>

#include "core/cli/commands.hpp"
#include "core/cli/json_input.hpp"
#include "core/cli/number_options.hpp"
#include "core/run/folder_run.hpp"

namespace rotorlab::cli {
namespace {


std::atomic<bool> interrupted{false};
void on_interrupt(int) { interrupted = true; }

struct TrainOptions {
  uint64_t seed = 1;
  int64_t steps = TrainingConfig{}.total_steps;
  int64_t max_steps = 0;  // --max-steps, the budget; 0: the configuration's total_steps
  std::string out, config, resume, eval_overrides_file, model;
  RunSchedule schedule;  // until_flying: without --steps a run trains until it flies, within the budget
  int threads = 2;
  bool steps_given = false, seed_given = false, max_steps_given = false, schedule_given = false, threads_given = false;
};

std::string format_eta(double seconds) {
  char buffer[32];
  if (seconds >= 60) std::snprintf(buffer, sizeof buffer, "%dm%02ds", int(seconds) / 60, int(seconds) % 60);
  else std::snprintf(buffer, sizeof buffer, "%.0fs", seconds);
  return buffer;
}

std::unique_ptr<FolderRun> resume_run(const TrainOptions& o) {
  if (o.steps_given || o.max_steps_given || o.seed_given || !o.config.empty() || !o.out.empty() ||
      !o.eval_overrides_file.empty() || !o.model.empty() || o.schedule_given || o.threads_given)
    throw CommandError(
        "--resume continues the run as configured and scheduled (run.json); --steps, --max-steps, --seed, "
        "--config, --model, --eval-overrides, --eval-interval, --eval-episodes, --checkpoint-interval, "
        "--threads and --out cannot change it");
  std::unique_ptr<FolderRun> run = FolderRun::resume(o.resume);
  std::fprintf(stderr, "resuming %s at step %lld of %lld\n", o.resume.c_str(), static_cast<long long>(run->trainer().step()),
               static_cast<long long>(run->trainer().config().total_steps));
  return run;
}

std::unique_ptr<FolderRun> start_run(TrainOptions o) {
  if (o.out.empty()) throw CommandError("--out DIR is required (or --resume DIR)");
  TrainingConfig config = o.config.empty() ? TrainingConfig{} : load_training_config_file(o.config);
  if (o.seed_given || o.config.empty()) config.seed = o.seed;
  if (o.steps_given && o.max_steps_given)
    throw CommandError("--steps trains exactly that many steps and --max-steps bounds a run that stops once it flies; "
                       "give one of them");
  o.schedule.until_flying = !o.steps_given;
  if (o.steps_given || o.config.empty()) config.total_steps = o.steps;
  if (o.max_steps_given) config.total_steps = o.max_steps;
  config.threads = o.threads;
  if (!o.model.empty()) config.model = model_option(o.model);  // over the config file's
  validate(config);
  if (!o.eval_overrides_file.empty()) o.schedule.eval_overrides = read_json_file(o.eval_overrides_file);
  return FolderRun::start(o.out, config, o.schedule);
}

void run_train(const TrainOptions& o) {
  std::unique_ptr<FolderRun> run = o.resume.empty() ? start_run(o) : resume_run(o);
  for (const std::string& note : run->notes()) std::fprintf(stderr, "%s\n", note.c_str());
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const bool terminal = ::isatty(STDERR_FILENO);
  const int64_t start_step = run->trainer().step(), total = run->trainer().config().total_steps;
  const double start_seconds = run->seconds();
  std::string last_eval = "-";
  while (!run->finished()) {
    // Small chunks keep Ctrl-C and the progress display responsive.
    const std::optional<EvaluationResult> e = run->advance(2000);
    const int64_t step = run->trainer().step();
    if (e) {
      const auto& flight = run->run().flight();
      char summary[64];
      std::snprintf(summary, sizeof summary, "length %.1f return %.1f%s", e->length_mean, e->return_mean,
                    flight && flight->step == step ? ", flies" : "");
      last_eval = summary;
      if (!terminal) std::fprintf(stderr, "step %lld  %.1fs  eval %s\n", static_cast<long long>(step), run->seconds(), summary);
    }
    if (terminal) {
      const double rate = (step - start_step) / std::max(run->seconds() - start_seconds, 1e-9);
      const int width = 30, filled = static_cast<int>(width * step / total);
      std::fprintf(stderr, "\r[%s%s] %lld/%lld steps  %.1fk steps/s  ETA %s  last eval: %s   ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   static_cast<long long>(step), static_cast<long long>(total), rate / 1000,
                   format_eta((total - step) / std::max(rate, 1.0)).c_str(), last_eval.c_str());
    }
    if (interrupted) {
      run->save();
      std::fprintf(stderr, "\ninterrupted at step %lld; checkpoint saved. Continue with: rotorlab train --resume %s\n",
                   static_cast<long long>(step), run->dir().c_str());
      std::exit(130);
    }
  }
  if (terminal) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s; wrote %s\n", run->summary().c_str(), run->dir().c_str());
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("train", "Train a policy with TD3 (rotorlab's recipe by default; --config configs/paper.json for the paper's)");
  static TrainOptions o;
  cmd->add_option("--seed", o.seed, "Random seed")->check(seed_number())->each([](const std::string&) { o.seed_given = true; });
  cmd->add_option("--steps", o.steps, "Train exactly this many environment steps (the paper: 300000); without it a run stops once it flies")
      ->check(whole_number(1, kMaxTotalSteps))
      ->each([](const std::string&) { o.steps_given = true; });
  cmd->add_option("--max-steps", o.max_steps, "The budget of a run that stops once it flies (default: the configuration's total_steps, 300001)")
      ->check(whole_number(1, kMaxTotalSteps))
      ->each([](const std::string&) { o.max_steps_given = true; });
  cmd->add_option("--out", o.out, "Run directory to create");
  cmd->add_option("--config", o.config, "Training configuration JSON (model, mdp, td3, seed)");
  cmd->add_option("--model", o.model, "Airframe: a preset (rotorlab model list) or a model JSON file; over --config's");
  cmd->add_option("--resume", o.resume, "Continue the run in this directory from its checkpoint");
  const auto schedule = [](const std::string&) { o.schedule_given = true; };
  cmd->add_option("--eval-interval", o.schedule.eval_interval, "Steps between evaluations")->check(whole_number(1, kMaxTotalSteps))->each(schedule);
  cmd->add_option("--eval-episodes", o.schedule.eval_episodes, "Episodes per evaluation")->check(whole_number(1, kMaxEvaluationEpisodes))->each(schedule);
  cmd->add_option("--checkpoint-interval", o.schedule.checkpoint_interval, "Steps between checkpoints")->check(whole_number(1, kMaxTotalSteps))->each(schedule);
  cmd->add_option("--eval-overrides", o.eval_overrides_file,
                  "JSON overrides of the MDP/model the evaluations fly under, e.g. {\"mdp\": {\"rotor_delay\": true}}");
  cmd->add_option("--threads", o.threads, kThreadsHelp)->check(whole_number(1, 2))->each([](const std::string&) { o.threads_given = true; });
  cmd->callback([] { run_train(o); });
}

}  // namespace rotorlab::cli

// `rotorlab train`: one training run into a directory that holds everything about it:
//   config.json   the full configuration (model, MDP, TD3, seed)
//   run.json      how the command evaluates (schedule, and the conditions: overrides of
//                 the training MDP/model) and checkpoints, kept for --resume
//   metrics.csv   one row per evaluation, with the flight check's numbers where one ran
//   checkpoint    the resumable state, written atomically (periodically, at the end,
//                 and on Ctrl-C)
//   policy.h      the current policy as a firmware-ready C header
//   train.lock    held while a train writes here (see run_folder.hpp, which also says how
//                 run.json, the checkpoint, config.json and metrics.csv identify the run)
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/cli/commands.hpp"
#include "core/cli/json_input.hpp"
#include "core/cli/number_options.hpp"
#include "core/cli/run_folder.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/flight_check.hpp"
#include "core/rl/policy_export.hpp"
#include "core/rl/training_run.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab::cli {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> interrupted{false};
void on_interrupt(int) { interrupted = true; }

struct TrainOptions {
  uint64_t seed = 1;
  int64_t steps = Td3Config{}.total_steps;
  // Without --steps a run trains until it flies (flight_check.hpp), within the budget.
  bool until_flying = true;
  int64_t max_steps = 0;  // --max-steps, the budget; 0: the configuration's total_steps
  std::string out, config, resume, eval_overrides_file, model;
  nlohmann::json eval_overrides = nlohmann::json::object();
  int64_t eval_interval = kDefaultEvaluationInterval;
  // 256: a curve of 32 episodes, though cheaper, misses the flight screen more often
  // (docs/results.md, "Time to a flying policy"), so runs fly no sooner.
  int eval_episodes = 256;
  int64_t checkpoint_interval = 100000;
  int threads = 2;
  bool steps_given = false, seed_given = false, max_steps_given = false, schedule_given = false, threads_given = false;
  // The run's identity, kept in run.json: see run_folder.hpp.
  std::string run_id;
  FileFingerprint metrics;  // metrics.csv as of the last checkpoint
  std::optional<FlightRecord> flight;  // when the run first flew, as of the last checkpoint
};

const char* kMetricsHeader =
    "step,wall_seconds,eval_length_mean,eval_length_std,eval_return_mean,eval_return_std,"
    "weight_position,weight_orientation,weight_linear_velocity,weight_angular_velocity,weight_action,"
    "check_length_mean,check_hover_survival,check_hover_xy_m,flies\n";

// Drops rows written after the checkpoint a run resumes from (a crash between the two
// writes), and returns the wall-clock seconds of the last row kept.
double trim_metrics(const fs::path& path, int64_t step) {
  std::ifstream in(path);
  std::string line, kept;
  double wall = 0;
  std::getline(in, line);
  kept = line + "\n";
  while (std::getline(in, line)) {
    std::istringstream row(line);
    int64_t s;
    char comma;
    double w;
    if (!(row >> s >> comma >> w) || s > step) break;
    kept += line + "\n";
    wall = w;
  }
  write_file_atomically(path.string(), kept);
  return wall;
}

// The evaluation and checkpoint schedule, so a resumed run writes the same metrics.
void save_schedule(const TrainOptions& o, const fs::path& dir) {
  const nlohmann::json j = {{"eval_interval", o.eval_interval},
                            {"eval_episodes", o.eval_episodes},
                            {"eval_overrides", o.eval_overrides},
                            {"checkpoint_interval", o.checkpoint_interval},
                            {"run_id", o.run_id},
                            {"metrics_bytes", o.metrics.bytes},
                            {"metrics_hash", o.metrics.hash},
                            {"until_flying", o.until_flying}};
  nlohmann::json out = j;
  if (o.flight) out["flew"] = flight_record_to_json(*o.flight);
  write_file_atomically((dir / "run.json").string(), out.dump(2) + "\n");
}

void load_schedule(TrainOptions& o, const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) throw CommandError("cannot resume: " + (dir / "run.json").string() + " is missing");
  try {
    const nlohmann::json j = parse_json(in);
    o.eval_interval = j.at("eval_interval").get<int64_t>();
    o.eval_episodes = j.at("eval_episodes").get<int>();
    o.checkpoint_interval = j.at("checkpoint_interval").get<int64_t>();
    o.eval_overrides = j.value("eval_overrides", nlohmann::json::object());  // absent in older runs
    o.run_id = j.value("run_id", std::string());                               // the same
    o.metrics = {j.value("metrics_bytes", uint64_t{0}), j.value("metrics_hash", uint64_t{0})};
    o.until_flying = j.value("until_flying", false);  // older runs trained their steps
    if (j.contains("flew")) o.flight = flight_record_from_json(j.at("flew"));
  } catch (const nlohmann::json::exception& e) {
    throw CommandError("cannot resume: " + (dir / "run.json").string() + " is damaged: " + e.what());
  }
  if (o.eval_interval <= 0 || o.eval_episodes <= 0 || o.checkpoint_interval <= 0)
    throw CommandError("cannot resume: " + (dir / "run.json").string() + " has non-positive intervals");
}

// The checkpoint first: run.json's metrics fingerprint must never be ahead of it.
void save_outputs(Trainer& trainer, const TrainingRun& run, const fs::path& dir, TrainOptions& o) {
  save_checkpoint(trainer, (dir / "checkpoint").string(), o.run_id);
  save_policy_header(policy_header_info(trainer, run.kept_policy(), run.kept_step()), (dir / "policy.h").string());
  o.flight = run.flight();
  o.metrics = fingerprint(dir / "metrics.csv");
  save_schedule(o, dir);
}

std::string format_eta(double seconds) {
  char buffer[32];
  if (seconds >= 60) std::snprintf(buffer, sizeof buffer, "%dm%02ds", int(seconds) / 60, int(seconds) % 60);
  else std::snprintf(buffer, sizeof buffer, "%.0fs", seconds);
  return buffer;
}

// train's last line: how long it trained, and when (or whether) it flew.
std::string run_summary(const TrainingRun& run, const Trainer& trainer, double seconds) {
  char line[512];
  const auto& f = run.flight();
  const int n = std::snprintf(line, sizeof line, "trained %lld steps in %.1f s", static_cast<long long>(trainer.step()), seconds);
  if (f)
    std::snprintf(line + n, sizeof line - n,
                  "; flew at step %lld after %.1f s (episode length %.1f, hover %.1f %% survive, %.3f m in xy)",
                  static_cast<long long>(f->step), f->seconds, f->check.episodes.length_mean,
                  100 * f->check.hover.survival, f->check.hover.position_error_xy_m);
  else if (run.until_flying())
    std::snprintf(line + n, sizeof line - n,
                  "; did NOT fly within its budget of %lld steps (no evaluation met the flight bar); policy.h holds "
                  "the best policy its learning curve saw, from step %lld",
                  static_cast<long long>(trainer.config().td3.total_steps), static_cast<long long>(run.kept_step()));
  else
    std::snprintf(line + n, sizeof line - n, "; did not fly in that time");
  return line;
}

void run_train(TrainOptions o) {
  std::unique_ptr<Trainer> trainer;
  std::unique_ptr<RunFolder> folder;
  fs::path dir;
  double wall_offset = 0;
  if (!o.resume.empty()) {
    dir = o.resume;
    if (o.steps_given || o.max_steps_given || o.seed_given || !o.config.empty() || !o.out.empty() ||
        !o.eval_overrides_file.empty() || !o.model.empty() || o.schedule_given || o.threads_given)
      throw CommandError(
          "--resume continues the run as configured and scheduled (run.json); --steps, --max-steps, --seed, "
          "--config, --model, --eval-overrides, --eval-interval, --eval-episodes, --checkpoint-interval, "
          "--threads and --out cannot change it");
    if (!fs::exists(dir / "checkpoint")) throw CommandError("nothing to resume: " + (dir / "checkpoint").string() + " does not exist");
    folder = std::make_unique<RunFolder>(dir);
    folder->remove_stale_temporaries();
    folder->check_resumable();
    std::string checkpoint_run;
    trainer = load_checkpoint((dir / "checkpoint").string(), &checkpoint_run);
    load_schedule(o, dir);
    if (checkpoint_run != o.run_id)
      throw CommandError("cannot resume: " + (dir / "checkpoint").string() + " belongs to another run (run id \"" +
                         checkpoint_run + "\", this folder's run.json says \"" + o.run_id +
                         "\"); put back this run's checkpoint, or resume the other run in its own folder");
    check_config_unchanged(dir / "config.json", trainer->config());
    if (!starts_with_fingerprint(dir / "metrics.csv", o.metrics))
      throw CommandError("cannot resume: " + (dir / "metrics.csv").string() +
                         " is not this run's: its first " + std::to_string(o.metrics.bytes) +
                         " bytes differ from those run.json recorded at the last checkpoint");
    if (o.run_id.empty()) o.run_id = new_run_id();  // a run from before identities: it gets one now
    wall_offset = trim_metrics(dir / "metrics.csv", trainer->step());
    std::fprintf(stderr, "resuming %s at step %lld of %lld\n", dir.c_str(), static_cast<long long>(trainer->step()),
                 static_cast<long long>(trainer->config().td3.total_steps));
  } else {
    if (o.out.empty()) throw CommandError("--out DIR is required (or --resume DIR)");
    dir = o.out;
    TrainingConfig config = o.config.empty() ? TrainingConfig{} : load_training_config_file(o.config);
    if (o.seed_given || o.config.empty()) config.seed = o.seed;
    if (o.steps_given && o.max_steps_given)
      throw CommandError("--steps trains exactly that many steps and --max-steps bounds a run that stops once it flies; "
                         "give one of them");
    o.until_flying = !o.steps_given;
    if (o.steps_given || o.config.empty()) config.td3.total_steps = o.steps;
    if (o.max_steps_given) config.td3.total_steps = o.max_steps;
    config.td3.parallel_critics = o.threads == 2;
    if (!o.model.empty()) config.model = model_option(o.model);  // over the config file's
    validate(config);
    if (!o.eval_overrides_file.empty()) o.eval_overrides = read_json_file(o.eval_overrides_file);
    evaluation_setting(config, o.eval_overrides);  // reject bad overrides before anything is written
    folder = std::make_unique<RunFolder>(dir);
    if (fs::exists(dir / "checkpoint"))
      throw CommandError(dir.string() + " already holds a run; continue it with --resume " + dir.string() +
                         " or choose another --out");
    folder->check_unused();
    folder->remove_stale_temporaries();
    try {
      trainer = make_trainer(config);
    } catch (const std::bad_alloc&) {
      throw CommandError("not enough memory for this run: its replay buffer holds td3.total_steps = " +
                         std::to_string(config.td3.total_steps) + " transitions (about 260 bytes each)");
    }
    o.run_id = new_run_id();
    write_file_atomically((dir / "config.json").string(), training_config_to_json(config).dump(2) + "\n");
    write_file_atomically((dir / "metrics.csv").string(), kMetricsHeader);
    save_schedule(o, dir);
  }

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const bool terminal = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  const int64_t start_step = trainer->step(), total = trainer->config().td3.total_steps;
  std::string last_eval = "-";
  std::ofstream metrics(dir / "metrics.csv", std::ios::app);
  TrainingRun run(*trainer, o.eval_interval, evaluation_setting(trainer->config(), o.eval_overrides), o.until_flying);
  if (o.flight) run.restore_flight(*o.flight);
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  while (!run.finished()) {
    // Small chunks keep Ctrl-C and the progress display responsive.
    bool evaluation_due = false;
    try {
      evaluation_due = run.train(2000);
    } catch (const TrainingDiverged& e) {
      // Nothing is saved: the folder keeps the last sound checkpoint and policy.
      throw CommandError(std::string(e.what()) + ". Stopped there; " + dir.string() +
                         " keeps its last checkpoint from before the divergence, if any");
    }
    const int64_t step = trainer->step();
    if (evaluation_due) {
      const EvaluationResult e = run.evaluate(o.eval_episodes, trainer->seed() * 1000003u + static_cast<uint64_t>(step));
      std::string check_cells = ",,,-";
      if (run.evaluated(e)) {
        const FlightCheckResult c = run.check_flight();
        run.checked(c, wall_offset + elapsed());
        char cells[128];
        if (c.hover.episodes > 0)
          std::snprintf(cells, sizeof cells, "%.2f,%.4f,%.4f,%s", c.episodes.length_mean, c.hover.survival,
                        c.hover.position_error_xy_m, c.flies ? "yes" : "no");
        else
          std::snprintf(cells, sizeof cells, "%.2f,,,no", c.episodes.length_mean);
        check_cells = cells;
      }
      const RewardWeights& w = trainer->curriculum().weights();
      char row[640];
      std::snprintf(row, sizeof row, "%lld,%.3f,%.2f,%.2f,%.3f,%.3f,%g,%g,%g,%g,%g,%s\n", static_cast<long long>(step),
                    wall_offset + elapsed(), e.length_mean, e.length_std, e.return_mean, e.return_std, w.position,
                    w.orientation, w.linear_velocity, w.angular_velocity, w.action, check_cells.c_str());
      metrics << row << std::flush;
      if (!metrics) throw CommandError("cannot write " + (dir / "metrics.csv").string() + " (disk full?)");
      char summary[64];
      std::snprintf(summary, sizeof summary, "length %.1f return %.1f%s", e.length_mean, e.return_mean,
                    run.flight() && run.flight()->step == step ? ", flies" : "");
      last_eval = summary;
      if (!terminal)
        std::fprintf(stderr, "step %lld  %.1fs  eval %s\n", static_cast<long long>(step), wall_offset + elapsed(), summary);
    }
    if (step % o.checkpoint_interval == 0 || run.finished()) save_outputs(*trainer, run, dir, o);
    if (terminal) {
      const double rate = (step - start_step) / std::max(elapsed(), 1e-9);
      const int width = 30, filled = static_cast<int>(width * step / total);
      std::fprintf(stderr, "\r[%s%s] %lld/%lld steps  %.1fk steps/s  ETA %s  last eval: %s   ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   static_cast<long long>(step), static_cast<long long>(total), rate / 1000,
                   format_eta((total - step) / std::max(rate, 1.0)).c_str(), last_eval.c_str());
    }
    if (interrupted) {
      save_outputs(*trainer, run, dir, o);
      std::fprintf(stderr, "\ninterrupted at step %lld; checkpoint saved. Continue with: rotorlab train --resume %s\n",
                   static_cast<long long>(step), dir.c_str());
      std::exit(130);
    }
  }
  if (terminal) std::fprintf(stderr, "\n");
  std::fprintf(stderr, "%s; wrote %s\n", run_summary(run, *trainer, wall_offset + elapsed()).c_str(), dir.c_str());
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("train", "Train a policy with TD3 (rotorlab's recipe by default; --config configs/paper.json for the paper's)");
  static TrainOptions o;
  cmd->add_option("--seed", o.seed, "Random seed")->check(seed_number())->each([](const std::string&) { o.seed_given = true; });
  cmd->add_option("--steps", o.steps, "Train exactly this many environment steps (the paper: 300000); without it a run stops once it flies")
      ->check(whole_number(1, kMaxTotalSteps))
      ->each([](const std::string&) { o.steps_given = true; });
  cmd->add_option("--max-steps", o.max_steps, "The budget of a run that stops once it flies (default: the configuration's td3.total_steps, 300001)")
      ->check(whole_number(1, kMaxTotalSteps))
      ->each([](const std::string&) { o.max_steps_given = true; });
  cmd->add_option("--out", o.out, "Run directory to create");
  cmd->add_option("--config", o.config, "Training configuration JSON (model, mdp, td3, seed)");
  cmd->add_option("--model", o.model, "Airframe: a preset (rotorlab model list) or a model JSON file; over --config's");
  cmd->add_option("--resume", o.resume, "Continue the run in this directory from its checkpoint");
  const auto schedule = [](const std::string&) { o.schedule_given = true; };
  cmd->add_option("--eval-interval", o.eval_interval, "Steps between evaluations")->check(whole_number(1, kMaxTotalSteps))->each(schedule);
  cmd->add_option("--eval-episodes", o.eval_episodes, "Episodes per evaluation")->check(whole_number(1, kMaxEvaluationEpisodes))->each(schedule);
  cmd->add_option("--checkpoint-interval", o.checkpoint_interval, "Steps between checkpoints")->check(whole_number(1, kMaxTotalSteps))->each(schedule);
  cmd->add_option("--eval-overrides", o.eval_overrides_file,
                  "JSON overrides of the MDP/model the evaluations fly under, e.g. {\"mdp\": {\"rotor_delay\": true}}");
  cmd->add_option("--threads", o.threads, kThreadsHelp)->check(whole_number(1, 2))->each([](const std::string&) { o.threads_given = true; });
  cmd->callback([] { run_train(o); });
}

}  // namespace rotorlab::cli

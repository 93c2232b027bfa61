// `rotorlab eval` and `rotorlab export`: use a trained run's checkpoint.
#include <filesystem>
#include <fstream>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/cli/commands.hpp"
#include "core/cli/json_input.hpp"
#include "core/cli/number_options.hpp"
#include "core/cli/output_file.hpp"
#include "core/nn/policy_header.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/flight_check.hpp"
#include "core/rl/training_run.hpp"
#include "core/rl/perturbed_evaluation.hpp"
#include "core/rl/policy_export.hpp"
#include "core/rl/readiness.hpp"
#include "core/run/run_record.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab::cli {
namespace {

// --checkpoint takes a run directory or the checkpoint file itself.
std::filesystem::path checkpoint_file(const std::string& where) {
  const std::filesystem::path p(where);
  return std::filesystem::is_directory(p) ? p / "checkpoint" : p;
}

struct EvalOptions {
  std::string checkpoint, header, overrides, model;
  int episodes = 256, threads = 2;
  uint64_t seed = 12345;
  bool as_json = false, readiness = false;
  std::string conditions;        // a readiness suite file (--conditions)
  std::vector<double> perturb;  // relative spreads
  int perturb_models = 32, perturb_episodes = 16;
};

// What eval flies: a policy, the configuration it trained in (the observation it expects),
// and how many steps it trained.
struct EvaluatedPolicy {
  nn::Mlp<float> actor;
  TrainingConfig config;
  int64_t step = 0;
  std::optional<FlightRecord> flew;  // when its run first flew, as train recorded it
};

EvaluatedPolicy from_checkpoint(const std::string& where) {
  const std::filesystem::path file = checkpoint_file(where);
  std::string record;
  const auto trainer = load_checkpoint(file.string(), &record);
  return {trainer->policy(), trainer->config(), trainer->step(), recorded_flight(record, file.parent_path() / "run.json")};
}

// A firmware header (e.g. the page's download): its network, and the recipe's
// configuration with the observation the header states (action history, integral action)
// and its airframe's preset; --model names the airframe if it is not a preset.
EvaluatedPolicy from_header(const std::string& path, const std::string& model) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError("cannot open " + path);
  const std::string text = read_at_most(in);
  if (text.size() > kMaxJsonBytes)
    throw CommandError(path + " is longer than " + std::to_string(kMaxJsonBytes >> 20) +
                       " MiB, rotorlab's limit for a text input: not a policy header");
  PolicyHeaderInfo h;
  try {
    h = read_policy_header(text);
  } catch (const std::invalid_argument& e) {
    throw CommandError(path + ": " + e.what());
  }
  EvaluatedPolicy p{{}, TrainingConfig{}, h.steps, std::nullopt};
  p.config.model = model_option(model.empty() ? h.airframe : model);
  if (p.config.model.name != h.airframe)
    throw CommandError(path + " flies airframe "" + h.airframe + "", --model gives "" + p.config.model.name + """);
  p.config.mdp.action_history = h.action_history;
  p.config.mdp.position_integral_gain = h.position_integral_gain;
  p.config.mdp.position_integral_limit = h.position_integral_limit;
  if (p.config.mdp.actor_observation_dim() != h.observation_dim)
    throw CommandError(path + ": its observation has " + std::to_string(h.observation_dim) +
                       " values, which rotorlab's MDP does not lay out for an action history of " +
                       std::to_string(h.action_history));
  p.actor = actor_from_header(h);
  return p;
}

// --readiness: the policy flown under every condition of the suite (readiness.hpp).
void print_readiness(const EvalOptions& o, const EvaluatedPolicy& policy) {
  if (!o.overrides.empty() || !o.perturb.empty())
    throw CommandError("--readiness flies its own conditions (configs/readiness.json, or --conditions FILE): "
                       "leave out --eval-overrides and --perturb");
  TrainingConfig judged = policy.config;
  if (!o.model.empty()) judged.model = model_option(o.model);
  const ReadinessSuite suite = o.conditions.empty() ? default_readiness_suite() : load_readiness_suite(o.conditions);
  WorkerThread helper(o.threads == 2);
  const ReadinessReport report = run_readiness(policy.actor, judged, suite, o.episodes, o.seed, &helper);
  if (o.as_json) {
    nlohmann::json out = readiness_to_json(report);
    out.update({{"step", policy.step}, {"model", judged.model.name}});
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("flight readiness of the policy after %lld steps on %s, %d episodes and the 20 s hover test per condition\n\n%s",
              static_cast<long long>(policy.step), judged.model.name.c_str(), o.episodes,
              readiness_table(report).c_str());
}

void run_eval(const EvalOptions& o) {
  if (o.checkpoint.empty() == o.header.empty())
    throw CommandError("eval flies a run's --checkpoint DIR or a firmware --header FILE: give one of them");
  const EvaluatedPolicy policy = o.header.empty() ? from_checkpoint(o.checkpoint) : from_header(o.header, o.model);
  if (o.readiness || !o.conditions.empty()) return print_readiness(o, policy);
  // --eval-overrides: the same JSON as `rotorlab train --eval-overrides`.
  const auto overrides = o.overrides.empty() ? nlohmann::json::object() : read_json_file(o.overrides);
  EvaluationSetting s = evaluation_setting(policy.config, overrides);
  if (!o.model.empty()) s.model = model_option(o.model);  // the policy flown on another airframe
  const nn::Mlp<float>& actor = policy.actor;
  WorkerThread helper(o.threads == 2);  // the same numbers on one thread or two
  const EvaluationResult e = evaluate_policy(actor, s.model, s.mdp, o.episodes, o.seed, &helper);
  const HoverResult h = hover_test(actor, s.model, s.mdp, o.episodes, o.seed + 1, kHoverTestSteps, &helper);
  const bool flies = meets_flight_bar(e, h);
  const std::optional<FlightRecord>& flew = policy.flew;
  std::vector<PerturbedEvaluation> perturbed;
  for (double spread : o.perturb)
    perturbed.push_back(evaluate_perturbed(actor, s.model, s.mdp, spread, o.perturb_models,
                                           o.perturb_episodes, o.seed + 2));
  if (o.as_json) {
    nlohmann::json out = evaluation_to_json(e);
    out.update({{"step", policy.step},
                {"model", s.model.name},
                {"hover_survival", h.survival},
                {"hover_position_error_m", h.position_error_m},
                {"hover_position_error_xy_m", h.position_error_xy_m},
                {"flies", flies}});
    if (flew) out["flew_at"] = {{"step", flew->step}, {"seconds", flew->seconds}};
    if (!perturbed.empty()) {
      out["perturbed"] = nlohmann::json::array();
      for (const auto& p : perturbed) out["perturbed"].push_back(perturbed_evaluation_to_json(p));
    }
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("policy after %lld steps on %s, %d episodes\n", static_cast<long long>(policy.step), s.model.name.c_str(),
              o.episodes);
  std::printf("  episode length  %.1f +- %.1f of %d\n", e.length_mean, e.length_std, s.mdp.episode_steps);
  std::printf("  return          %.1f +- %.1f\n", e.return_mean, e.return_std);
  std::printf("  hover 20 s      %.1f %% survive, mean position error %.3f m, %.3f m in xy (last 10 s)\n",
              100 * h.survival, h.position_error_m, h.position_error_xy_m);
  const FlightBar bar;
  std::printf("  flies           %s (the bar: episode length >= %.0f, hover survival >= %.0f %%, xy error <= %.2f m)\n",
              flies ? "yes" : "NO", bar.min_episode_length_mean, 100 * bar.min_hover_survival, bar.max_hover_error_xy_m);
  if (flew)
    std::printf("  first flew      at step %lld, %.1f s into training\n", static_cast<long long>(flew->step),
                flew->seconds);
  for (const auto& p : perturbed)
    std::printf("  perturbed +-%.0f %% (%d models x %d): hover %.1f %% survive (worst model %.1f %%), error %.3f m, "
                "%.3f m in xy; episode length %.1f\n",
                100 * p.spread, p.models, p.episodes_per_model, 100 * p.hover_survival,
                100 * p.worst_model_hover_survival, p.hover_position_error_m, p.hover_position_error_xy_m,
                p.episode_length_mean);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Evaluate a trained policy: episodes from the training distribution and a hover test");
  static EvalOptions o;
  cmd->add_option("--checkpoint", o.checkpoint, "Run directory or checkpoint file");
  cmd->add_option("--header", o.header, "A firmware policy header (policy.h, export's or the page's download) instead of a checkpoint");
  cmd->add_option("--episodes", o.episodes, "Episodes")->check(whole_number(1, kMaxEvaluationEpisodes));
  cmd->add_option("--seed", o.seed, "Evaluation seed")->check(seed_number());
  cmd->add_flag("--json", o.as_json, "Print one JSON object");
  cmd->add_flag("--readiness", o.readiness,
                "Fly the flight readiness suite instead (configs/readiness.json: heavier, lighter, weaker, late "
                "state, noise, a steady push) and print a table and a verdict");
  cmd->add_option("--conditions", o.conditions, "A readiness suite file of your own (implies --readiness)");
  cmd->add_option("--threads", o.threads, kThreadsHelp)->check(whole_number(1, 2));
  cmd->add_option("--eval-overrides", o.overrides, "JSON overrides of the MDP/model to fly under (as train's)");
  cmd->add_option("--model", o.model, "Fly on this airframe: a preset or a model JSON file (default: the trained one)");
  cmd->add_option("--perturb", o.perturb,
                  "Also fly models perturbed by these relative spreads, e.g. 0.1,0.2 (every parameter times a "
                  "factor in [1 - S, 1 + S])")
      ->delimiter(',')
      ->check(number_in(0, 0.99));
  cmd->add_option("--perturb-models", o.perturb_models, "Perturbed models per spread (fixed seed)")
      ->check(whole_number(1, kMaxPerturbedModels))
      ->capture_default_str();
  cmd->add_option("--perturb-episodes", o.perturb_episodes, "Hover flights and episodes per perturbed model")
      ->check(whole_number(1, kMaxEvaluationEpisodes))
      ->capture_default_str();
  cmd->callback([] { run_eval(o); });
}

void add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write the policy as a firmware-ready C header");
  static std::string checkpoint, out;
  static bool readiness = false;
  cmd->add_option("--checkpoint", checkpoint, "Run directory or checkpoint file")->required();
  cmd->add_option("--out", out, "Header file to write")->required();
  cmd->add_flag("--readiness", readiness,
                "Fly the flight readiness suite first and write its table and verdict into the header's comment");
  cmd->callback([] {
    check_replaceable(out, "--out", "policy header", kPolicyHeaderStart);
    const auto trainer = load_checkpoint(checkpoint_file(checkpoint).string());
    PolicyHeaderInfo info = policy_header_info(*trainer);
    if (readiness) {
      WorkerThread helper(true);
      info.notes = readiness_notes(run_readiness(trainer->policy(), trainer->config(), default_readiness_suite(),
                                                 kFlightCheckEpisodes, kFlightCheckSeed, &helper));
    }
    write_file_atomically(out, write_policy_header(info));
  });
}

}  // namespace rotorlab::cli

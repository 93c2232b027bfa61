// `rotorlab eval` and `rotorlab export`: use a trained run's checkpoint.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/cli/commands.hpp"
#include "core/cli/json_input.hpp"
#include "core/cli/number_options.hpp"
#include "core/cli/output_file.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/policy_export.hpp"
#include "core/util/atomic_file.hpp"

namespace rotorlab::cli {
namespace {

// --checkpoint takes a run directory or the checkpoint file itself.
std::unique_ptr<Td3> open_checkpoint(const std::string& where) {
  const std::filesystem::path p(where);
  return load_checkpoint(std::filesystem::is_directory(p) ? (p / "checkpoint").string() : where);
}

void run_eval(const std::string& checkpoint, int episodes, uint64_t seed, bool as_json, const std::string& overrides) {
  const auto td3 = open_checkpoint(checkpoint);
  // --eval-overrides: the same JSON as `rotorlab train --eval-overrides`.
  const auto o = overrides.empty() ? nlohmann::json::object() : read_json_file(overrides);
  const EvaluationSetting s = evaluation_setting(td3->config(), o);
  const EvaluationResult e = evaluate_policy(td3->policy(), s.model, s.mdp, episodes, seed);
  const HoverResult h = hover_test(td3->policy(), s.model, s.mdp, episodes, seed + 1);
  if (as_json) {
    nlohmann::json out = evaluation_to_json(e);
    out.update({{"step", td3->step()},
                {"hover_survival", h.survival},
                {"hover_position_error_m", h.position_error_m},
                {"hover_position_error_xy_m", h.position_error_xy_m}});
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("policy after %lld steps, %d episodes\n", static_cast<long long>(td3->step()), episodes);
  std::printf("  episode length  %.1f +- %.1f of %d\n", e.length_mean, e.length_std, td3->mdp().episode_steps);
  std::printf("  return          %.1f +- %.1f\n", e.return_mean, e.return_std);
  std::printf("  hover 20 s      %.1f %% survive, mean position error %.3f m, %.3f m in xy (last 10 s)\n",
              100 * h.survival, h.position_error_m, h.position_error_xy_m);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Evaluate a trained policy: episodes from the training distribution and a hover test");
  static std::string checkpoint;
  static int episodes = 256;
  static uint64_t seed = 12345;
  static bool as_json = false;
  static std::string overrides;
  cmd->add_option("--checkpoint", checkpoint, "Run directory or checkpoint file")->required();
  cmd->add_option("--episodes", episodes, "Episodes")->check(whole_number(1, kMaxEvaluationEpisodes));
  cmd->add_option("--seed", seed, "Evaluation seed")->check(seed_number());
  cmd->add_flag("--json", as_json, "Print one JSON object");
  cmd->add_option("--eval-overrides", overrides, "JSON overrides of the MDP/model to fly under (as train's)");
  cmd->callback([] { run_eval(checkpoint, episodes, seed, as_json, overrides); });
}

void add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Write the policy as a firmware-ready C header");
  static std::string checkpoint, out;
  cmd->add_option("--checkpoint", checkpoint, "Run directory or checkpoint file")->required();
  cmd->add_option("--out", out, "Header file to write")->required();
  cmd->callback([] {
    check_replaceable(out, "--out", "policy header", kPolicyHeaderStart);
    write_file_atomically(out, export_policy_header(*open_checkpoint(checkpoint)));
  });
}

}  // namespace rotorlab::cli

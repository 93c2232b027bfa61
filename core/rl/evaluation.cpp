#include "core/rl/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/batch_environment.hpp"

namespace rotorlab {

EvaluationSetting evaluation_setting(const TrainingConfig& trained, const nlohmann::json& overrides) {
  if (!overrides.is_object()) throw ConfigError("evaluation overrides must be an object, got " + overrides.dump());
  for (const auto& item : overrides.items())
    if (item.key() != "mdp" && item.key() != "model")
      throw ConfigError("evaluation overrides change only \"mdp\" and \"model\", not \"" + item.key() + "\"", item.key());
  const TrainingConfig c = with_overrides(trained, overrides);
  if (c.mdp.actor_observation_dim() != trained.mdp.actor_observation_dim())
    throw ConfigError("config field \"mdp.action_history\": the evaluation must keep the policy's observation (" +
                          std::to_string(trained.mdp.action_history) + " actions of history)",
                      "mdp.action_history");
  return {c.model, c.mdp};
}
namespace {

// Flies `episodes` environments until each has ended once (or `steps` have passed) and
// calls per_step(batch, alive) after every step, alive[i] still true for episodes that
// have not ended before this step.
template <class PerStep>
void fly(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
         uint64_t seed, int steps, PerStep&& per_step) {
  BatchEnvironment batch(model, mdp, episodes, seed, 7);
  const int dim = mdp.actor_observation_dim(), width = batch.width();
  nn::MlpWorkspace<float> workspace(actor, width);
  Eigen::MatrixXf input(dim, width);
  std::vector<float> actions(4 * static_cast<size_t>(width));
  std::vector<uint8_t> alive(width, 1);
  int remaining = episodes;
  for (int t = 0; t < steps && remaining > 0; ++t) {
    // The batch stores observations feature-major; the network takes one column each.
    input = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        batch.observation(), dim, width);
    Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(actions.data(), 4, width) =
        actor.forward(input, workspace);
    batch.step(actions.data(), mdp.reward_weights.target);
    per_step(batch, alive);
    for (int i = 0; i < episodes; ++i)
      if (alive[i] && (batch.terminated()[i] || batch.truncated()[i])) {
        alive[i] = 0;
        --remaining;
      }
  }
}

}  // namespace

EvaluationResult evaluate_policy(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                 int episodes, uint64_t seed) {
  std::vector<double> length(episodes, 0), total(episodes, 0);
  fly(actor, model, mdp, episodes, seed, mdp.episode_steps, [&](const BatchEnvironment& b, const std::vector<uint8_t>& alive) {
    for (int i = 0; i < episodes; ++i)
      if (alive[i]) {
        length[i] += 1;
        total[i] += b.reward()[i];
      }
  });
  EvaluationResult r;
  r.episodes = episodes;
  for (int i = 0; i < episodes; ++i) {
    r.length_mean += length[i] / episodes;
    r.return_mean += total[i] / episodes;
  }
  for (int i = 0; i < episodes; ++i) {
    r.length_std += (length[i] - r.length_mean) * (length[i] - r.length_mean) / episodes;
    r.return_std += (total[i] - r.return_mean) * (total[i] - r.return_mean) / episodes;
  }
  r.length_std = std::sqrt(r.length_std);
  r.return_std = std::sqrt(r.return_std);
  return r;
}

HoverResult hover_test(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                       uint64_t seed, int steps) {
  MdpConfig hover = mdp;
  hover.guidance = 1;  // every start level at the origin
  hover.episode_steps = steps;
  std::vector<double> error(episodes, 0), samples(episodes, 0);
  std::vector<uint8_t> crashed(episodes, 0);
  int t = 0;
  fly(actor, model, hover, episodes, seed, steps, [&](const BatchEnvironment& b, const std::vector<uint8_t>& alive) {
    ++t;
    for (int i = 0; i < episodes; ++i) {
      if (!alive[i]) continue;
      if (b.terminated()[i]) crashed[i] = 1;
      // A finished environment has already been restarted: its state is a new episode's.
      if (t > steps / 2 && !b.terminated()[i] && !b.truncated()[i]) {
        const auto s = b.state(i);
        const float* p = s.position();
        error[i] += std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        samples[i] += 1;
      }
    }
  });
  HoverResult r;
  r.episodes = episodes;
  int survivors = 0;
  for (int i = 0; i < episodes; ++i)
    if (!crashed[i]) {
      ++survivors;
      r.position_error_m += error[i] / std::max(samples[i], 1.0);
    }
  r.survival = static_cast<double>(survivors) / episodes;
  r.position_error_m = survivors ? r.position_error_m / survivors : INFINITY;
  return r;
}

}  // namespace rotorlab

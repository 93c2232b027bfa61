#pragma once
// The reward-weight curriculum: weights start at `initial` and are multiplied by
// `factor` every `interval` steps (not at step 0), capped at `target`. The trainer
// advances it and, with reward recalculation, rewrites its replay buffer's rewards.
#include <algorithm>
#include <cstdint>

#include "core/mdp/mdp_config.hpp"

namespace rotorlab {

class Curriculum {
 public:
  explicit Curriculum(const MdpConfig& config)
      : config_(config.reward.weights),
        weights_(config.curriculum ? config.reward.weights.initial : config.reward.weights.target),
        enabled_(config.curriculum) {}

  const RewardWeights& weights() const { return weights_; }
  // Whether the weights change when `step` environment steps have been taken.
  bool due(int64_t step) const { return enabled_ && step > 0 && step % config_.interval == 0; }
  void advance() {
    const auto grow = [](float w, float factor, float cap) {
      // Factors above one grow towards the cap from below; below one shrink towards it.
      return factor >= 1 ? std::min(w * factor, cap) : std::max(w * factor, cap);
    };
    const auto& f = config_.factor;
    const auto& t = config_.target;
    weights_ = {grow(weights_.position, f.position, t.position),
                grow(weights_.orientation, f.orientation, t.orientation),
                grow(weights_.linear_velocity, f.linear_velocity, t.linear_velocity),
                grow(weights_.angular_velocity, f.angular_velocity, t.angular_velocity),
                grow(weights_.action, f.action, t.action)};
  }
  void set_weights(const RewardWeights& w) { weights_ = w; }

 private:
  CurriculumConfig config_;
  RewardWeights weights_;
  bool enabled_;
};

}  // namespace rotorlab

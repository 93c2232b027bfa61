#pragma once
// The off-policy machinery every algorithm here shares, so each algorithm's file holds
// only its learning: one environment stepped with the algorithm's exploring actions, each
// transition kept in the replay buffer, the curriculum advanced on its schedule with the
// stored rewards recalculated (TrainingConfig::reward_recalculation), the acting state, and the
// divergence check's verdict, which holds for every later step.
#include <cstdint>
#include <string>
#include <vector>

#include "core/mdp/curriculum.hpp"
#include "core/mdp/environment.hpp"
#include "core/rl/replay_buffer.hpp"
#include "core/rl/trainer.hpp"
#include "core/rl/training_config.hpp"
#include "core/util/random.hpp"

namespace rotorlab {

class Experience {
 public:
  explicit Experience(const TrainingConfig& config);

  // The actor's observation to act on, a new episode begun first when the last one ended.
  const std::vector<float>& observation_to_act_on();
  // Steps the environment with `action` (in [-1, 1]) from that observation, stores the
  // transition (and the episode's final state) and advances the curriculum when due; the
  // time goes to timing.simulation and timing.curriculum.
  void take(const float action[4], TrainingTiming& timing);

  int64_t step() const { return step_; }
  const ReplayBuffer& buffer() const { return buffer_; }
  const Environment& environment() const { return env_; }
  const Curriculum& curriculum() const { return curriculum_; }
  const std::vector<float>& observation() const { return observation_; }

  // Records why training diverged and throws TrainingDiverged, naming the setting with its
  // value; check() throws the same on every later call.
  [[noreturn]] void diverged(const std::string& what, const char* setting, double value);
  void check() const;

  // The state for checkpoints, in three parts so that an algorithm's own pieces can join
  // the same sections: "random_streams" (the environment's stream); "environment" and
  // "acting" (observation, privileged values, episode flag, step); "curriculum" and
  // "replay_buffer".
  void visit_random_stream(const Trainer::StateVisitor& visit);
  void visit_environment_and_acting(const Trainer::StateVisitor& visit);
  void visit_curriculum_and_buffer(const Trainer::StateVisitor& visit, ReplayBuffer::Layout layout);

 private:
  void observe();

  const TrainingConfig& config_;
  Environment env_;
  Curriculum curriculum_;
  ReplayBuffer buffer_;
  Rng env_rng_;
  std::vector<float> observation_, privileged_;
  bool episode_over_ = true;
  int64_t step_ = 0;
  std::string divergence_;  // why training diverged; empty while it is sound
};

}  // namespace rotorlab

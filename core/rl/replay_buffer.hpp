#pragma once
// Replay buffer that stores states, not transitions, and rebuilds the rest.
//
// Each record is one visited state of an episode: the actor's 18 noisy state values,
// the privileged (noise-free) critic values, and the action taken there with its reward.
// A transition is a record followed by the next record of the same episode; an episode's
// final state is a record without action, marked terminated or truncated. The action
// history of the actor observation is rebuilt from the actions of the preceding records,
// so a 146-wide observation costs 18 stored floats and nothing is stored twice: about
// 210 bytes per step, a tenth of storing (s, s') observations.
//
// Records live in a ring of fixed capacity, allocated once (as zero pages that cost memory
// only once written: the ring is sized for the whole run); sampling is uniform with
// replacement over stored transitions. Reward recalculation rewrites every stored reward
// from the stored privileged state and action (reference §2, curriculum).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mdp/mdp_config.hpp"
#include "core/mdp/observation.hpp"
#include "core/util/random.hpp"
#include "core/util/zeroed_array.hpp"

namespace rotorlab {

enum class RecordKind : uint8_t { transition = 0, terminated = 1, truncated = 2 };

class ReplayBuffer {
 public:
  // `capacity` records, each with config.privileged_observation_dim() privileged values;
  // `config` as the environment resolved it (Environment::config()), for the rewards.
  ReplayBuffer(const MdpConfig& config, int64_t capacity);

  // Appends the state at `episode_step` of the current episode with the action taken there
  // and its reward.
  void add_transition(const float* actor_state, const float* privileged, const float action[4], float reward,
                      int episode_step);
  // Appends an episode's last state (no action follows).
  void add_final(const float* actor_state, const float* privileged, RecordKind kind, int episode_step);

  int64_t capacity() const { return capacity_; }
  int64_t size() const { return size_; }            // records held
  int64_t transitions() const { return transitions_; }  // of which followed by a next state
  int64_t head() const { return head_; }

  // A record index drawn uniformly among the transitions whose rebuilt observations are
  // complete (their history and next state have not been overwritten).
  int64_t sample(Rng& rng) const;

  // Asks the cache for what rebuilding transition i (record i and its next record) reads,
  // without waiting: a batch's records lie at random in megabytes of buffer, and gathering
  // them one after the other would wait on memory for each. No effect on any value.
  void prefetch_transition(int64_t i) const;

  // Actor observation of record i (dim = config.actor_observation_dim()), rebuilt.
  void actor_observation(int64_t i, float* out) const;
  // What the critic sees of record i (dim = config.critic_observation_dim()).
  void critic_observation(int64_t i, float* out) const;
  const float* privileged(int64_t i) const { return &privileged_[static_cast<size_t>(i) * privileged_dim_]; }
  const float* action(int64_t i) const { return &actions_[static_cast<size_t>(i) * 4]; }
  float reward(int64_t i) const { return rewards_[i]; }
  RecordKind kind(int64_t i) const { return static_cast<RecordKind>(kinds_[i]); }
  int64_t next(int64_t i) const { return i + 1 == capacity_ ? 0 : i + 1; }

  // Rewrites every stored reward with new weights.
  void recalculate_rewards(const RewardWeights& weights);

  // Raw storage for checkpoints, in one of two layouts. `written`: the counters, then the
  // records written so far (those before head while the ring has not wrapped), so the
  // checkpoint of a young run is not mostly empty ring. `whole` (checkpoint versions 1 and
  // 2): every record of the ring, then the counters. Either way the counters are checked
  // once visited (after a load): std::invalid_argument says what does not fit the ring.
  enum class Layout { written, whole };
  template <class F>
  void for_each_array(F&& f, Layout layout) {
    const auto counters = [&] {
      f(&head_, sizeof head_);
      f(&size_, sizeof size_);
      f(&transitions_, sizeof transitions_);
      check_counters();
    };
    if (layout == Layout::written) counters();
    const size_t n = layout == Layout::written ? static_cast<size_t>(size_) : static_cast<size_t>(capacity_);
    f(actor_state_.data(), n * kStateObservationDim * sizeof(float));
    f(privileged_.data(), n * static_cast<size_t>(privileged_dim_) * sizeof(float));
    f(actions_.data(), n * 4 * sizeof(float));
    f(rewards_.data(), n * sizeof(float));
    f(episode_steps_.data(), n * sizeof(int32_t));
    f(kinds_.data(), n);
    if (layout == Layout::whole) counters();
  }

 private:
  void append(const float* actor_state, const float* privileged, int episode_step, RecordKind kind);
  bool complete(int64_t i) const;
  void check_counters() const;

  MdpConfig config_;
  int64_t capacity_;
  int privileged_dim_;
  ZeroedArray<float> actor_state_;  // [capacity][18]
  ZeroedArray<float> privileged_;   // [capacity][privileged_dim]
  ZeroedArray<float> actions_;      // [capacity][4]
  ZeroedArray<float> rewards_;
  ZeroedArray<int32_t> episode_steps_;
  std::vector<uint8_t> kinds_;      // written whole: unwritten records read as "terminated"
  int64_t head_ = 0;  // next record written
  int64_t size_ = 0;
  int64_t transitions_ = 0;
};

}  // namespace rotorlab

#include "core/rl/replay_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/mdp/reward.hpp"

namespace rotorlab {

ReplayBuffer::ReplayBuffer(const MdpConfig& config, int64_t capacity)
    : config_(config),
      capacity_(capacity >= 2 ? capacity : throw std::invalid_argument("replay buffer capacity must be at least 2")),
      privileged_dim_(config.privileged_observation_dim()),
      actor_state_(static_cast<size_t>(capacity) * kStateObservationDim),
      privileged_(static_cast<size_t>(capacity) * static_cast<size_t>(privileged_dim_)),
      actions_(static_cast<size_t>(capacity) * 4),
      rewards_(static_cast<size_t>(capacity)),
      episode_steps_(static_cast<size_t>(capacity)),
      kinds_(static_cast<size_t>(capacity), static_cast<uint8_t>(RecordKind::terminated)) {
  // Recalculated rewards must equal the environment's: the baseline it resolved, not "hover".
  if (config.reward.action_baseline.hover)
    throw std::invalid_argument("replay buffer: the MDP's action baseline must be resolved for the model (Environment::config())");
}

// What append() keeps true: the ring fills from record 0, so until it wraps head == size.
void ReplayBuffer::check_counters() const {
  const bool fits = size_ >= 0 && size_ <= capacity_ && head_ >= 0 && head_ < capacity_ &&
                    (size_ == capacity_ || head_ == size_) && transitions_ >= 0 && transitions_ <= size_;
  if (!fits)
    throw std::invalid_argument("replay buffer counters (head " + std::to_string(head_) + ", size " +
                                std::to_string(size_) + ", transitions " + std::to_string(transitions_) +
                                ") do not fit its ring of " + std::to_string(capacity_) + " records");
}

void ReplayBuffer::append(const float* actor_state, const float* privileged, int episode_step, RecordKind kind) {
  const size_t i = static_cast<size_t>(head_);
  if (size_ == capacity_ && kinds_[i] == static_cast<uint8_t>(RecordKind::transition)) --transitions_;
  std::memcpy(&actor_state_[i * kStateObservationDim], actor_state, kStateObservationDim * sizeof(float));
  std::memcpy(&privileged_[i * privileged_dim_], privileged, static_cast<size_t>(privileged_dim_) * sizeof(float));
  episode_steps_[i] = episode_step;
  kinds_[i] = static_cast<uint8_t>(kind);
  head_ = next(head_);
  size_ = std::min(size_ + 1, capacity_);
}

void ReplayBuffer::add_transition(const float* actor_state, const float* privileged, const float action[4],
                                  float reward, int episode_step) {
  const size_t i = static_cast<size_t>(head_);
  append(actor_state, privileged, episode_step, RecordKind::transition);
  std::memcpy(&actions_[i * 4], action, 4 * sizeof(float));
  rewards_[i] = reward;
  ++transitions_;
}

void ReplayBuffer::add_final(const float* actor_state, const float* privileged, RecordKind kind,
                             int episode_step) {
  const size_t i = static_cast<size_t>(head_);
  append(actor_state, privileged, episode_step, kind);
  std::memset(&actions_[i * 4], 0, 4 * sizeof(float));
  rewards_[i] = 0;
}

// A transition is usable when its next state has been written and the records its
// action history reads have not been overwritten since (only after the ring wraps).
bool ReplayBuffer::complete(int64_t i) const {
  if (kinds_[i] != static_cast<uint8_t>(RecordKind::transition)) return false;
  const int64_t n = next(i);
  if (n == head_) return false;  // the next state is not stored yet
  if (size_ < capacity_) return true;
  // Records oldest .. head-1 are valid; the history of i reaches back min(step, N_H).
  const int64_t reach = std::min<int64_t>(episode_steps_[i], config_.action_history);
  const int64_t age = (i - head_ + capacity_) % capacity_;  // 0 = oldest
  return age >= reach;
}

int64_t ReplayBuffer::sample(Rng& rng) const {
  if (transitions_ == 0) throw std::logic_error("sampling an empty replay buffer");
  for (;;) {
    const auto i = static_cast<int64_t>(rng.uniform() * static_cast<float>(size_));
    const int64_t index = std::min(i, size_ - 1);
    if (complete(index)) return index;
  }
}

void ReplayBuffer::prefetch_transition(int64_t i) const {
  const int64_t n = next(i);
  const auto lines = [](const void* start, size_t bytes) {
    const char* p = static_cast<const char*>(start);
    for (size_t offset = 0; offset < bytes; offset += 64) __builtin_prefetch(p + offset);
    __builtin_prefetch(p + bytes - 1);
  };
  for (const int64_t r : {i, n}) {
    lines(&actor_state_[static_cast<size_t>(r) * kStateObservationDim], kStateObservationDim * sizeof(float));
    lines(privileged(r), static_cast<size_t>(privileged_dim_) * sizeof(float));
    __builtin_prefetch(&episode_steps_[r]);
    __builtin_prefetch(&kinds_[r]);
  }
  __builtin_prefetch(&rewards_[i]);
  // The action history of either record: the actions of up to action_history records
  // before the next one (not across the ring's end, which is rare).
  const int64_t first = std::max<int64_t>(0, n - config_.action_history);
  lines(&actions_[static_cast<size_t>(first) * 4], static_cast<size_t>(n - first + 1) * 4 * sizeof(float));
}

void ReplayBuffer::actor_observation(int64_t i, float* out) const {
  std::memcpy(out, &actor_state_[static_cast<size_t>(i) * kStateObservationDim], kStateObservationDim * sizeof(float));
  const int n = config_.action_history;
  if (n == 0) return;
  float* history = out + kStateObservationDim;
  // Slots before the episode's first action hold the normalised initial rotor speed, 0.
  const int known = std::min(episode_steps_[i], n);
  std::fill(history, history + 4 * (n - known), 0.0f);
  int64_t first = i - known;
  if (first < 0) first += capacity_;
  if (first + known <= capacity_) {
    std::memcpy(history + 4 * (n - known), &actions_[static_cast<size_t>(first) * 4],
                static_cast<size_t>(known) * 4 * sizeof(float));
  } else {  // the window wraps around the ring's end
    const int64_t tail = capacity_ - first;
    std::memcpy(history + 4 * (n - known), &actions_[static_cast<size_t>(first) * 4],
                static_cast<size_t>(tail) * 4 * sizeof(float));
    std::memcpy(history + 4 * (n - known + tail), actions_.data(),
                static_cast<size_t>(known - tail) * 4 * sizeof(float));
  }
}

void ReplayBuffer::critic_observation(int64_t i, float* out) const {
  write_critic_observation(config_, privileged(i), [&](float* actor) { actor_observation(i, actor); }, out);
}

void ReplayBuffer::recalculate_rewards(const RewardWeights& weights) {
  for (int64_t i = 0; i < size_; ++i)
    if (kinds_[i] == static_cast<uint8_t>(RecordKind::transition))
      rewards_[i] = reward_from_observation(weights, config_, privileged(i), action(i));
}

}  // namespace rotorlab

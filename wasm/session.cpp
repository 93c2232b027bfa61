#include "wasm/session.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/environment.hpp"
#include "core/observation.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/policy_export.hpp"

namespace rotorlab::web {
namespace {

constexpr float kTwoPi = 6.28318531f;

TrainingConfig parse_config(const std::string& text, bool threads) {
  TrainingConfig config = training_config_from_json(nlohmann::json::parse(text));
  if (!threads) config.td3.parallel_critics = false;
  validate(config);
  return config;
}

void write_frame(const QuadrotorState<float>& s, float* out) {
  for (int i = 0; i < 3; ++i) out[i] = s.position()[i];
  for (int i = 0; i < 4; ++i) out[3 + i] = s.orientation()[i];
  for (int i = 0; i < 4; ++i) out[7 + i] = s.rpm()[i];
}

bool finite_state(const QuadrotorState<float>& s) {
  for (float v : s.values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

void figure_eight_reference(float t, float period, float scale, float position[3], float velocity[3]) {
  const float omega = kTwoPi / period;
  const float phase = omega * std::fmod(t, period);
  position[0] = scale * std::cos(phase);
  position[1] = scale * 0.5f * std::sin(2.0f * phase);
  position[2] = 0.0f;
  velocity[0] = -scale * omega * std::sin(phase);
  velocity[1] = scale * omega * std::cos(2.0f * phase);
  velocity[2] = 0.0f;
}

TrainerSession::TrainerSession(const std::string& config_json, bool threads) {
  const TrainingConfig c = parse_config(config_json, threads);
  td3_ = std::make_unique<Td3>(c.model, c.mdp, c.td3, c.seed);
}

TrainerSession::TrainerSession(std::unique_ptr<Td3> td3) : td3_(std::move(td3)) {}

std::unique_ptr<TrainerSession> TrainerSession::from_checkpoint(const std::string& bytes) {
  std::unique_ptr<Td3> td3 = checkpoint_from_bytes(bytes);
  return std::unique_ptr<TrainerSession>(new TrainerSession(std::move(td3)));
}

std::string TrainerSession::config_json() const { return training_config_to_json(training_config_of(*td3_)).dump(); }

EvaluationResult TrainerSession::evaluate(int episodes, uint64_t seed) const {
  return evaluate_policy(td3_->actor(), td3_->model(), td3_->mdp(), episodes, seed);
}

Rollout TrainerSession::rollout_sampled(int drones, int steps, uint64_t seed) const {
  Rng rng(seed, 20);
  std::vector<EpisodeStart> starts;
  for (int i = 0; i < drones; ++i) starts.push_back(sample_episode_start(td3_->model(), td3_->mdp(), rng));
  return rollout(starts, steps, seed);
}

Rollout TrainerSession::rollout(const std::vector<EpisodeStart>& starts, int steps, uint64_t seed) const {
  const MdpConfig& mdp = td3_->mdp();
  const int n = static_cast<int>(starts.size()), dim = mdp.actor_observation_dim();
  Rollout r;
  r.drones = n;
  r.steps = steps;
  r.length.assign(static_cast<size_t>(n), 1);
  r.frames.resize(static_cast<size_t>(n) * (steps + 1) * kFrameValues);
  std::vector<Environment> envs(static_cast<size_t>(n), Environment(td3_->model(), mdp));
  std::vector<uint8_t> alive(static_cast<size_t>(n), 1);
  std::vector<float> observations(static_cast<size_t>(dim) * n), actions(4 * static_cast<size_t>(n));
  Rng noise(seed, 21);
  auto frame = [&](int drone, int t) { return &r.frames[(static_cast<size_t>(drone) * (steps + 1) + t) * kFrameValues]; };
  for (int i = 0; i < n; ++i) {
    envs[i].reset(starts[i]);
    write_frame(envs[i].state(), frame(i, 0));
  }
  for (int t = 1; t <= steps; ++t) {
    // One batched forward pass for every drone still flying (finished ones act too, unused).
    for (int i = 0; i < n; ++i) envs[i].observe(&observations[static_cast<size_t>(i) * dim], nullptr, noise);
    td3_->act(observations.data(), n, actions.data());
    for (int i = 0; i < n; ++i) {
      if (alive[i]) {
        const StepResult s = envs[i].step(&actions[4 * static_cast<size_t>(i)], mdp.reward_weights.target);
        if (s.terminated || !finite_state(envs[i].state())) alive[i] = 0;
        else r.length[i] = t + 1;
        write_frame(envs[i].state(), frame(i, t));
      } else {
        std::copy_n(frame(i, t - 1), kFrameValues, frame(i, t));
      }
    }
  }
  return r;
}

TrackingResult TrainerSession::figure_eight(const TrackingOptions& o) const {
  const MdpConfig& mdp = td3_->mdp();
  const QuadrotorModel& model = td3_->model();
  const int dim = mdp.actor_observation_dim();
  const int steps = std::max(1, static_cast<int>(std::lround(o.laps * o.period / model.dt)));
  const int lap_steps = static_cast<int>(std::lround(o.period / model.dt));

  // Start hovering, level and still, on the reference's first point; the disturbance is
  // drawn as in training.
  Rng rng(o.seed, 22);
  EpisodeStart start = sample_episode_start(model, mdp, rng);
  float p_ref[3], v_ref[3];
  figure_eight_reference(0, o.period, o.scale, p_ref, v_ref);
  auto& s = start.state;
  s.set(s.position(), {p_ref[0], p_ref[1], p_ref[2]});
  s.set(s.orientation(), {1, 0, 0, 0});
  s.set(s.linear_velocity(), {0, 0, 0});
  s.set(s.angular_velocity(), {0, 0, 0});
  const float hover = static_cast<float>(hover_rpm(model));
  s.set(s.rpm(), {hover, hover, hover, hover});

  TrackingResult result;
  Rollout& r = result.flight;
  r.drones = 1;
  r.steps = steps;
  r.length = {1};
  r.frames.resize(static_cast<size_t>(steps + 1) * kFrameValues);
  result.reference.resize(static_cast<size_t>(steps + 1) * 3);
  Environment env(model, mdp);
  env.reset(start);
  write_frame(env.state(), r.frames.data());
  std::copy_n(p_ref, 3, result.reference.data());

  std::vector<float> observation(static_cast<size_t>(dim));
  float action[4];
  double squared = 0, squared_late = 0;
  int counted = 0, counted_late = 0;
  for (int t = 1; t <= steps; ++t) {
    if (!result.lost) {
      figure_eight_reference(static_cast<float>((t - 1) * model.dt), o.period, o.scale, p_ref, v_ref);
      env.observe(observation.data(), nullptr, rng);
      for (int i = 0; i < 3; ++i) {
        observation[i] = std::clamp(observation[i] - p_ref[i], -o.position_clip, o.position_clip);
        observation[12 + i] = std::clamp(observation[12 + i] - v_ref[i], -o.velocity_clip, o.velocity_clip);
      }
      td3_->act(observation.data(), 1, action);
      env.step(action, mdp.reward_weights.target);  // the position box does not apply here
    }
    figure_eight_reference(static_cast<float>(t * model.dt), o.period, o.scale, p_ref, v_ref);
    std::copy_n(p_ref, 3, &result.reference[static_cast<size_t>(t) * 3]);
    float* f = &r.frames[static_cast<size_t>(t) * kFrameValues];
    if (result.lost) {
      std::copy_n(f - kFrameValues, kFrameValues, f);
      continue;
    }
    write_frame(env.state(), f);
    const float* p = env.state().position();
    const double e2 = (p[0] - p_ref[0]) * (p[0] - p_ref[0]) + (p[1] - p_ref[1]) * (p[1] - p_ref[1]) +
                      (p[2] - p_ref[2]) * (p[2] - p_ref[2]);
    if (!finite_state(env.state()) || !(std::sqrt(e2) <= o.lost_distance)) {
      result.lost = true;
      continue;
    }
    r.length[0] = t + 1;
    squared += e2;
    ++counted;
    if (t > lap_steps) {
      squared_late += e2;
      ++counted_late;
    }
  }
  result.rmse = counted ? std::sqrt(squared / counted) : 0;
  result.rmse_after_first_lap = counted_late ? std::sqrt(squared_late / counted_late) : 0;
  return result;
}

std::string TrainerSession::export_header() const { return export_policy_header(*td3_); }

std::string TrainerSession::checkpoint() { return checkpoint_bytes(*td3_); }

}  // namespace rotorlab::web

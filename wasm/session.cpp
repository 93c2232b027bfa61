#include "wasm/session.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "core/control/policy_controller.hpp"
#include "core/control/tracking.hpp"
#include "core/control/trajectory.hpp"
#include "core/mdp/environment.hpp"
#include "core/mdp/observation.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/flight_check.hpp"
#include "core/rl/policy_export.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab::web {
namespace {

TrainingConfig parse_config(const std::string& text, bool threads) {
  TrainingConfig config = training_config_from_json(parse_json(text));
  if (!threads) config.threads = 1;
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

TrainerSession::TrainerSession(const std::string& config_json, bool threads)
    : TrainerSession(make_trainer(parse_config(config_json, threads))) {}

TrainerSession::TrainerSession(std::unique_ptr<Trainer> trainer)
    : trainer_(std::move(trainer)), run_(*trainer_, kDefaultEvaluationInterval) {}

std::unique_ptr<TrainerSession> TrainerSession::from_checkpoint(const std::string& bytes) {
  std::unique_ptr<Trainer> trainer = checkpoint_from_bytes(bytes);
  return std::unique_ptr<TrainerSession>(new TrainerSession(std::move(trainer)));
}

std::string TrainerSession::config_json() const { return training_config_to_json(trainer_->config()).dump(); }

Rollout TrainerSession::rollout_sampled(int drones, int steps, uint64_t seed) const {
  Rng rng(seed, 20);
  std::vector<EpisodeStart> starts;
  const MdpConfig judged = under_paper_conditions(trainer_->mdp());
  for (int i = 0; i < drones; ++i) starts.push_back(sample_episode_start(trainer_->model(), judged, rng));
  return rollout(starts, steps, seed);
}

Rollout TrainerSession::rollout(const std::vector<EpisodeStart>& starts, int steps, uint64_t seed) const {
  const MdpConfig mdp = under_paper_conditions(trainer_->mdp());
  const int n = static_cast<int>(starts.size()), dim = mdp.actor_observation_dim();
  Rollout r;
  r.drones = n;
  r.steps = steps;
  r.length.assign(static_cast<size_t>(n), 1);
  r.frames.resize(static_cast<size_t>(n) * (steps + 1) * kFrameValues);
  std::vector<Environment> envs(static_cast<size_t>(n), Environment(trainer_->model(), mdp));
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
    trainer_->act(observations.data(), n, actions.data());
    for (int i = 0; i < n; ++i) {
      if (alive[i]) {
        const StepResult s = envs[i].step(&actions[4 * static_cast<size_t>(i)], mdp.reward.weights.target);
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

FigureEightFlight TrainerSession::figure_eight(const FigureEightOptions& o) const {
  const LissajousTrajectory trajectory(o.period, o.cycles, o.scale);
  PolicyController policy(trainer_->policy(), trainer_->mdp().actor_observation_dim(), training_clip(trainer_->mdp()),
                          position_integral(trainer_->mdp(), trainer_->model().dt));
  TrackingConditions conditions;
  conditions.seed = o.seed;
  const TrackingResult flown = track(trainer_->model(), trainer_->mdp(), trajectory, policy, conditions);

  FigureEightFlight r;
  r.rmse = flown.rmse_m;
  r.rmse_xy = flown.rmse_xy_m;
  r.crashed = flown.crashed;
  const int frames = static_cast<int>(flown.samples.size());
  r.flight.drones = 1;
  r.flight.steps = frames - 1;
  r.flight.length = {frames};
  r.flight.frames.resize(static_cast<size_t>(frames) * kFrameValues);
  r.reference.resize(static_cast<size_t>(frames) * 3);
  for (int k = 0; k < frames; ++k) {
    const TrackingSample& s = flown.samples[static_cast<size_t>(k)];
    float* f = &r.flight.frames[static_cast<size_t>(k) * kFrameValues];
    for (int i = 0; i < 3; ++i) f[i] = s.position[i];
    for (int i = 0; i < 4; ++i) f[3 + i] = s.orientation[i];
    for (int i = 0; i < 4; ++i) f[7 + i] = s.rpm[i];
    for (int i = 0; i < 3; ++i) r.reference[static_cast<size_t>(k) * 3 + i] = s.reference[i];
  }
  return r;
}

void TrainerSession::start_live(int drones, double spacing_m, uint64_t seed) {
  live_ = std::make_unique<LiveFlight>(trainer_->model(), trainer_->mdp(), trainer_->policy(), drones, spacing_m, seed);
  live_frame_.assign(static_cast<size_t>(kLiveHeaderValues + drones * kLiveDroneValues), 0.0f);
}

const std::vector<float>& TrainerSession::live_frame() {
  if (!live_) throw std::logic_error("no live flight: start one first");
  const LiveFlight& f = *live_;
  float* out = live_frame_.data();
  out[0] = static_cast<float>(f.time());
  for (int i = 0; i < 3; ++i) {
    out[1 + i] = static_cast<float>(f.setpoint()[i]);
    out[4 + i] = static_cast<float>(f.centre()[i]);
  }
  out[7] = static_cast<float>(f.drones());
  out += kLiveHeaderValues;
  for (int d = 0; d < f.drones(); ++d, out += kLiveDroneValues) {
    write_frame(f.state(d), out);
    const Eigen::Vector3d r = f.reference(d);
    for (int i = 0; i < 3; ++i) out[kFrameValues + i] = static_cast<float>(r[i]);
    const PushOutcome& push = f.push_outcome(d);
    out[kFrameValues + 3] = f.lost(d) ? 1.0f : 0.0f;
    out[kFrameValues + 4] = static_cast<float>(f.distance(d));
    out[kFrameValues + 5] = static_cast<float>(static_cast<int>(push.state));
    out[kFrameValues + 6] = static_cast<float>(push.peak_error_m);
    out[kFrameValues + 7] = static_cast<float>(push.seconds);
  }
  return live_frame_;
}

std::vector<float> TrainerSession::live_log() const {
  if (!live_) throw std::logic_error("no live flight: start one first");
  const LiveFlight& f = *live_;
  std::vector<float> out;
  out.reserve(static_cast<size_t>(f.samples()) * f.drones() * kLiveLogRowValues);
  for (int d = 0; d < f.drones(); ++d)
    for (int k = 0; k < f.samples(); ++k) {
      out.push_back(static_cast<float>(f.sample_time(k)));
      const float* v = f.sample(d, k);
      out.insert(out.end(), v, v + kLiveLogValues);
    }
  return out;
}

std::unique_ptr<ReadinessRun> TrainerSession::start_readiness(const std::string& suite_json) {
  ReadinessSuite suite = default_readiness_suite();
  if (!suite_json.empty()) {
    try {
      suite = readiness_suite_from_json(parse_json(suite_json));
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(std::string("the readiness file is not valid JSON: ") + e.what());
    }
  }
  return std::make_unique<ReadinessRun>(run_.kept_policy(), trainer_->config(), suite, kFlightCheckEpisodes,
                                        kFlightCheckSeed, &trainer_->helper());
}

std::string TrainerSession::export_header() const {
  PolicyHeaderInfo info = policy_header_info(*trainer_, run_.kept_policy(), run_.kept_step());
  info.notes = header_notes_;
  return write_policy_header(info);
}

std::string TrainerSession::checkpoint() { return checkpoint_bytes(*trainer_); }

}  // namespace rotorlab::web

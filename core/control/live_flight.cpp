#include "core/control/live_flight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/control/tracking.hpp"

namespace rotorlab {
namespace {

const Eigen::Vector4d kLevel(1, 0, 0, 0);

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

int steps_for(double seconds, double dt) { return std::max(1, static_cast<int>(std::lround(seconds / dt))); }

}  // namespace

LiveFlight::LiveFlight(const QuadrotorModel& model, const MdpConfig& mdp, const nn::Mlp<float>& actor, int drones,
                       double spacing_m, uint64_t seed)
    : model_(model),
      flight_(tracking_mdp(mdp)),
      actor_(actor),
      clip_(training_clip(mdp)),
      integral_(position_integral(mdp, model.dt)),
      dt_(model.dt),
      seed_(seed) {
  if (drones < 1 || drones > kMaxLiveDrones)
    throw std::invalid_argument("live flight: 1 to " + std::to_string(kMaxLiveDrones) + " drones, not " +
                                std::to_string(drones));
  if (!(spacing_m >= 0 && spacing_m <= kMaxLiveSpacing))
    throw std::invalid_argument("live flight: the spacing must be 0 to " + std::to_string(kMaxLiveSpacing) + " m");
  const int dim = flight_.actor_observation_dim();
  if (actor.input_size() != dim)
    throw std::invalid_argument("live flight: the policy takes " + std::to_string(actor.input_size()) +
                                " inputs, the observation has " + std::to_string(dim));
  const size_t n = static_cast<size_t>(drones);
  envs_.assign(n, Environment(model_, flight_));
  for (int i = 0; i < drones; ++i) rngs_.emplace_back(this->seed(i));
  // A square formation around the setpoint, row by row.
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(drones))));
  const int rows = (drones + columns - 1) / columns;
  for (int i = 0; i < drones; ++i)
    places_.emplace_back(spacing_m * ((i % columns) - 0.5 * (columns - 1)), spacing_m * ((i / columns) - 0.5 * (rows - 1)), 0);
  shifts_.assign(n, Eigen::Vector3f::Zero());
  rest_.assign(n, 0);
  push_steps_.assign(n, 0);
  calm_steps_.assign(n, 0);
  pushed_at_.assign(n, 0);
  outcomes_.assign(n, PushOutcome{});
  observations_.resize(dim, drones);
  inputs_.resize(dim, drones);
  workspace_ = nn::MlpWorkspace<float>(actor, drones);
  log_.assign(static_cast<size_t>(kLiveLogSteps) * n * kLiveLogValues, 0.0f);
  log_time_.assign(kLiveLogSteps, 0.0);
  for (int i = 0; i < drones; ++i) restart(i);
  record();
}

Eigen::Vector3d LiveFlight::reference(int drone) const { return centre_ + places_[static_cast<size_t>(drone)]; }

double LiveFlight::distance(int drone) const {
  const float* p = state(drone).position();
  return (Eigen::Vector3d(p[0], p[1], p[2]) - reference(drone)).norm();
}

void LiveFlight::set_setpoint(const Eigen::Vector3d& position) {
  if (!finite(position)) throw std::invalid_argument("live flight: the setpoint must be finite");
  if (position.cwiseAbs().maxCoeff() > kLiveSetpointLimit)
    throw std::invalid_argument("live flight: the setpoint must be within " + std::to_string(kLiveSetpointLimit) +
                                " m of the origin per axis");
  setpoint_ = position;
}

void LiveFlight::push(int drone, const Eigen::Vector3d& velocity, const Eigen::Vector3d& angular_velocity, double seconds) {
  if (drone < 0 || drone >= drones())
    throw std::invalid_argument("live flight: there is no drone " + std::to_string(drone) + " (0 to " +
                                std::to_string(drones() - 1) + ")");
  if (!finite(velocity) || !finite(angular_velocity) || !std::isfinite(seconds))
    throw std::invalid_argument("live flight: a push must be finite");
  if (velocity.norm() > kMaxPushSpeed || angular_velocity.norm() > kMaxPushSpin || !(seconds > 0) ||
      seconds > kMaxPushSeconds)
    throw std::invalid_argument("live flight: a push adds at most " + std::to_string(kMaxPushSpeed) + " m/s and " +
                                std::to_string(kMaxPushSpin) + " rad/s, over more than 0 and at most " +
                                std::to_string(kMaxPushSeconds) + " s");
  const size_t d = static_cast<size_t>(drone);
  if (rest_[d] > 0) throw std::invalid_argument("live flight: drone " + std::to_string(drone) + " is down, it cannot be pushed");
  const int steps = steps_for(seconds, dt_);
  const double duration = steps * dt_;
  // F = m dv / T in the world, tau = J dw / T in the body (the spin's gyroscopic term aside).
  const Eigen::Vector3d force = model_.mass * velocity / duration;
  const Eigen::Vector3d torque = model_.inertia * angular_velocity / duration;
  Disturbance<float> d_push{};
  for (int i = 0; i < 3; ++i) {
    d_push.force[i] = static_cast<float>(force[i]);
    d_push.torque[i] = static_cast<float>(torque[i]);
  }
  envs_[d].set_disturbance(d_push);
  push_steps_[d] = steps;
  calm_steps_[d] = 0;
  pushed_at_[d] = static_cast<int>(steps_);
  outcomes_[d] = {PushState::pushed, distance(drone), 0};
}

void LiveFlight::restart(int drone) {
  const size_t d = static_cast<size_t>(drone);
  // Level at its place with the rotors at hover speed: a live drone starts hovering, not
  // from the training's mid-range rotors, whose sag the integral action would take seconds
  // to unwind.
  EpisodeStart start = level_start(model_, flight_, rngs_[d], reference(drone), kLevel, false);
  const float hover = static_cast<float>(hover_rpm(model_));
  for (int i = 0; i < 4; ++i) start.state.rpm()[i] = hover;
  envs_[d].reset(start);
  shifts_[d].setZero();
  rest_[d] = 0;
  push_steps_[d] = 0;
}

void LiveFlight::follow_push(int drone) {
  const size_t d = static_cast<size_t>(drone);
  PushOutcome& o = outcomes_[d];
  if (o.state != PushState::pushed) return;
  o.seconds = (steps_ - pushed_at_[d]) * dt_;
  if (rest_[d] > 0) {
    o.state = PushState::fell;
    return;
  }
  const double error = distance(drone);
  o.peak_error_m = std::max(o.peak_error_m, error);
  const float* v = state(drone).linear_velocity();
  const bool calm = push_steps_[d] == 0 && error <= kLiveRecoveredDistance &&
                    Eigen::Vector3d(v[0], v[1], v[2]).norm() <= kLiveRecoveredSpeed;
  calm_steps_[d] = calm ? calm_steps_[d] + 1 : 0;
  if (calm_steps_[d] >= steps_for(kLiveRecoveredSeconds, dt_)) o.state = PushState::recovered;
  else if (o.seconds >= kLiveUnsettledSeconds) o.state = PushState::unsettled;
}

void LiveFlight::advance(int steps) {
  const int n = drones();
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d way = setpoint_ - centre_;
    const double length = way.norm();
    // Speeding up and slowing down at kLiveSetpointAcceleration: a reference that stops dead
    // leaves every drone carrying its speed past the new place.
    const double speed = std::min({kLiveSetpointSpeed, centre_velocity_.norm() + kLiveSetpointAcceleration * dt_,
                                   std::sqrt(2 * kLiveSetpointAcceleration * length)});
    const double reach = speed * dt_;
    const Eigen::Vector3d move = length <= reach ? way : Eigen::Vector3d(way * (reach / length));
    centre_ += move;
    centre_velocity_ = move / dt_;
    const bool settled = move.squaredNorm() == 0;  // the integral action holds while the centre moves
    // Every drone acts in one forward pass; a resting one's column is computed and unused.
    for (int i = 0; i < n; ++i) {
      const size_t d = static_cast<size_t>(i);
      float* obs = observations_.col(i).data();
      envs_[d].observe(obs, nullptr, rngs_[d]);
      TrajectoryPoint ref;
      ref.position = reference(i);
      ref.velocity = centre_velocity_;
      write_tracking_input(obs, static_cast<int>(observations_.rows()), ref, clip_, integral_, shifts_[d].data(),
                           inputs_.col(i).data(), settled);
    }
    const auto actions = actor_.forward(inputs_, workspace_);
    ++steps_;
    for (int i = 0; i < n; ++i) {
      const size_t d = static_cast<size_t>(i);
      if (rest_[d] > 0) {
        if (--rest_[d] == 0) restart(i);
        continue;
      }
      float action[4];
      for (int j = 0; j < 4; ++j) action[j] = actions(j, i);
      envs_[d].step(action, flight_.reward.weights.target);
      if (push_steps_[d] > 0 && --push_steps_[d] == 0) envs_[d].set_disturbance({});
      if (lost_from(envs_[d].state(), reference(i), kLiveCrashDistance)) {
        rest_[d] = steps_for(kLiveRestSeconds, dt_);
        push_steps_[d] = 0;
        envs_[d].set_disturbance({});
      }
      follow_push(i);
    }
    record();
  }
}

void LiveFlight::record() {
  const int n = drones();
  float* out = &log_[static_cast<size_t>(log_head_) * n * kLiveLogValues];
  for (int i = 0; i < n; ++i, out += kLiveLogValues) {
    const QuadrotorState<float>& s = state(i);
    const Eigen::Vector3d r = reference(i);
    for (int j = 0; j < 3; ++j) out[j] = s.position()[j];
    for (int j = 0; j < 4; ++j) out[3 + j] = s.orientation()[j];
    for (int j = 0; j < 4; ++j) out[7 + j] = s.rpm()[j];
    for (int j = 0; j < 3; ++j) out[11 + j] = static_cast<float>(r[j]);
  }
  log_time_[static_cast<size_t>(log_head_)] = time();
  log_head_ = (log_head_ + 1) % kLiveLogSteps;
  logged_ = std::min(logged_ + 1, kLiveLogSteps);
}

double LiveFlight::sample_time(int k) const {
  return log_time_[static_cast<size_t>((log_head_ - logged_ + k + kLiveLogSteps) % kLiveLogSteps)];
}

const float* LiveFlight::sample(int drone, int k) const {
  const int slot = (log_head_ - logged_ + k + kLiveLogSteps) % kLiveLogSteps;
  return &log_[(static_cast<size_t>(slot) * drones() + static_cast<size_t>(drone)) * kLiveLogValues];
}

}  // namespace rotorlab

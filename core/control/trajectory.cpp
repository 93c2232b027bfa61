#include "core/control/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rotorlab {
namespace {

constexpr double kTwoPi = 6.283185307179586;

void check_waypoints(const std::vector<Waypoint>& w, size_t minimum, const char* kind) {
  if (w.size() < minimum)
    throw TrajectoryError(std::string(kind) + " needs at least " + std::to_string(minimum) + " waypoint" +
                          (minimum > 1 ? "s" : "") + ", got " + std::to_string(w.size()));
  for (size_t i = 0; i < w.size(); ++i) {
    if (!std::isfinite(w[i].time_s) || !w[i].position.allFinite())
      throw TrajectoryError(std::string(kind) + " waypoint " + std::to_string(i) + " is not finite");
    if (w[i].time_s < 0)
      throw TrajectoryError(std::string(kind) + " waypoint " + std::to_string(i) + " has a negative time " +
                            std::to_string(w[i].time_s));
    if (i > 0 && !(w[i].time_s > w[i - 1].time_s))
      throw TrajectoryError(std::string(kind) + " waypoint times must increase: waypoint " + std::to_string(i) +
                            " at " + std::to_string(w[i].time_s) + " s follows " + std::to_string(w[i - 1].time_s) +
                            " s");
  }
}

// Index of the segment [w[i], w[i + 1]] holding t, for t inside the waypoints' times.
size_t segment_of(const std::vector<Waypoint>& w, double t) {
  const auto after = std::upper_bound(w.begin(), w.end(), t, [](double x, const Waypoint& p) { return x < p.time_s; });
  return static_cast<size_t>(std::distance(w.begin(), after)) - 1;
}

}  // namespace

LissajousTrajectory::LissajousTrajectory(double period_s, int cycles, double scale_m, const Eigen::Vector3d& centre)
    : period_(period_s), cycles_(cycles), scale_(scale_m), centre_(centre) {
  if (!(period_s > 0) || !std::isfinite(period_s))
    throw TrajectoryError("figure-eight period must be a positive number of seconds, got " + std::to_string(period_s));
  if (cycles < 1) throw TrajectoryError("figure eight needs at least one cycle, got " + std::to_string(cycles));
  if (!std::isfinite(scale_m) || !centre.allFinite()) throw TrajectoryError("figure-eight scale and centre must be finite");
}

TrajectoryPoint LissajousTrajectory::at(double t) const {
  TrajectoryPoint p;
  if (t >= duration()) t = duration();
  const double w = kTwoPi / period_;
  // The phase modulo one period keeps long flights precise; the last point is the first.
  const double phase = w * std::fmod(t, period_);
  const double c1 = std::cos(phase), s1 = std::sin(phase), c2 = std::cos(2 * phase), s2 = std::sin(2 * phase);
  p.position = centre_ + scale_ * Eigen::Vector3d(c1, 0.5 * s2, 0);
  if (t >= duration()) return p;
  p.velocity = scale_ * Eigen::Vector3d(-w * s1, w * c2, 0);
  p.acceleration = scale_ * Eigen::Vector3d(-w * w * c1, -2 * w * w * s2, 0);
  p.jerk = scale_ * Eigen::Vector3d(w * w * w * s1, -4 * w * w * w * c2, 0);
  return p;
}

HoverTrajectory::HoverTrajectory(double duration_s, const Eigen::Vector3d& point) : duration_(duration_s), point_(point) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw TrajectoryError("hover duration must be a positive number of seconds, got " + std::to_string(duration_s));
  if (!point.allFinite()) throw TrajectoryError("hover point must be finite");
}

TrajectoryPoint HoverTrajectory::at(double) const {
  TrajectoryPoint p;
  p.position = point_;
  return p;
}

StepTrajectory::StepTrajectory(std::vector<Waypoint> steps, double hold_s) : steps_(std::move(steps)), hold_(hold_s) {
  check_waypoints(steps_, 1, "step trajectory");
  if (!(hold_s >= 0) || !std::isfinite(hold_s))
    throw TrajectoryError("step trajectory hold time must be non-negative, got " + std::to_string(hold_s));
}

TrajectoryPoint StepTrajectory::at(double t) const {
  TrajectoryPoint p;
  p.position = t <= steps_.front().time_s ? steps_.front().position : steps_[segment_of(steps_, t)].position;
  return p;
}

WaypointTrajectory::WaypointTrajectory(std::vector<Waypoint> waypoints) : waypoints_(std::move(waypoints)) {
  check_waypoints(waypoints_, 2, "waypoint trajectory");
  const size_t n = waypoints_.size();
  velocities_.assign(n, Eigen::Vector3d::Zero());
  for (size_t i = 1; i + 1 < n; ++i)
    velocities_[i] = (waypoints_[i + 1].position - waypoints_[i - 1].position) /
                     (waypoints_[i + 1].time_s - waypoints_[i - 1].time_s);
}

TrajectoryPoint WaypointTrajectory::at(double t) const {
  TrajectoryPoint p;
  if (t <= waypoints_.front().time_s) {
    p.position = waypoints_.front().position;
    return p;
  }
  if (t >= waypoints_.back().time_s) {
    p.position = waypoints_.back().position;
    return p;
  }
  const size_t i = segment_of(waypoints_, t);
  const double h = waypoints_[i + 1].time_s - waypoints_[i].time_s, s = (t - waypoints_[i].time_s) / h;
  const Eigen::Vector3d &p0 = waypoints_[i].position, &p1 = waypoints_[i + 1].position;
  const Eigen::Vector3d m0 = velocities_[i] * h, m1 = velocities_[i + 1] * h;  // tangents per unit s
  // Cubic Hermite basis and its derivatives in s; d/dt = (1/h) d/ds.
  const double s2 = s * s, s3 = s2 * s;
  p.position = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  p.velocity = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  p.acceleration = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  p.jerk = (12 * p0 + 6 * m0 - 12 * p1 + 6 * m1) / (h * h * h);
  return p;
}

}  // namespace rotorlab

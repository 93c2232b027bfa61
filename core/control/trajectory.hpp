#pragma once
// Reference trajectories for tracking (reference §5): each gives, at time t, the position
// the drone should be at and its first three derivatives (velocity for the learned
// policy's offset, acceleration and jerk as the classical controllers' feedforward).
// World frame, z up, relative to the point the policy was trained to hold (the origin).
#include <Eigen/Core>
#include <stdexcept>
#include <vector>

namespace rotorlab {

// A trajectory that cannot be flown (non-positive period, unordered waypoint times, ...).
struct TrajectoryError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct TrajectoryPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();          // m/s^3
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  // Reference at time t >= 0 s; after duration() it holds the last point at rest.
  virtual TrajectoryPoint at(double t) const = 0;
  // How long the trajectory is flown, s.
  virtual double duration() const = 0;
};

// The paper's figure eight p(t) = s (cos(2 pi t / T), sin(4 pi t / T) / 2, 0) + centre,
// flown for `cycles` periods T.
class LissajousTrajectory : public Trajectory {
 public:
  LissajousTrajectory(double period_s, int cycles = 4, double scale_m = 1.0,
                      const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());
  TrajectoryPoint at(double t) const override;
  double duration() const override { return period_ * cycles_; }
  double period() const { return period_; }

 private:
  double period_;
  int cycles_;
  double scale_;
  Eigen::Vector3d centre_;
};

// Holding one point.
class HoverTrajectory : public Trajectory {
 public:
  HoverTrajectory(double duration_s, const Eigen::Vector3d& point = Eigen::Vector3d::Zero());
  TrajectoryPoint at(double t) const override;
  double duration() const override { return duration_; }

 private:
  double duration_;
  Eigen::Vector3d point_;
};

// A time-stamped point of a user's list: the trajectory passes `position` at `time_s`.
struct Waypoint {
  double time_s;
  Eigen::Vector3d position;
};

// Step setpoints: the reference jumps to each waypoint's position at its time and holds
// it (zero velocity); the last one is held for `hold_s` after its time.
class StepTrajectory : public Trajectory {
 public:
  StepTrajectory(std::vector<Waypoint> steps, double hold_s);
  TrajectoryPoint at(double t) const override;
  double duration() const override { return steps_.back().time_s + hold_; }

 private:
  std::vector<Waypoint> steps_;
  double hold_;
};

// A smooth path through waypoints: cubic Hermite segments whose velocity at each inner
// waypoint is the centred difference of its neighbours (Catmull-Rom with the given
// times), at rest at the first and last. Continuous position and velocity.
class WaypointTrajectory : public Trajectory {
 public:
  explicit WaypointTrajectory(std::vector<Waypoint> waypoints);
  TrajectoryPoint at(double t) const override;
  double duration() const override { return waypoints_.back().time_s; }

 private:
  std::vector<Waypoint> waypoints_;
  std::vector<Eigen::Vector3d> velocities_;
};

}  // namespace rotorlab

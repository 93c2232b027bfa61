// Trajectories: the analytic derivatives agree with central finite differences of the
// positions, the figure eight is the paper's curve, waypoint paths pass their points
// with continuous velocity, and impossible trajectories are refused by name.
#include <gtest/gtest.h>

#include "core/control/trajectory.hpp"
#include "core/control/waypoint_file.hpp"

using namespace rotorlab;

namespace {

// Checks velocity, acceleration and jerk at t against differences of the level below.
void expect_derivatives_match(const Trajectory& trajectory, double t, double tolerance) {
  const double h = 1e-5;
  const TrajectoryPoint a = trajectory.at(t - h), b = trajectory.at(t + h), p = trajectory.at(t);
  EXPECT_LT(((b.position - a.position) / (2 * h) - p.velocity).norm(), tolerance) << "velocity at t = " << t;
  EXPECT_LT(((b.velocity - a.velocity) / (2 * h) - p.acceleration).norm(), tolerance) << "acceleration at t = " << t;
  EXPECT_LT(((b.acceleration - a.acceleration) / (2 * h) - p.jerk).norm(), tolerance) << "jerk at t = " << t;
}

}  // namespace

TEST(Trajectory, LissajousDerivativesMatchFiniteDifferences) {
  for (double period : {15.0, 5.5, 3.5}) {
    const LissajousTrajectory eight(period);
    for (double t = 0.013; t < eight.duration(); t += 0.37) expect_derivatives_match(eight, t, 1e-5);
  }
}

TEST(Trajectory, LissajousIsThePapersFigureEight) {
  const double T = 5.5;
  const LissajousTrajectory eight(T);
  EXPECT_DOUBLE_EQ(eight.duration(), 4 * T);  // four cycles
  for (double t : {0.0, 0.7, 2.2, 4.9}) {
    const Eigen::Vector3d p = eight.at(t).position;
    EXPECT_NEAR(p.x(), std::cos(2 * M_PI * t / T), 1e-12);
    EXPECT_NEAR(p.y(), std::sin(4 * M_PI * t / T) / 2, 1e-12);
    EXPECT_EQ(p.z(), 0);
    EXPECT_LT((eight.at(t + 2 * T).position - p).norm(), 1e-9);  // periodic
  }
  // Peak speed of the fast figure: about 2.6 m/s at T = 3.5 s (the paper quotes up to 3).
  double peak = 0;
  const LissajousTrajectory fast(3.5);
  for (double t = 0; t < 3.5; t += 0.001) peak = std::max(peak, fast.at(t).velocity.norm());
  EXPECT_NEAR(peak, 2 * M_PI / 3.5 * std::sqrt(2.0), 0.01);
  // After the last cycle the reference rests at the first point.
  EXPECT_LT((eight.at(eight.duration() + 1).position - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
  EXPECT_EQ(eight.at(eight.duration() + 1).velocity.norm(), 0);
}

TEST(Trajectory, WaypointsPassTheirPointsWithContinuousVelocity) {
  const std::vector<Waypoint> points = {{0.5, {0, 0, 0}}, {2, {0.5, 0.2, 0.1}}, {3, {0.3, -0.4, 0}}, {5, {0, 0, 0.2}}};
  const WaypointTrajectory path(points);
  EXPECT_DOUBLE_EQ(path.duration(), 5);
  for (const Waypoint& w : points) EXPECT_LT((path.at(w.time_s).position - w.position).norm(), 1e-12);
  for (double t : {0.6, 1.1, 1.9, 2.4, 2.9, 3.3, 4.6}) expect_derivatives_match(path, t, 1e-4);
  // Velocity continuous across the inner waypoints, and equal to the centred difference.
  for (int i = 1; i <= 2; ++i) {
    const double t = points[i].time_s;
    EXPECT_LT((path.at(t - 1e-9).velocity - path.at(t + 1e-9).velocity).norm(), 1e-6);
    const Eigen::Vector3d expected =
        (points[i + 1].position - points[i - 1].position) / (points[i + 1].time_s - points[i - 1].time_s);
    EXPECT_LT((path.at(t + 1e-9).velocity - expected).norm(), 1e-6);
  }
  EXPECT_EQ(path.at(0.5).velocity.norm(), 0);  // at rest at both ends
  EXPECT_LT(path.at(5 - 1e-9).velocity.norm(), 1e-6);
  EXPECT_LT((path.at(0).position - points[0].position).norm(), 1e-12);  // before the first: held
}

TEST(Trajectory, StepsHoldEachSetpoint) {
  const StepTrajectory steps({{0, {0, 0, 0}}, {2, {0.5, 0, 0}}, {4, {0, 0.3, 0}}}, 3);
  EXPECT_DOUBLE_EQ(steps.duration(), 7);
  EXPECT_EQ(steps.at(1.99).position, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(steps.at(2.0).position, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(steps.at(6.5).position, Eigen::Vector3d(0, 0.3, 0));
  EXPECT_EQ(steps.at(3).velocity.norm(), 0);
  const HoverTrajectory hover(4, {0.1, 0, 0});
  EXPECT_EQ(hover.at(2).position, Eigen::Vector3d(0.1, 0, 0));
}

TEST(Trajectory, RefusesTrajectoriesThatCannotBeFlown) {
  const auto message = [](auto make) {
    try {
      make();
    } catch (const TrajectoryError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  {
    EXPECT_NE(message([] { LissajousTrajectory(0); }).find("period"), std::string::npos);
    EXPECT_NE(message([] { LissajousTrajectory(-2); }).find("period"), std::string::npos);
    EXPECT_NE(message([] { LissajousTrajectory(5, 0); }).find("cycle"), std::string::npos);
    EXPECT_NE(message([] { WaypointTrajectory({{0, {0, 0, 0}}}); }).find("at least 2"), std::string::npos);
    EXPECT_NE(message([] { WaypointTrajectory({{0, {0, 0, 0}}, {1, {1, 0, 0}}, {1, {0, 0, 0}}}); }).find("increase"),
              std::string::npos);
    EXPECT_NE(message([] { StepTrajectory({{-1, {0, 0, 0}}}, 1); }).find("negative"), std::string::npos);
    EXPECT_NE(message([] { HoverTrajectory(0); }).find("duration"), std::string::npos);
  }
}

TEST(WaypointFile, ParsesLinesAndNamesBadOnes) {
  const auto w = parse_waypoints("# t x y z\n0 0 0 0\n\n1.5, 0.5, -0.25, 0.1\n", "list");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[1].time_s, 1.5);
  EXPECT_EQ(w[1].position, Eigen::Vector3d(0.5, -0.25, 0.1));
  const auto message = [](const std::string& text) {
    try {
      parse_waypoints(text, "list");
    } catch (const TrajectoryError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("0 0 0 0\n1 2 3\n").find("list line 2"), std::string::npos);
  EXPECT_NE(message("0 0 0 0 9\n").find("extra \"9\""), std::string::npos);
  EXPECT_NE(message("0 a 0 0\n").find("line 1"), std::string::npos);
  EXPECT_NE(message("0 nan 0 0\n").find("four numbers"), std::string::npos);  // streams read no NaN or inf
  EXPECT_THROW(load_waypoint_file("/nonexistent/waypoints.txt"), TrajectoryError);
}

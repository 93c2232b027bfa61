// Each classical baseline flies the Crazyflie model with the training's noise and rotor
// delay: it tracks the slow figure eight (T = 15 s) within 5 cm RMSE, holds a hover
// within 2 cm, and recovers from a 60 degree roll: no crash, within 5 cm after 8 s.
#include <gtest/gtest.h>

#include "core/control/classical_controllers.hpp"
#include "core/control/tracking.hpp"

using namespace rotorlab;

class ClassicalController : public testing::TestWithParam<const char*> {};

TEST_P(ClassicalController, TracksTheSlowFigureEight) {
  const QuadrotorModel model = crazyflie_model();
  const auto controller = make_classical_controller(GetParam(), model);
  const TrackingResult r = track(model, MdpConfig{}, LissajousTrajectory(15, 2), *controller, TrackingConditions{});
  ASSERT_FALSE(r.crashed) << "at t = " << r.crash_time_s;
  EXPECT_LT(r.rmse_m, 0.05);
  // The flight starts at the trajectory's first point.
  EXPECT_LT((r.samples.front().position - Eigen::Vector3f(1, 0, 0)).norm(), 0.01f);
}

TEST_P(ClassicalController, HoversAndRecoversFromATiltedStart) {
  const QuadrotorModel model = crazyflie_model();
  const auto controller = make_classical_controller(GetParam(), model);
  TrackingConditions level;
  const TrackingResult hover = track(model, MdpConfig{}, HoverTrajectory(5), *controller, level);
  ASSERT_FALSE(hover.crashed);
  EXPECT_LT(hover.rmse_m, 0.02);

  TrackingConditions tilted;
  tilted.settle_s = 0;
  tilted.initial_orientation = {std::cos(M_PI / 6), std::sin(M_PI / 6), 0, 0};  // 60 deg roll
  const TrackingResult recovery = track(model, MdpConfig{}, HoverTrajectory(8), *controller, tilted);
  ASSERT_FALSE(recovery.crashed) << "at t = " << recovery.crash_time_s;
  EXPECT_LT((recovery.samples.back().position - recovery.samples.back().reference).norm(), 0.05f);
}

INSTANTIATE_TEST_SUITE_P(All, ClassicalController, testing::ValuesIn(kClassicalControllers),
                         [](const testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

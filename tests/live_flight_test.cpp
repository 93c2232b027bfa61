// The live flight (the page's "fly it yourself") from first principles: what each drone is
// fed is the tracker's clipped offset to its own reference; a known controller holds and
// reaches the setpoint; a push adds the velocity it says (F dt / m); a batch of N drones
// flies as N single flights; a falling drone is reported fallen and starts again.
#include <gtest/gtest.h>

#include <cmath>

#include "core/control/live_flight.hpp"
#include "core/sim/model_presets.hpp"

using namespace rotorlab;

namespace {

QuadrotorModel crazyflie() { return model_preset("crazyflie"); }

// A linear network that reads chosen inputs: every rotor gets bias + the weights below.
nn::Mlp<float> linear(int inputs, float bias) {
  nn::Mlp<float> net({inputs, 4}, nn::Activation::identity, nn::Activation::identity);
  net.layer(0).weight.setZero();
  net.layer(0).bias.setConstant(bias);
  return net;
}

// A known controller for height alone: the hover action plus a PD law on the z offset and
// the z velocity offset it is shown, the same on all four rotors (no torque: equal rotors
// cancel in roll, pitch and yaw), so a level drone moves only along z, as z'' = 9 (-e) +
// 6 (-e'), critically damped at 3 rad/s.
nn::Mlp<float> height_controller(const QuadrotorModel& model, int inputs) {
  const double hover = hover_rpm(model);
  // Thrust per unit of action, all rotors: d(4 f)/dw * dw/da.
  const double per_action = 4 * (model.thrust_curve[1] + 2 * model.thrust_curve[2] * hover) * (model.rpm_max - model.rpm_min) / 2;
  nn::Mlp<float> net = linear(inputs, static_cast<float>(hover_action(model)));
  for (int r = 0; r < 4; ++r) {
    net.layer(0).weight(r, 2) = static_cast<float>(-9.0 * model.mass / per_action);
    net.layer(0).weight(r, 14) = static_cast<float>(-6.0 * model.mass / per_action);
  }
  return net;
}

Eigen::Vector3d position(const LiveFlight& f, int d) {
  const float* p = f.state(d).position();
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d velocity(const LiveFlight& f, int d) {
  const float* v = f.state(d).linear_velocity();
  return {v[0], v[1], v[2]};
}

}  // namespace

TEST(LiveFlight, FeedsEachDroneTheClippedOffsetToItsOwnPlace) {
  const QuadrotorModel model = crazyflie();
  MdpConfig mdp;
  mdp.observation_noise = false;
  mdp.position_integral_gain = 0;  // the offset alone, no shift added
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  LiveFlight f(model, mdp, net, 4, 0.2, 1);
  // Four drones in a 2 x 2 square, 0.2 m apart, around the setpoint.
  EXPECT_TRUE(f.reference(0).isApprox(Eigen::Vector3d(-0.1, -0.1, 0)));
  EXPECT_TRUE(f.reference(3).isApprox(Eigen::Vector3d(0.1, 0.1, 0)));
  f.set_setpoint({2.0, 0.0, -0.1});
  f.advance(1);
  // The centre moved one step's worth toward the setpoint (from rest: the acceleration for
  // 10 ms, then that speed for 10 ms), and each drone was shown its position minus its
  // reference, clipped per axis to the training box.
  const Eigen::Vector3d way = Eigen::Vector3d(2.0, 0.0, -0.1).normalized();
  EXPECT_TRUE(f.centre().isApprox(way * kLiveSetpointAcceleration * model.dt * model.dt, 1e-9));
  for (int d = 0; d < 4; ++d) {
    const float* fed = f.last_input(d);
    // The observation was of the state before this step; the reference is this step's.
    // Each drone still sits at its place (centre 0 plus its offset): it is shown minus the centre.
    EXPECT_NEAR(fed[0], -f.centre().x(), 1e-6) << d;
    EXPECT_NEAR(fed[2], -f.centre().z(), 1e-6) << d;
    // The velocity offset: at rest, minus the centre's velocity.
    EXPECT_NEAR(fed[12], -f.centre_velocity().x(), 1e-5) << d;
  }
  // Farther than the training box the position offset is the clip: the centre is 0.8 m
  // on its way to x = -3 while the height controller leaves x alone.
  f.set_setpoint({-3.0, 0, 0});
  // (Half a second to reach full speed, then 0.8 m more.)
  f.advance(static_cast<int>(std::lround((kLiveSetpointSpeed / kLiveSetpointAcceleration + 0.8 / kLiveSetpointSpeed) / model.dt)));
  ASSERT_FALSE(f.lost(0));
  EXPECT_GT(f.state(0).position()[0] - f.reference(0).x(), 0.7);
  EXPECT_FLOAT_EQ(f.last_input(0)[0], 0.6f);
}

// The integral action holds its shift while the centre moves (the drones' lag on the way
// would wind it up and overshoot the new place) and integrates the offset again once the
// centre has arrived. The height controller leaves x alone, so the x offset stays.
TEST(LiveFlight, HoldsTheIntegralWhileTheCentreMovesAndIntegratesOnceItArrives) {
  const QuadrotorModel model = crazyflie();
  MdpConfig mdp;
  mdp.observation_noise = false;
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  LiveFlight f(model, mdp, net, 1, 0, 1);
  f.advance(50);
  // The shift fed in x: the input less the offset the drone was shown (its position before
  // the step, its reference after the centre's move).
  const auto step_and_shift = [&] {
    const double x = position(f, 0).x();
    f.advance(1);
    return f.last_input(0)[0] - static_cast<float>(x - f.reference(0).x());
  };
  f.set_setpoint({0.3, 0, 0});  // 1.1 s: 0.5 s speeding up, 0.1 s at 0.5 m/s, 0.5 s slowing down
  const float held = step_and_shift();
  for (int k = 0; k < 80; ++k) ASSERT_NEAR(step_and_shift(), held, 1e-6) << "step " << k;
  f.advance(60);  // arrived
  ASSERT_TRUE(f.centre().isApprox(Eigen::Vector3d(0.3, 0, 0)));
  const float before = step_and_shift();
  // k_i dt times the offset (-0.3 m) per step.
  EXPECT_NEAR(step_and_shift() - before, -0.3 * mdp.position_integral_gain * model.dt, 2e-5);
}

TEST(LiveFlight, AKnownControllerHoldsTheSetpointAndReachesOneMovedHalfAMetre) {
  const QuadrotorModel model = crazyflie();
  MdpConfig mdp;  // noise and rotor delay as trained
  // Without integral action: the PD law alone, whose settling is known (e^-3t); the shift's
  // own slow loop (0.25/s) is the policy's, checked in the first test.
  mdp.position_integral_gain = 0;
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  LiveFlight f(model, mdp, net, 1, 0, 3);
  // It starts hovering (rotors at hover speed); its action history still holds the
  // training's mid-range start, so it settles first.
  f.advance(200);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    f.advance(1);
    worst = std::max(worst, f.distance(0));
  }
  EXPECT_LT(worst, 0.005);  // hovering at the setpoint stays there
  f.set_setpoint({0, 0, 0.5});
  f.advance(500);
  EXPECT_LT(f.distance(0), 0.01);
  EXPECT_NEAR(position(f, 0).z(), 0.5, 0.01);
  EXPECT_FALSE(f.lost(0));
}

TEST(LiveFlight, APushAddsTheVelocityItSays) {
  const QuadrotorModel model = crazyflie();
  const MdpConfig mdp;
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  LiveFlight pushed(model, mdp, net, 1, 0, 5), calm(model, mdp, net, 1, 0, 5);
  pushed.advance(20);
  calm.advance(20);
  // One step's gust: F = m dv / dt for dt, so v gains dv = F dt / m (no drag in the model);
  // a spin: w gains J^-1 tau dt = dw, less the gyroscopic term, nothing at rest.
  const Eigen::Vector3d dv(0.4, -0.3, 0.2), dw(0, 0, 0);
  pushed.push(0, dv, dw, model.dt);
  pushed.advance(1);
  calm.advance(1);
  EXPECT_TRUE((velocity(pushed, 0) - velocity(calm, 0)).isApprox(dv, 1e-4)) << (velocity(pushed, 0) - velocity(calm, 0)).transpose();
  EXPECT_EQ(pushed.push_outcome(0).state, PushState::pushed);

  LiveFlight spun(model, mdp, net, 1, 0, 5), still(model, mdp, net, 1, 0, 5);
  spun.advance(20);
  still.advance(20);
  spun.push(0, Eigen::Vector3d::Zero(), Eigen::Vector3d(2.0, 0, 0), model.dt);
  spun.advance(1);
  still.advance(1);
  EXPECT_NEAR(spun.state(0).angular_velocity()[0] - still.state(0).angular_velocity()[0], 2.0, 1e-3);
}

TEST(LiveFlight, ADroneThatRecoversIsSaidToAndOneThatFallsToo) {
  const QuadrotorModel model = crazyflie();
  const MdpConfig mdp;
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  LiveFlight f(model, mdp, net, 1, 0, 7);
  f.advance(100);
  f.push(0, {0, 0, 1.0}, {0, 0, 0}, 0.1);  // up: the height controller brings it back
  f.advance(500);
  const PushOutcome& up = f.push_outcome(0);
  EXPECT_EQ(up.state, PushState::recovered);
  EXPECT_GT(up.peak_error_m, 0.05);
  EXPECT_LT(up.peak_error_m, 0.5);
  EXPECT_GT(up.seconds, 0.5);

  // Rotors at their slowest: it falls, is lost a metre down, lies a second, starts again.
  const nn::Mlp<float> off = linear(mdp.actor_observation_dim(), -1.0f);
  LiveFlight g(model, mdp, off, 2, 0.3, 7);
  g.push(1, {1.0, 0, 0}, {0, 0, 0}, 0.05);
  int lost_at = -1;
  for (int k = 1; k <= 100 && lost_at < 0; ++k) {
    g.advance(1);
    if (g.lost(1)) lost_at = k;
  }
  ASSERT_GT(lost_at, 0);
  EXPECT_EQ(g.push_outcome(1).state, PushState::fell);
  EXPECT_GE(g.push_outcome(1).peak_error_m, 0.9);
  g.advance(static_cast<int>(std::lround(kLiveRestSeconds / model.dt)));
  EXPECT_FALSE(g.lost(1));
  EXPECT_LT((position(g, 1) - g.reference(1)).norm(), 0.01);  // back at its place
  EXPECT_EQ(g.push_outcome(1).state, PushState::fell);       // the outcome stays to be read
}

TEST(LiveFlight, ABatchOfDronesFliesAsSingleFlights) {
  const QuadrotorModel model = crazyflie();
  const MdpConfig mdp;
  nn::Mlp<float> net({mdp.actor_observation_dim(), 16, 4}, nn::Activation::tanh, nn::Activation::tanh);
  Rng rng(11);
  auto uniform = [&] { return rng.uniform(); };
  net.init(uniform);
  // Small weights: a random network that flies a while before it loses the drones.
  net.for_each_parameter([](auto values, nn::ParameterKind) { values *= 0.1f; });
  const int n = 5;
  LiveFlight batch(model, mdp, net, n, 0, 20);
  batch.set_setpoint({0.1, -0.2, 0.05});
  batch.advance(60);
  for (int d = 0; d < n; ++d) {
    LiveFlight single(model, mdp, net, 1, 0, batch.seed(d));
    single.set_setpoint({0.1, -0.2, 0.05});
    single.advance(60);
    for (int k = 0; k < 17; ++k) EXPECT_NEAR(batch.state(d).values[k], single.state(0).values[k], 1e-3f * (k >= 13 ? 100 : 1)) << d << " " << k;
  }
}

TEST(LiveFlight, KeepsTheLastStepsForTheLog) {
  const QuadrotorModel model = crazyflie();
  const MdpConfig mdp;
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  LiveFlight f(model, mdp, net, 2, 0.2, 1);
  EXPECT_EQ(f.samples(), 1);  // the start
  f.advance(kLiveLogSteps + 50);
  EXPECT_EQ(f.samples(), kLiveLogSteps);
  EXPECT_NEAR(f.sample_time(f.samples() - 1), f.time(), 1e-9);
  EXPECT_NEAR(f.sample_time(0), f.time() - (kLiveLogSteps - 1) * model.dt, 1e-9);
  const float* last = f.sample(1, f.samples() - 1);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(last[i], f.state(1).position()[i]);
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(last[11 + i], static_cast<float>(f.reference(1)[i]));
}

TEST(LiveFlight, RefusesWhatItCannotFlyInWords) {
  const QuadrotorModel model = crazyflie();
  const MdpConfig mdp;
  const nn::Mlp<float> net = height_controller(model, mdp.actor_observation_dim());
  EXPECT_THROW(LiveFlight(model, mdp, net, 0, 0, 1), std::invalid_argument);
  EXPECT_THROW(LiveFlight(model, mdp, net, kMaxLiveDrones + 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(LiveFlight(model, mdp, net, 2, -0.1, 1), std::invalid_argument);
  LiveFlight f(model, mdp, net, 2, 0.1, 1);
  EXPECT_THROW(f.set_setpoint({NAN, 0, 0}), std::invalid_argument);
  EXPECT_THROW(f.set_setpoint({0, 0, 6}), std::invalid_argument);
  EXPECT_THROW(f.push(2, {1, 0, 0}, {0, 0, 0}, 0.1), std::invalid_argument);
  EXPECT_THROW(f.push(0, {10, 0, 0}, {0, 0, 0}, 0.1), std::invalid_argument);
  EXPECT_THROW(f.push(0, {1, 0, 0}, {0, 0, 0}, 0), std::invalid_argument);
  try {
    f.push(-1, {1, 0, 0}, {0, 0, 0}, 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "live flight: there is no drone -1 (0 to 1)");
  }
}

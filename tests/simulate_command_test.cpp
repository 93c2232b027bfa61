// `rotorlab simulate` end to end: against an independent implementation of the
// reference equations (Eigen quaternions and matrices, double precision, written
// without the simulator's kernel), and its handling of bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <unistd.h>

#include "core/sim/quadrotor_model.hpp"

using nlohmann::json;

namespace {

struct RunResult {
  int exit_code;
  std::string output;
};

RunResult run(const std::string& args, const std::string& input) {
  // ctest runs test cases in parallel processes: each input file gets a unique name.
  std::string in_path = testing::TempDir() + "/simulate_in_XXXXXX";
  const int fd = mkstemp(in_path.data());
  ::close(fd);
  std::ofstream(in_path) << input;
  const std::string cmd = std::string(ROTORLAB_BINARY_DIR) + "/rotorlab " + args + " < " + in_path + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  std::remove(in_path.c_str());
  return {WEXITSTATUS(status), out};
}

// Reference §1 written out directly with Eigen types.
struct Reference {
  Eigen::Vector3d p, v, w;
  Eigen::Quaterniond q;
  Eigen::Vector4d rpm;
};

Reference derivative(const rotorlab::QuadrotorModel& m, const Reference& s, const Eigen::Vector4d& sp) {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const double f = m.thrust(s.rpm[i]);
    const auto& r = m.rotors[i];
    force += f * r.thrust_direction;
    torque += r.position.cross(f * r.thrust_direction) + m.torque_constant * f * r.torque_direction;
  }
  Reference d;
  d.p = s.v;
  d.v = s.q.toRotationMatrix() * force / m.mass + m.gravity;
  d.w = m.inertia.inverse() * (torque - s.w.cross(m.inertia * s.w));
  const Eigen::Quaterniond qdot = s.q * Eigen::Quaterniond(0, s.w.x(), s.w.y(), s.w.z());
  d.q.coeffs() = 0.5 * qdot.coeffs();
  d.rpm = (sp - s.rpm) / m.motor_time_constant;
  return d;
}

Reference axpy(const Reference& s, double h, const Reference& d) {
  Reference o;
  o.p = s.p + h * d.p;
  o.v = s.v + h * d.v;
  o.w = s.w + h * d.w;
  o.q.coeffs() = s.q.coeffs() + h * d.q.coeffs();
  o.rpm = s.rpm + h * d.rpm;
  return o;
}

void reference_step(const rotorlab::QuadrotorModel& m, Reference& s, const std::array<double, 4>& a) {
  Eigen::Vector4d sp;
  for (int i = 0; i < 4; ++i) sp[i] = (std::clamp(a[i], -1.0, 1.0) + 1) / 2 * m.rpm_max;
  const double h = m.dt;
  const Reference k1 = derivative(m, s, sp), k2 = derivative(m, axpy(s, h / 2, k1), sp),
                  k3 = derivative(m, axpy(s, h / 2, k2), sp), k4 = derivative(m, axpy(s, h, k3), sp);
  Reference sum = axpy(axpy(axpy(k1, 2, k2), 2, k3), 1, k4);
  s = axpy(s, h / 6, sum);
  s.q.normalize();
  s.rpm = s.rpm.cwiseMax(m.rpm_min).cwiseMin(m.rpm_max);
}

}  // namespace

TEST(SimulateCommand, AgreesWithIndependentImplementation) {
  const auto model = rotorlab::crazyflie_model();
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> u(-1, 1);
  std::string input;
  std::vector<std::pair<Reference, std::vector<std::array<double, 4>>>> cases;
  for (int c = 0; c < 12; ++c) {
    Reference s;
    s.p = Eigen::Vector3d(u(gen), u(gen), u(gen)) * 0.3;
    s.q = Eigen::Quaterniond(Eigen::AngleAxisd(1.4 * std::abs(u(gen)), Eigen::Vector3d(u(gen), u(gen), u(gen)).normalized()));
    s.v = Eigen::Vector3d(u(gen), u(gen), u(gen));
    s.w = Eigen::Vector3d(u(gen), u(gen), u(gen)) * 4;  // spinning
    for (int i = 0; i < 4; ++i) s.rpm[i] = (u(gen) + 1) / 2 * 21702;
    std::vector<std::array<double, 4>> actions(100);
    for (auto& a : actions)
      for (auto& x : a) x = 0.334 + 0.15 * u(gen);
    json state = {{"position", {s.p.x(), s.p.y(), s.p.z()}},
                  {"orientation", {s.q.w(), s.q.x(), s.q.y(), s.q.z()}},
                  {"linear_velocity", {s.v.x(), s.v.y(), s.v.z()}},
                  {"angular_velocity", {s.w.x(), s.w.y(), s.w.z()}},
                  {"rpm", {s.rpm[0], s.rpm[1], s.rpm[2], s.rpm[3]}}};
    input += json{{"state", state}, {"actions", actions}}.dump() + "\n";
    cases.emplace_back(s, actions);
  }
  const RunResult r = run("simulate", input);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  std::string line;
  double worst = 0;
  for (auto& [s, actions] : cases) {
    ASSERT_TRUE(std::getline(lines, line));
    const json out = json::parse(line);
    ASSERT_EQ(out["states"].size(), actions.size());
    for (size_t t = 0; t < actions.size(); ++t) {
      reference_step(model, s, actions[t]);
      const auto& st = out["states"][t];
      ASSERT_EQ(st.size(), 17u);
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(st[k].get<double>() - s.p[k]));
    }
  }
  EXPECT_LT(worst, 1e-3) << "largest position difference over 100 steps";
  std::printf("largest position difference after up to 100 steps: %.3g m\n", worst);
}

TEST(SimulateCommand, NamesLineAndFieldOfBadInput) {
  const std::string good =
      R"({"state":{"position":[0,0,0],"orientation":[1,0,0,0],"linear_velocity":[0,0,0],"angular_velocity":[0,0,0],"rpm":[0,0,0,0]},"actions":[[0,0,0,0]]})";
  RunResult r = run("simulate", good + "\n{not json\n");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("line 2: malformed JSON"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("{\"states\":[["), std::string::npos) << "line 1 still answered";

  std::string bad = good;
  bad.replace(bad.find("\"rpm\":[0,0,0,0]"), 15, "\"rpm\":[0,0,0]");
  r = run("simulate", bad + "\n");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("line 1: field state.rpm must be an array of 4 numbers"), std::string::npos) << r.output;

  bad = good;
  bad.replace(bad.find("\"actions\":[[0,0,0,0]]"), 21, "\"actions\":[[0,0,0,0],[0,\"x\",0,0]]");
  r = run("simulate", bad + "\n");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("line 1: field actions[1][1] must be a number, got \"x\""), std::string::npos) << r.output;

  bad = good;
  bad.replace(bad.find("\"actions\":[[0,0,0,0]]"), 21, "\"actions\":[[0,1e999,0,0]]");
  r = run("simulate", bad + "\n");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("line 1: malformed JSON"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1e999"), std::string::npos) << r.output;

  bad = good;
  bad.replace(bad.find("[1,0,0,0]"), 9, "[2,0,0,0]");
  r = run("simulate", bad + "\n");
  EXPECT_NE(r.output.find("unit quaternion"), std::string::npos) << r.output;

  r = run("simulate --model /nonexistent.json", good + "\n");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("model \"/nonexistent.json\" is neither a preset (crazyflie, crazyflie_brushless) nor a model JSON file"),
            std::string::npos)
      << r.output;
}

TEST(SimulateCommand, OtherAirframeFromModelFile) {
  auto m = rotorlab::crazyflie_model();
  const std::string path = testing::TempDir() + "/heavy_" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << R"({"name":"heavy","mass":0.054,"inertia":[[3.85e-6,0,0],[0,3.85e-6,0],[0,0,5.9675e-6]],"gravity":[0,0,-9.81],"rotors":[{"position":[0.028,-0.028,0],"thrust_direction":[0,0,1],"torque_direction":[0,0,-1]},{"position":[-0.028,-0.028,0],"thrust_direction":[0,0,1],"torque_direction":[0,0,1]},{"position":[-0.028,0.028,0],"thrust_direction":[0,0,1],"torque_direction":[0,0,-1]},{"position":[0.028,0.028,0],"thrust_direction":[0,0,1],"torque_direction":[0,0,1]}],"thrust_curve":[0,0,3.16e-10],"torque_constant":0.005964552,"rpm_range":[0,21702],"motor_time_constant":0.15,"dt":0.01})";
  // At the Crazyflie's hover speed, twice the mass sinks.
  const double hover = rotorlab::hover_rpm(m);
  const std::string line = R"({"state":{"position":[0,0,0],"orientation":[1,0,0,0],"linear_velocity":[0,0,0],"angular_velocity":[0,0,0],"rpm":[)" +
                           std::to_string(hover) + "," + std::to_string(hover) + "," + std::to_string(hover) + "," +
                           std::to_string(hover) + R"(]},"actions":[)" + [&] {
                             const double a = m.action_for_rpm(hover);
                             std::string s;
                             for (int t = 0; t < 50; ++t) s += (t ? "," : "") + json({a, a, a, a}).dump();
                             return s;
                           }() + "]}\n";
  const RunResult light = run("simulate", line), heavy = run("simulate --model " + path, line);
  ASSERT_EQ(heavy.exit_code, 0) << heavy.output;
  const double z_light = json::parse(light.output)["states"][49][2], z_heavy = json::parse(heavy.output)["states"][49][2];
  EXPECT_NEAR(z_light, 0, 1e-4);
  EXPECT_NEAR(z_heavy, -9.81 / 2 * 0.5 * 0.5 / 2, 2e-3);  // a = g/2 downwards for 0.5 s
}

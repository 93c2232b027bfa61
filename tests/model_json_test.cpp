// Model parameters as data: JSON round trip and strict validation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "core/sim/quadrotor_model_json.hpp"

using namespace rotorlab;
using nlohmann::json;

namespace {

std::string error_of(const json& j) {
  try {
    model_from_json(j);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

json crazyflie_json() { return model_to_json(crazyflie_model()); }

}  // namespace

TEST(ModelJson, CrazyflieHasReferenceNumbers) {
  const QuadrotorModel m = crazyflie_model();
  EXPECT_DOUBLE_EQ(m.mass, 0.027);
  EXPECT_DOUBLE_EQ(m.inertia(2, 2), 5.9675e-6);
  EXPECT_DOUBLE_EQ(m.thrust_curve[2], 3.16e-10);
  EXPECT_DOUBLE_EQ(m.rpm_max, 21702);
  EXPECT_DOUBLE_EQ(m.rotors[2].position.y(), 0.028);
  EXPECT_DOUBLE_EQ(m.rotors[1].torque_direction.z(), 1);
  // Thrust to weight ~2.25 (reference).
  EXPECT_NEAR(4 * m.thrust(m.rpm_max) / (m.mass * 9.81), 2.25, 0.02);
}

TEST(ModelJson, RoundTripIsExact) {
  const QuadrotorModel m = crazyflie_model();
  const QuadrotorModel back = model_from_json(json::parse(model_to_json(m).dump()));
  EXPECT_EQ(model_to_json(back), model_to_json(m));
  EXPECT_EQ(back.name, "crazyflie");
}

TEST(ModelJson, FileRoundTrip) {
  const std::string path = testing::TempDir() + "/model.json";
  QuadrotorModel m = crazyflie_model();
  m.mass = 0.031;
  save_model_file(m, path);
  EXPECT_DOUBLE_EQ(load_model_file(path).mass, 0.031);
}

TEST(ModelJson, RejectsNonPositiveMass) {
  json j = crazyflie_json();
  j["mass"] = -0.01;
  EXPECT_EQ(error_of(j), "model field \"mass\": must be positive, got -0.01");
  j["mass"] = 0;
  EXPECT_NE(error_of(j).find("mass"), std::string::npos);
}

TEST(ModelJson, RejectsInertiaThatIsNotPositiveDefinite) {
  json j = crazyflie_json();
  j["inertia"][2][2] = -1e-6;
  EXPECT_NE(error_of(j).find("\"inertia\": must be positive definite"), std::string::npos) << error_of(j);
  j = crazyflie_json();
  j["inertia"][0][1] = 1e-6;  // not symmetric
  EXPECT_NE(error_of(j).find("\"inertia\": must be symmetric"), std::string::npos) << error_of(j);
  j = crazyflie_json();
  j["inertia"] = json::array({1, 2, 3});
  EXPECT_NE(error_of(j).find("inertia"), std::string::npos);
}

TEST(ModelJson, RejectsEmptyRpmRange) {
  json j = crazyflie_json();
  j["rpm_range"] = {20000, 20000};
  EXPECT_EQ(error_of(j), "model field \"rpm_range\": must be [min, max] with 0 <= min < max <= 200000, got [20000,20000]");
}

TEST(ModelJson, ValuesOutsideAMultirotorsPhysicsAreRefusedNamingTheRange) {
  // Each passed the checks once and failed later (an infinity in the float simulation, an
  // unstable rotor lag, a drone that cannot lift), with training blaming the learning rate.
  const std::vector<std::pair<std::function<void(json&)>, std::string>> cases = {
      {[](json& j) { j["mass"] = 1e39; }, "\"mass\": must be within float range (|x| <= 3.4e38), got 1e+39"},
      {[](json& j) { j["mass"] = 500; }, "\"mass\": must be from 0 to 100 kg, got 500"},
      {[](json& j) { j["motor_time_constant"] = 1e-6; }, "\"motor_time_constant\": must be from 0.005 to 10 s (at least dt / 2), got 1e-06"},
      {[](json& j) { j["dt"] = 0.5; }, "\"dt\": must be from 0 to 0.1 s, got 0.5"},
      {[](json& j) { j["rpm_range"] = {0, 1e30}; }, "\"rpm_range\": must be [min, max] with 0 <= min < max <= 200000"},
      {[](json& j) { j["rotors"][2]["thrust_direction"] = {0, 0, -1}; },
       "\"rotors[2].thrust_direction\": must point upwards in the body frame (z > 0)"},
      {[](json& j) { j["gravity"] = {0, 0, -981}; }, "\"gravity\": must be from 0 to 100 m/s^2 in magnitude"},
  };
  for (const auto& [edit, message] : cases) {
    json j = crazyflie_json();
    edit(j);
    EXPECT_NE(error_of(j).find(message), std::string::npos) << error_of(j);
  }
  EXPECT_EQ(error_of(crazyflie_json()), "");  // the preset itself is inside every range
}

TEST(ModelJson, RejectsNonPositiveTimeConstantAndDt) {
  json j = crazyflie_json();
  j["motor_time_constant"] = 0;
  EXPECT_NE(error_of(j).find("\"motor_time_constant\": must be positive, got 0"), std::string::npos);
  j = crazyflie_json();
  j["dt"] = -0.01;
  EXPECT_NE(error_of(j).find("\"dt\": must be positive, got -0.01"), std::string::npos);
}

TEST(ModelJson, RejectsNonFiniteNumbers) {
  json j = crazyflie_json();
  j["gravity"][2] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(j).find("\"gravity[2]\": must be finite"), std::string::npos) << error_of(j);
  j = crazyflie_json();
  j["torque_constant"] = std::nan("");
  EXPECT_NE(error_of(j).find("torque_constant"), std::string::npos) << error_of(j);
}

TEST(ModelJson, RejectsUnknownAndMissingFields) {
  json j = crazyflie_json();
  j["wingspan"] = 1;
  EXPECT_EQ(error_of(j), "model field \"wingspan\": unknown field");
  j = crazyflie_json();
  j.erase("mass");
  EXPECT_EQ(error_of(j), "model field \"mass\": missing");
  j = crazyflie_json();
  j["rotors"][1].erase("position");
  EXPECT_EQ(error_of(j), "model field \"rotors[1].position\": missing");
  j = crazyflie_json();
  j["mass"] = "heavy";
  EXPECT_EQ(error_of(j), "model field \"mass\": must be a number, got \"heavy\"");
}

TEST(ModelJson, RejectsMalformedFile) {
  const std::string path = testing::TempDir() + "/broken.json";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("{\"mass\": ", f);
  std::fclose(f);
  try {
    load_model_file(path);
    FAIL() << "loaded a truncated file";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
  EXPECT_THROW(load_model_file(path + ".missing"), ModelError);
}

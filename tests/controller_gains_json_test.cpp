// Gains JSON: the defaults round-trip, and every kind of bad file names the field.
#include <gtest/gtest.h>

#include "core/control/controller_gains_json.hpp"

using namespace rotorlab;
using nlohmann::json;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const GainsError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(GainsJson, DefaultsRoundTrip) {
  EXPECT_EQ(gains_to_json(pid_gains_from_json(gains_to_json(PidGains{}))), gains_to_json(PidGains{}));
  EXPECT_EQ(gains_to_json(geometric_gains_from_json(gains_to_json(GeometricGains{}))), gains_to_json(GeometricGains{}));
  EXPECT_EQ(gains_to_json(nonlinear_gains_from_json(gains_to_json(NonlinearGains{}))), gains_to_json(NonlinearGains{}));
  EXPECT_EQ(gains_to_json(indi_gains_from_json(gains_to_json(IndiGains{}), 100)), gains_to_json(IndiGains{}));
  json j = gains_to_json(GeometricGains{});
  j["lee_se3"] = true;
  j["position_xy"] = 3.5;
  const GeometricGains g = geometric_gains_from_json(j);
  EXPECT_TRUE(g.lee_se3);
  EXPECT_EQ(g.position_xy, 3.5);
}

TEST(GainsJson, BadFieldsAreNamed) {
  const json pid = gains_to_json(PidGains{});
  json j = pid;
  j.erase("velocity_xy");
  EXPECT_NE(error_of([&] { pid_gains_from_json(j); }).find("\"velocity_xy\": missing"), std::string::npos);
  j = pid;
  j["velocity_gain"] = 1;
  EXPECT_NE(error_of([&] { pid_gains_from_json(j); }).find("\"velocity_gain\": unknown"), std::string::npos);
  j = pid;
  j["position_xy"] = "2";
  EXPECT_NE(error_of([&] { pid_gains_from_json(j); }).find("\"position_xy\": must be a number"), std::string::npos);
  j = pid;
  j["rate_yaw"] = -1;
  EXPECT_NE(error_of([&] { pid_gains_from_json(j); }).find("\"rate_yaw\": must be a finite number >= 0, got -1"),
            std::string::npos);
  j = pid;
  j["max_tilt"] = 2.0;
  EXPECT_NE(error_of([&] { pid_gains_from_json(j); }).find("\"max_tilt\""), std::string::npos);
  j = gains_to_json(GeometricGains{});
  j["lee_se3"] = 1;
  EXPECT_NE(error_of([&] { geometric_gains_from_json(j); }).find("\"lee_se3\": must be true or false"),
            std::string::npos);
  j = gains_to_json(NonlinearGains{});
  j["tilt_time_constant"] = 0;
  EXPECT_NE(error_of([&] { nonlinear_gains_from_json(j); }).find("\"tilt_time_constant\": must be positive"),
            std::string::npos);
  j = gains_to_json(NonlinearGains{});
  j["collective_max"] = 0.5;
  EXPECT_NE(error_of([&] { nonlinear_gains_from_json(j); }).find("\"collective_max\": must exceed"), std::string::npos);
  j = gains_to_json(IndiGains{});
  j["filter_cutoff_hz"] = 50;
  EXPECT_NE(error_of([&] { indi_gains_from_json(j, 100); }).find("Nyquist"), std::string::npos);
  EXPECT_NE(error_of([&] { pid_gains_from_json(json::array()); }).find("must be a JSON object"), std::string::npos);
  EXPECT_NE(error_of([] { load_gains_file("/nonexistent/gains.json"); }).find("cannot open"), std::string::npos);
}

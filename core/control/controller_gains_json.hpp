#pragma once
// Loading and saving controller gains as JSON, strict like the model's: an object with
// exactly the struct's fields; a missing or unknown field, a non-number, a negative or
// non-finite gain, or a value the controller cannot run with (a zero time constant, a
// tilt limit outside (0, 90 deg), an empty collective range, a filter at or above the
// Nyquist rate) throws GainsError naming the field and the value.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/control/controller_gains.hpp"

namespace rotorlab {

struct GainsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

nlohmann::json gains_to_json(PidGains gains);
nlohmann::json gains_to_json(GeometricGains gains);
nlohmann::json gains_to_json(NonlinearGains gains);
nlohmann::json gains_to_json(IndiGains gains);

// `control_hz` is the rate the controller runs at (1 / model dt), for the filter check.
PidGains pid_gains_from_json(const nlohmann::json& json);
GeometricGains geometric_gains_from_json(const nlohmann::json& json);
NonlinearGains nonlinear_gains_from_json(const nlohmann::json& json);
IndiGains indi_gains_from_json(const nlohmann::json& json, double control_hz);

// Reads a whole file as JSON (GainsError when it cannot be opened or parsed).
nlohmann::json load_gains_file(const std::string& path);

}  // namespace rotorlab

#pragma once
// Loading and saving QuadrotorModel as JSON. Loading is strict: a missing or unknown
// field, a non-finite number, a name other than 1-64 letters, digits, '_', '-', '.', or a
// physically impossible value (non-positive mass, an inertia that is not symmetric
// positive definite, an empty RPM range, a non-positive time constant or dt) throws
// ModelError naming the field and the value. "source" (free text) is the one optional field.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

nlohmann::json model_to_json(const QuadrotorModel& model);
QuadrotorModel model_from_json(const nlohmann::json& json);
QuadrotorModel load_model_file(const std::string& path);
void save_model_file(const QuadrotorModel& model, const std::string& path);

}  // namespace rotorlab

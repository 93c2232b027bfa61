#pragma once
// The classical baselines by name ("pid", "geometric", "nonlinear", "indi"), with their
// default gains or gains from JSON (controller_gains_json.hpp).
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "core/control/controller.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

constexpr std::array<const char*, 4> kClassicalControllers = {"pid", "geometric", "nonlinear", "indi"};

bool is_classical_controller(const std::string& name);

// `gains` null: the defaults. Throws std::invalid_argument for an unknown name and
// GainsError for bad gains.
std::unique_ptr<Controller> make_classical_controller(const std::string& name, const QuadrotorModel& model,
                                                      const nlohmann::json* gains = nullptr);

// The default gains of a controller as JSON (a starting point for a gains file).
nlohmann::json default_gains(const std::string& name);

}  // namespace rotorlab

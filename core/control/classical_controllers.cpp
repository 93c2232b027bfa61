#include "core/control/classical_controllers.hpp"

#include <stdexcept>

#include "core/control/controller_gains_json.hpp"
#include "core/control/geometric_controller.hpp"
#include "core/control/indi_controller.hpp"
#include "core/control/nonlinear_controller.hpp"
#include "core/control/pid_controller.hpp"

namespace rotorlab {
namespace {

[[noreturn]] void unknown(const std::string& name) {
  throw std::invalid_argument("unknown controller \"" + name + "\" (expected pid, geometric, nonlinear or indi)");
}

}  // namespace

bool is_classical_controller(const std::string& name) {
  for (const char* c : kClassicalControllers)
    if (name == c) return true;
  return false;
}

std::unique_ptr<Controller> make_classical_controller(const std::string& name, const QuadrotorModel& model,
                                                      const nlohmann::json* gains) {
  if (name == "pid") return std::make_unique<PidController>(model, gains ? pid_gains_from_json(*gains) : PidGains{});
  if (name == "geometric")
    return std::make_unique<GeometricController>(model, gains ? geometric_gains_from_json(*gains) : GeometricGains{});
  if (name == "nonlinear")
    return std::make_unique<NonlinearController>(model, gains ? nonlinear_gains_from_json(*gains) : NonlinearGains{});
  if (name == "indi")
    return std::make_unique<IndiController>(model, gains ? indi_gains_from_json(*gains, 1 / model.dt) : IndiGains{});
  unknown(name);
}

nlohmann::json default_gains(const std::string& name) {
  if (name == "pid") return gains_to_json(PidGains{});
  if (name == "geometric") return gains_to_json(GeometricGains{});
  if (name == "nonlinear") return gains_to_json(NonlinearGains{});
  if (name == "indi") return gains_to_json(IndiGains{});
  unknown(name);
}

}  // namespace rotorlab

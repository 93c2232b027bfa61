#pragma once
// What `rotorlab track` flies: a pilot is one controller with the model and MDP it flies
// in (a trained run's own, or the paper's for the classical baselines), and the flights
// of one pilot over several seeds summarised the way the table reports them.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/control/policy_controller.hpp"
#include "core/control/tracking.hpp"
#include "core/nn/mlp.hpp"

namespace rotorlab::cli {

struct Pilot {
  std::string name;  // "pid", "geometric", "nonlinear", "indi" or "policy"
  std::string source;  // the run directory of a policy
  QuadrotorModel model;
  MdpConfig mdp;
  std::shared_ptr<const nn::Mlp<float>> actor;  // policies only
  nlohmann::json gains;                          // classical only; null: defaults
};

// Overrides of the policy's clip (reference §5: "clipped to what training covered").
struct ClipOptions {
  std::optional<double> position_m, velocity_m_s;
};

Pilot classical_pilot(const std::string& name, const std::string& gains_file = "");
Pilot policy_pilot(const std::string& run_directory);
// "pid" | "geometric" | "nonlinear" | "indi" | "policy:DIR" (CommandError otherwise).
Pilot parse_pilot(const std::string& spec, const std::string& gains_file);

std::unique_ptr<Controller> make_controller(const Pilot& pilot, const ClipOptions& clip);

struct FlightSummary {
  std::vector<TrackingResult> flights;  // one per seed
  int crashes = 0;
  double rmse_m = 0, rmse_xy_m = 0;  // mean over the seeds; infinite when any crashed
};

// Flies seeds 1..seeds; the controller is reset between flights.
FlightSummary fly(const Pilot& pilot, const Trajectory& trajectory, const ClipOptions& clip,
                  TrackingConditions conditions, int seeds);

}  // namespace rotorlab::cli

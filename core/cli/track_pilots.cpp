#include "core/cli/track_pilots.hpp"

#include <cmath>
#include <filesystem>

#include "core/cli/commands.hpp"
#include "core/control/classical_controllers.hpp"
#include "core/control/controller_gains_json.hpp"
#include "core/rl/checkpoint.hpp"

namespace rotorlab::cli {

Pilot classical_pilot(const std::string& name, const std::string& gains_file) {
  Pilot p{name, "", crazyflie_model(), MdpConfig{}, nullptr, nullptr};
  if (!gains_file.empty()) p.gains = load_gains_file(gains_file);
  make_classical_controller(name, p.model, p.gains.is_null() ? nullptr : &p.gains);  // checks the gains now
  return p;
}

Pilot policy_pilot(const std::string& run_directory) {
  const std::filesystem::path dir(run_directory);
  const auto file = std::filesystem::is_directory(dir) ? dir / "checkpoint" : dir;
  if (!std::filesystem::exists(file)) throw CommandError("no trained run at " + run_directory + " (" + file.string() + " is missing)");
  const auto td3 = load_checkpoint(file.string());
  return {"policy", run_directory, td3->model(), td3->mdp(), std::make_shared<nn::Mlp<float>>(td3->policy()), nullptr};
}

Pilot parse_pilot(const std::string& spec, const std::string& gains_file) {
  if (spec.rfind("policy:", 0) == 0) {
    if (!gains_file.empty()) throw CommandError("--gains is for the classical controllers, not a policy");
    if (spec.size() == 7) throw CommandError("--controller policy:DIR needs a run directory");
    return policy_pilot(spec.substr(7));
  }
  if (!is_classical_controller(spec))
    throw CommandError("unknown controller \"" + spec + "\" (expected policy:DIR, pid, geometric, nonlinear or indi)");
  return classical_pilot(spec, gains_file);
}

std::unique_ptr<Controller> make_controller(const Pilot& pilot, const ClipOptions& clip) {
  if (pilot.actor) {
    TrackingClip c = training_clip(pilot.mdp);
    if (clip.position_m) c.position_m = *clip.position_m;
    if (clip.velocity_m_s) c.velocity_m_s = *clip.velocity_m_s;
    return std::make_unique<PolicyController>(*pilot.actor, pilot.mdp.actor_observation_dim(), c,
                                              position_integral(pilot.mdp, pilot.model.dt));
  }
  return make_classical_controller(pilot.name, pilot.model, pilot.gains.is_null() ? nullptr : &pilot.gains);
}

FlightSummary fly(const Pilot& pilot, const Trajectory& trajectory, const ClipOptions& clip,
                  TrackingConditions conditions, int seeds) {
  FlightSummary s;
  const auto controller = make_controller(pilot, clip);
  for (int seed = 1; seed <= seeds; ++seed) {
    conditions.seed = static_cast<uint64_t>(seed);
    s.flights.push_back(track(pilot.model, pilot.mdp, trajectory, *controller, conditions));
    const TrackingResult& r = s.flights.back();
    s.crashes += r.crashed;
    s.rmse_m += r.rmse_m / seeds;
    s.rmse_xy_m += r.rmse_xy_m / seeds;
  }
  return s;
}

}  // namespace rotorlab::cli

// `rotorlab model list` and `rotorlab model show NAME|FILE`: the airframe presets
// (models/*.json, core/sim/model_presets.hpp), and any model file checked and printed.
#include <cstdio>
#include <iostream>

#include "core/cli/commands.hpp"
#include "core/sim/model_presets.hpp"
#include "core/sim/quadrotor_model_json.hpp"

namespace rotorlab::cli {

QuadrotorModel model_option(const std::string& name_or_file) {
  try {
    return model_by_name_or_file(name_or_file);
  } catch (const ModelError& e) {
    throw CommandError(std::string("--model: ") + e.what());
  }
}

namespace {

void list_presets() {
  std::printf("%-22s %8s %11s %9s %14s %10s %8s\n", "preset", "mass kg", "arm m", "rpm max", "thrust/weight",
              "hover rpm", "tau_m s");
  for (const std::string& name : model_preset_names()) {
    const QuadrotorModel m = model_preset(name);
    const double thrust = 4 * m.thrust(m.rpm_max);
    std::printf("%-22s %8.5f %11.4f %9.0f %14.2f %10.0f %8.4f\n", name.c_str(), m.mass,
                m.rotors[0].position.head<2>().norm(), m.rpm_max, thrust / (m.mass * m.gravity.norm()),
                hover_rpm(m), m.motor_time_constant);
  }
}

}  // namespace

void add_model_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("model", "The airframe presets: list them, or print one as JSON");
  cmd->require_subcommand(1);
  cmd->add_subcommand("list", "List the presets with their main numbers")->callback(list_presets);
  auto* show = cmd->add_subcommand("show", "Print a preset (or check and print a model file) as JSON");
  static std::string name;
  show->add_option("name", name, "Preset name or model JSON file")->required();
  // A preset as its file (with its "source"), a file as it loads (checked, every field).
  show->callback([] {
    const QuadrotorModel model = model_option(name);
    if (is_model_preset(name)) std::cout << model_preset_json(name);
    else std::cout << model_to_json(model).dump(2) << "\n";
  });
}

}  // namespace rotorlab::cli

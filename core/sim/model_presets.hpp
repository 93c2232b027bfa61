#pragma once
// The airframe presets: models/*.json of the repository, compiled in as text (see
// cmake/embed_model_presets.cmake), so a preset is exactly the JSON a user writes for their
// own drone and the same on every build (command line, tests, browser). Found by name, the
// file's name without ".json".
#include <string>
#include <vector>

#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

struct ModelPresetFile {
  const char* name;  // file name without .json
  const char* json;  // the file's text
};

// Preset names, sorted.
std::vector<std::string> model_preset_names();
bool is_model_preset(const std::string& name);
// The preset's file text; throws ModelError naming the known presets for an unknown name.
const char* model_preset_json(const std::string& name);
// The preset, loaded strictly (quadrotor_model_json.hpp); throws ModelError as above.
QuadrotorModel model_preset(const std::string& name);
// `--model NAME|FILE`: a preset by name, otherwise a model JSON file; throws ModelError
// saying which it tried.
QuadrotorModel model_by_name_or_file(const std::string& name_or_path);

}  // namespace rotorlab

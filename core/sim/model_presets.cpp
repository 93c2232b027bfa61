#include "core/sim/model_presets.hpp"

#include <algorithm>
#include <fstream>

#include "core/sim/quadrotor_model_json.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

// Generated from models/*.json (model_preset_files.cpp in the build folder).
extern const ModelPresetFile kModelPresetFiles[];
extern const int kModelPresetFileCount;

namespace {

const ModelPresetFile* find_preset(const std::string& name) {
  for (int i = 0; i < kModelPresetFileCount; ++i)
    if (name == kModelPresetFiles[i].name) return &kModelPresetFiles[i];
  return nullptr;
}

std::string preset_list() {
  std::string out;
  for (const auto& name : model_preset_names()) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

std::vector<std::string> model_preset_names() {
  std::vector<std::string> names;
  for (int i = 0; i < kModelPresetFileCount; ++i) names.emplace_back(kModelPresetFiles[i].name);
  std::sort(names.begin(), names.end());
  return names;
}

bool is_model_preset(const std::string& name) { return find_preset(name) != nullptr; }

const char* model_preset_json(const std::string& name) {
  const ModelPresetFile* preset = find_preset(name);
  if (!preset) throw ModelError("no model preset \"" + name + "\" (presets: " + preset_list() + ")");
  return preset->json;
}

QuadrotorModel model_preset(const std::string& name) {
  const char* text = model_preset_json(name);
  try {
    return model_from_json(parse_json(text));
  } catch (const nlohmann::json::exception& e) {
    throw ModelError("model preset \"" + name + "\" is not valid JSON: " + e.what());
  } catch (const ModelError& e) {
    throw ModelError("model preset \"" + name + "\": " + e.what());
  }
}

QuadrotorModel model_by_name_or_file(const std::string& name_or_path) {
  if (is_model_preset(name_or_path)) return model_preset(name_or_path);
  if (!std::ifstream(name_or_path))
    throw ModelError("model \"" + name_or_path + "\" is neither a preset (" + preset_list() +
                     ") nor a model JSON file");
  return load_model_file(name_or_path);
}

}  // namespace rotorlab

// Fuzz target: the training configuration (`train --config`, the page's settings, the
// checkpoint's header). Every input is a configuration or a ConfigError; what is
// accepted round-trips through its JSON.
#include <cstdlib>

#include "core/rl/training_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto j = fuzz::json_of(data, size);
  if (!j) return 0;
  try {
    const rotorlab::TrainingConfig c = rotorlab::training_config_from_json(*j);
    const nlohmann::json written = rotorlab::training_config_to_json(c);
    if (rotorlab::training_config_to_json(rotorlab::training_config_from_json(written)) != written) std::abort();
    rotorlab::with_overrides(c, *j);
  } catch (const rotorlab::ConfigError&) {
  }
  return 0;
}

// Fuzz target: the airframe model JSON (`--model`, a configuration's "model").
#include "core/sim/quadrotor_model_json.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto j = fuzz::json_of(data, size);
  if (!j) return 0;
  try {
    rotorlab::model_from_json(rotorlab::model_to_json(rotorlab::model_from_json(*j)));
  } catch (const rotorlab::ModelError&) {
  }
  return 0;
}

// Fuzz target: the sweep file (`sweep run FILE`), parsed from its text so that the line
// numbers of the messages are exercised too; an accepted sweep round-trips.
#include <cstdlib>

#include "core/sweep/sweep_definition.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const rotorlab::SweepDefinition s = rotorlab::parse_sweep(fuzz::text(data, size), "fuzz.json");
    const nlohmann::json j = rotorlab::sweep_to_json(s);
    if (rotorlab::sweep_to_json(rotorlab::parse_sweep(j.dump(), "again.json")) != j) std::abort();
  } catch (const rotorlab::SweepError&) {
  }
  return 0;
}

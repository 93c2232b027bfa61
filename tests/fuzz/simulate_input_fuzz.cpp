// Fuzz target: one line of `rotorlab simulate` input. Every line is either a JSON line of
// finite states or an error; the output must always parse as JSON.
#include <cstdlib>

#include "core/cli/simulate_line.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const rotorlab::DynamicsConstants<float> constants(rotorlab::crazyflie_model());
  std::string out;
  try {
    out = rotorlab::cli::simulate_line(fuzz::text(data, size), constants);
  } catch (const std::exception&) {
    return 0;
  }
  if (!nlohmann::json::accept(out)) std::abort();
  return 0;
}

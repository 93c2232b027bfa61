// Fuzz target: the classical controllers' gains JSON (`track --gains`), for each controller.
#include "core/control/controller_gains_json.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto j = fuzz::json_of(data, size);
  if (!j) return 0;
  const auto attempt = [](auto&& read) {
    try {
      read();
    } catch (const rotorlab::GainsError&) {
    }
  };
  attempt([&] { rotorlab::pid_gains_from_json(*j); });
  attempt([&] { rotorlab::geometric_gains_from_json(*j); });
  attempt([&] { rotorlab::nonlinear_gains_from_json(*j); });
  attempt([&] { rotorlab::indi_gains_from_json(*j, 100.0); });
  return 0;
}

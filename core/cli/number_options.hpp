#pragma once
// Checks for the numbers typed on the command line, applied where they enter: the text
// must be a plain number inside the option's limits, and the message names the limits
// ("--steps: must be a whole number from 1 to 100000000, got 2147483648"). CLI11's own
// checks accept "-1" for an unsigned seed (it wraps to 2^64 - 1) and print their limits
// as 300-digit floats.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace rotorlab::cli {

// A whole number in [lo, hi], written in decimal digits (an optional '-' only when lo < 0).
CLI::Validator whole_number(int64_t lo, int64_t hi);
// A seed: a whole number from 0 to 2^64 - 1.
CLI::Validator seed_number();
// A finite number in [lo, hi].
CLI::Validator number_in(double lo, double hi);

// A benchmark's --repeats: more than anyone waits for.
inline constexpr int kMaxBenchRepeats = 1000;

// --threads (train, eval, bench train): rotorlab's work splits two ways (the twin critics,
// the actor's batch halves, an evaluation's lanes), so 1 or 2; the numbers are the same.
inline constexpr const char* kThreadsHelp =
    "Threads, 1 or 2 (the default): the twin critics, the actor's batch halves and the evaluations' lanes split "
    "two ways; the results are the same on either";

}  // namespace rotorlab::cli

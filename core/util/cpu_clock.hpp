// The calling thread's CPU time, for benchmarks on a shared machine: a thread that the
// scheduler takes off the core stops this clock, so a kernel's time does not include
// the neighbours' (it still includes what sharing a core's caches costs). WebAssembly has
// no thread clock; there it is the monotonic wall clock.
#pragma once

#include <chrono>
#include <ctime>

namespace rotorlab {

inline double thread_cpu_seconds() {
#if defined(CLOCK_THREAD_CPUTIME_ID) && !defined(__EMSCRIPTEN__)
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
#else
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
#endif
}

}  // namespace rotorlab

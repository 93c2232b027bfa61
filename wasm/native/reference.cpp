// The browser trainer's session code built natively, for comparisons with the
// WebAssembly module (tests/web/unit/wasm-native.test.js) and the native timing beside
// the browser's (tests/bench/browser_train.mjs). Built with the native build
// (target rotorlab_web_reference, wasm/native/CMakeLists.txt).
//   reference train CONFIG_JSON STEPS_PER_EVAL EPISODES EVAL_SEED [CHECKPOINT_OUT]
//     trains to the configured total, evaluating every STEPS_PER_EVAL steps and at the end
//   reference evaluate CHECKPOINT EPISODES EVAL_SEED
// Prints one JSON object per line.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/rl/evaluation.hpp"
#include "wasm/session.hpp"

using rotorlab::web::TrainerSession;
using Clock = std::chrono::steady_clock;

namespace {

std::string read_file(const char* path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("cannot open ") + path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "train" && argc >= 6) {
    const bool threads = std::getenv("ROTORLAB_THREADS") != nullptr;
    TrainerSession session(argv[2], threads);
    const int64_t interval = std::atoll(argv[3]);
    const int episodes = std::atoi(argv[4]);
    const uint64_t seed = std::strtoull(argv[5], nullptr, 10);
    const auto t0 = Clock::now();
    double eval_seconds = 0;
    session.set_schedule(interval, false);
    while (!session.finished()) {
      session.train(interval);  // stops at the next evaluation
      const auto e0 = Clock::now();
      // The chunked evaluation, as the worker runs it (the test checks it matches).
      const auto job = session.start_evaluation(episodes, seed);
      while (!job->advance(50)) {
      }
      eval_seconds += std::chrono::duration<double>(Clock::now() - e0).count();
      nlohmann::json line = rotorlab::evaluation_to_json(job->result());
      line["step"] = session.step();
      std::cout << line.dump() << std::endl;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto e = session.evaluate(episodes, seed);
    nlohmann::json done = {{"done", true},           {"step", session.step()},
                           {"seconds", seconds},     {"evaluation_seconds", eval_seconds},
                           {"final", rotorlab::evaluation_to_json(e)},    {"threads", threads}};
    if (argc >= 7) {
      std::ofstream out(argv[6], std::ios::binary);
      out << session.checkpoint();
      done["checkpoint"] = argv[6];
    }
    std::cout << done.dump() << std::endl;
    return 0;
  }
  if (command == "evaluate" && argc >= 5) {
    auto session = TrainerSession::from_checkpoint(read_file(argv[2]));
    const auto e = session->evaluate(std::atoi(argv[3]), std::strtoull(argv[4], nullptr, 10));
    nlohmann::json line = rotorlab::evaluation_to_json(e);
    line["step"] = session->step();
    std::cout << line.dump() << std::endl;
    return 0;
  }
  if (command == "header" && argc >= 3) {
    auto session = TrainerSession::from_checkpoint(read_file(argv[2]));
    std::cout << session->export_header();
    return 0;
  }
  std::cerr << "usage: reference train CONFIG_JSON STEPS_PER_EVAL EPISODES EVAL_SEED [CHECKPOINT_OUT]\n"
               "       reference evaluate CHECKPOINT EPISODES EVAL_SEED\n"
               "       reference header CHECKPOINT\n";
  return 2;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << "\n";
  return 1;
}

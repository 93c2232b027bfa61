#pragma once
// "It flies": the one bar every driver holds a policy to (`rotorlab train` and `eval`, the
// page, the tests and the benchmarks). A policy flies when rotorlab eval's full
// evaluation, under the paper's conditions, meets the bar: the episodes from the paper's
// initial distribution last on average nearly the whole 5 s, and it survives and holds
// its position in the 20 s hover test. The check flies the same episodes as `rotorlab
// eval` (its episode count and seeds), so a run that flew passes `eval` afterwards.
// Along a run a cheaper number screens (the learning curve's own evaluation), and only
// a policy that passes the screen is given the full check.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/rl/evaluation.hpp"

namespace rotorlab {

struct FlightBar {
  double min_episode_length_mean = 480;  // of the 500 steps of an episode
  double min_hover_survival = 0.99;
  double max_hover_error_xy_m = 0.02;
};

// `rotorlab eval`'s defaults: the episodes fly from this seed, the hover test from the next.
constexpr int kFlightCheckEpisodes = 256;
constexpr uint64_t kFlightCheckSeed = 12345;

struct FlightCheckResult {
  EvaluationResult episodes;
  HoverResult hover;  // episodes == 0: not flown, the episodes already missed the bar
  bool flies = false;
};

bool meets_flight_bar(const EvaluationResult& episodes, const HoverResult& hover, const FlightBar& bar = {});
// Whether a learning-curve evaluation (fewer episodes, another seed) makes the full check
// worth its time: the curve's mean is a noisy estimate of the check's, so the screen
// lets through policies a few steps short of the bar.
bool passes_flight_screen(const EvaluationResult& curve, const FlightBar& bar = {});

// The full check in pieces (for a driver with a time budget, the browser's worker): the
// episodes, then, if they meet the bar, the hover test. It owns a copy of the actor.
// With a helper thread both fly half their lanes there (evaluation.hpp).
class FlightCheck {
 public:
  FlightCheck(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
              int episodes = kFlightCheckEpisodes, uint64_t seed = kFlightCheckSeed, const FlightBar& bar = {},
              WorkerThread* helper = nullptr);
  ~FlightCheck();
  // Flies up to `steps` more control steps; true once the verdict is in.
  bool advance(int steps);
  bool done() const;
  FlightCheckResult result() const;

 private:
  nn::Mlp<float> actor_;
  QuadrotorModel model_;
  MdpConfig mdp_;
  int episodes_;
  uint64_t seed_;
  FlightBar bar_;
  WorkerThread* helper_;
  PolicyEvaluation evaluation_;
  std::unique_ptr<HoverTest> hover_;
  bool episodes_missed_ = false;
};

FlightCheckResult check_flight(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                               int episodes = kFlightCheckEpisodes, uint64_t seed = kFlightCheckSeed,
                               const FlightBar& bar = {}, WorkerThread* helper = nullptr);

// "flies", and the check's numbers: episode_length_mean, hover_survival, hover_position_error_xy_m.
nlohmann::json flight_check_to_json(const FlightCheckResult& r);

}  // namespace rotorlab

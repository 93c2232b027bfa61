#pragma once
// "It flies": the one bar every driver holds a policy to (`rotorlab train` and `eval`, the
// page, the tests and the benchmarks). A policy flies when rotorlab eval's full
// evaluation, under the paper's conditions, meets the bar: the episodes from the paper's
// initial distribution last on average nearly the whole 5 s, and it survives and holds
// its position in the 20 s hover test. The check flies the same episodes as `rotorlab
// eval` (its episode count and seeds), so a run that flew passes `eval` afterwards.
// Along a run cheaper numbers screen: the learning curve's own evaluation decides whether
// a check is due, and the check opens with a hover screen, 32 of the hover test's 20 s
// flights (an eighth of its cost), which ends it when the policy plainly misses the hover
// bar (most checks that fail, fail there). A policy the screen lets through is given the
// full check, and only the full check says it flies.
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
  HoverResult screen;         // the hover screen's flights
  EvaluationResult episodes;  // episodes == 0: not flown, the screen already missed
  HoverResult hover;          // episodes == 0: not flown, the screen or the episodes missed
  bool flies = false;
};

// The hover screen's flights (of the check's hover test's, if it has fewer), flown from
// the seed after the hover test's.
constexpr int kHoverScreenEpisodes = 32;

bool meets_flight_bar(const EvaluationResult& episodes, const HoverResult& hover, const FlightBar& bar = {});
// Whether a learning-curve evaluation (fewer episodes, another seed) makes the full check
// worth its time: the curve's mean is a noisy estimate of the check's, so the screen
// lets through policies a few steps short of the bar.
bool passes_flight_screen(const EvaluationResult& curve, const FlightBar& bar = {});
// Whether the hover screen lets the full check go on: its 32 flights' error is a noisy
// estimate of the full test's, so it stops only policies well off the bar.
bool passes_hover_screen(const HoverResult& screen, const FlightBar& bar = {});

// The full check in pieces (for a driver with a time budget, the browser's worker): the
// hover screen, then, if it passes, the episodes, then, if they meet the bar, the hover
// test. It owns a copy of the actor.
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
  HoverTest screen_;
  PolicyEvaluation evaluation_;
  std::unique_ptr<HoverTest> hover_;
  bool screened_out_ = false, episodes_missed_ = false;
};

FlightCheckResult check_flight(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                               int episodes = kFlightCheckEpisodes, uint64_t seed = kFlightCheckSeed,
                               const FlightBar& bar = {}, WorkerThread* helper = nullptr);

// "flies", and the check's numbers: episode_length_mean, hover_survival,
// hover_position_error_xy_m (each only when flown), and "screen" (hover_episodes,
// hover_survival, hover_position_error_xy_m) when the screen stopped the check.
nlohmann::json flight_check_to_json(const FlightCheckResult& r);

}  // namespace rotorlab

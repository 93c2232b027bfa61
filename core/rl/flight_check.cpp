#include "core/rl/flight_check.hpp"

#include <limits>

namespace rotorlab {

namespace {
// A curve's mean (other episodes, and as few as the page's 32) may fall this far below
// the full check's.
constexpr double kScreenMargin = 10;
}  // namespace

bool meets_flight_bar(const EvaluationResult& episodes, const HoverResult& hover, const FlightBar& bar) {
  return episodes.length_mean >= bar.min_episode_length_mean && hover.episodes > 0 &&
         hover.survival >= bar.min_hover_survival && hover.position_error_xy_m <= bar.max_hover_error_xy_m;
}

bool passes_flight_screen(const EvaluationResult& curve, const FlightBar& bar) {
  return curve.length_mean >= bar.min_episode_length_mean - kScreenMargin;
}

FlightCheck::FlightCheck(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                         uint64_t seed, const FlightBar& bar, WorkerThread* helper)
    : actor_(actor),
      model_(model),
      mdp_(mdp),
      episodes_(episodes),
      seed_(seed),
      bar_(bar),
      helper_(helper),
      evaluation_(actor_, model_, mdp_, episodes, seed, helper) {}

FlightCheck::~FlightCheck() = default;

bool FlightCheck::done() const { return episodes_missed_ || (hover_ && hover_->done()); }

bool FlightCheck::advance(int steps) {
  if (!evaluation_.done()) {
    evaluation_.advance(steps);
    if (!evaluation_.done()) return false;
    // The hover test cannot change a verdict the episodes already gave.
    if (evaluation_.result().length_mean < bar_.min_episode_length_mean) {
      episodes_missed_ = true;
      return true;
    }
    hover_ = std::make_unique<HoverTest>(actor_, model_, mdp_, episodes_, seed_ + 1, kHoverTestSteps, helper_);
    return false;
  }
  if (hover_) hover_->advance(steps);
  return done();
}

FlightCheckResult FlightCheck::result() const {
  FlightCheckResult r;
  r.episodes = evaluation_.result();
  if (hover_) r.hover = hover_->result();
  r.flies = done() && meets_flight_bar(r.episodes, r.hover, bar_);
  return r;
}

FlightCheckResult check_flight(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                               int episodes, uint64_t seed, const FlightBar& bar, WorkerThread* helper) {
  FlightCheck check(actor, model, mdp, episodes, seed, bar, helper);
  while (!check.advance(std::numeric_limits<int>::max())) {
  }
  return check.result();
}

nlohmann::json flight_check_to_json(const FlightCheckResult& r) {
  nlohmann::json j = {{"flies", r.flies}, {"episode_length_mean", r.episodes.length_mean}};
  if (r.hover.episodes > 0) {
    j["hover_survival"] = r.hover.survival;
    j["hover_position_error_xy_m"] = r.hover.position_error_xy_m;
  }
  return j;
}

}  // namespace rotorlab

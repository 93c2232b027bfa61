#include "core/rl/flight_check.hpp"

#include <algorithm>
#include <limits>

namespace rotorlab {

namespace {
// A curve's mean (other episodes, and as few as the page's 32) may fall this far below
// the full check's.
constexpr double kScreenMargin = 10;
// The hover screen's 32 flights against the full test's 256: one crash is 3 % of them,
// and their mean error is a noisy estimate of the full test's (its spread on trained
// policies: docs/results.md, "Time to a flying policy", session 18), so it stops a policy
// only well beyond the bar's error or with more than one crash in 32.
constexpr double kHoverScreenErrorFactor = 1.5;
constexpr double kHoverScreenSurvivalFactor = 4;  // times the bar's allowed crash fraction
}  // namespace

bool meets_flight_bar(const EvaluationResult& episodes, const HoverResult& hover, const FlightBar& bar) {
  return episodes.length_mean >= bar.min_episode_length_mean && hover.episodes > 0 &&
         hover.survival >= bar.min_hover_survival && hover.position_error_xy_m <= bar.max_hover_error_xy_m;
}

bool passes_flight_screen(const EvaluationResult& curve, const FlightBar& bar) {
  return curve.length_mean >= bar.min_episode_length_mean - kScreenMargin;
}

bool passes_hover_screen(const HoverResult& screen, const FlightBar& bar) {
  return screen.episodes > 0 &&
         screen.survival >= 1 - kHoverScreenSurvivalFactor * (1 - bar.min_hover_survival) &&
         screen.position_error_xy_m <= kHoverScreenErrorFactor * bar.max_hover_error_xy_m;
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
      screen_(actor_, model_, mdp_, std::min(episodes, kHoverScreenEpisodes), seed + 2, kHoverTestSteps, helper),
      evaluation_(actor_, model_, mdp_, episodes, seed, helper) {}

FlightCheck::~FlightCheck() = default;

bool FlightCheck::done() const { return screened_out_ || episodes_missed_ || (hover_ && hover_->done()); }

bool FlightCheck::advance(int steps) {
  if (done()) return true;
  if (!screen_.done()) {
    screen_.advance(steps);
    if (!screen_.done()) return false;
    screened_out_ = !passes_hover_screen(screen_.result(), bar_);
    return screened_out_;
  }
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
  if (screen_.done()) r.screen = screen_.result();
  if (!screened_out_) r.episodes = evaluation_.result();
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
  nlohmann::json j = {{"flies", r.flies}};
  if (r.episodes.episodes > 0) j["episode_length_mean"] = r.episodes.length_mean;
  if (r.hover.episodes > 0) {
    j["hover_survival"] = r.hover.survival;
    j["hover_position_error_xy_m"] = r.hover.position_error_xy_m;
  }
  if (r.episodes.episodes == 0 && r.screen.episodes > 0)
    j["screen"] = {{"hover_episodes", r.screen.episodes},
                   {"hover_survival", r.screen.survival},
                   {"hover_position_error_xy_m", r.screen.position_error_xy_m}};
  return j;
}

}  // namespace rotorlab

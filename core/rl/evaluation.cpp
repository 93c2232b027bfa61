#include "core/rl/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/mdp/batch_environment.hpp"

namespace rotorlab {

nlohmann::json evaluation_to_json(const EvaluationResult& r) {
  return {{"episodes", r.episodes},
          {"episode_length_mean", r.length_mean},
          {"episode_length_std", r.length_std},
          {"return_mean", r.return_mean},
          {"return_std", r.return_std}};
}

namespace {
// Evaluations fly whole episodes: a recipe's short training episodes are for training only.
MdpConfig whole_episodes(MdpConfig mdp) {
  mdp.short_episode_steps = 0;
  return mdp;
}
}  // namespace

// `episodes` environments flown by the deterministic policy until each has ended once.
// The lanes are flown in two parts when a helper thread is given (one on it, one here):
// each part acts for its own lanes with its own network workspace, steps them and builds
// their next observations; then the batch restarts the finished in lane order, so the
// numbers are the same with or without the helper.
struct PolicyFlight {
  struct Part {
    int begin, end;
    nn::MlpWorkspace<float> workspace;
  };
  BatchEnvironment batch;
  WorkerThread* helper;
  std::vector<Part> parts;
  std::vector<float> actions;
  std::vector<uint8_t> alive;  // not ended before the current step
  int episodes, remaining, t = 0;

  PolicyFlight(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int n, uint64_t seed,
               WorkerThread* helper_thread)
      : batch(model, mdp, n, seed, 7),
        helper(helper_thread && helper_thread->enabled() ? helper_thread : nullptr),
        actions(4 * static_cast<size_t>(batch.width())),
        alive(static_cast<size_t>(batch.width()), 1),
        episodes(n),
        remaining(n) {
    const int width = batch.width(), block = BatchEnvironment::kLaneBlock;
    const int split = helper ? (width / 2 + block - 1) / block * block : width;
    parts.push_back({0, split, nn::MlpWorkspace<float>(actor, split)});
    if (split < width) parts.push_back({split, width, nn::MlpWorkspace<float>(actor, width - split)});
    else helper = nullptr;  // one part: nothing to share
  }

  // The policy's actions for the part's lanes, their dynamics, and per_step for those
  // of them that are episodes.
  template <class PerStep>
  void act_and_step(const nn::Mlp<float>& actor, const RewardWeights& weights, Part& part, PerStep& per_step) {
    using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const int dim = batch.actor_observation_dim(), width = batch.width(), n = part.end - part.begin;
    // The batch stores observations feature-major: the network reads the part's lanes
    // there as the transposed batch (a copy into columns would cost as much as the product).
    const Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>> lanes(batch.observation() + part.begin, n, dim,
                                                                           Eigen::OuterStride<>(width));
    Eigen::Map<RowMajor>(actions.data(), 4, width).middleCols(part.begin, n) =
        actor.forward_transposed(lanes, part.workspace);
    batch.step_lanes(actions.data(), weights, part.begin, part.end);
    per_step(batch, alive, part.begin, std::min(part.end, episodes));
  }

  // Up to `steps` more steps (at most `limit` in all), calling per_step(batch, alive,
  // begin, end) after each for the lanes [begin, end) of a part, alive[i] still true for
  // episodes that had not ended before that step. It runs on the part's thread, before
  // the finished environments restart.
  template <class PerStep>
  void fly(const nn::Mlp<float>& actor, const MdpConfig& mdp, int steps, int limit, PerStep&& per_step) {
    struct Task {
      PolicyFlight* flight;
      const nn::Mlp<float>* actor;
      const RewardWeights* weights;
      PerStep* per_step;
    } task{this, &actor, &mdp.reward.weights.target, &per_step};
    const auto second_part = [](void* context) {
      auto* t = static_cast<Task*>(context);
      t->flight->act_and_step(*t->actor, *t->weights, t->flight->parts[1], *t->per_step);
    };
    for (int k = 0; k < steps && t < limit && remaining > 0; ++k, ++t) {
      batch.start_step();
      if (helper) helper->start(second_part, &task);
      act_and_step(actor, mdp.reward.weights.target, parts[0], per_step);
      if (helper) helper->wait();
      for (int i = 0; i < episodes; ++i)
        if (alive[i] && (batch.terminated()[i] || batch.truncated()[i])) {
          alive[i] = 0;
          --remaining;
        }
      batch.finish_step();
    }
  }
};

PolicyEvaluation::PolicyEvaluation(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                   int episodes, uint64_t seed, WorkerThread* helper)
    : actor_(actor),
      mdp_(whole_episodes(mdp)),
      flight_(std::make_unique<PolicyFlight>(actor_, model, mdp_, episodes, seed, helper)),
      length_(static_cast<size_t>(episodes), 0),
      total_(static_cast<size_t>(episodes), 0) {}

PolicyEvaluation::~PolicyEvaluation() = default;

bool PolicyEvaluation::done() const { return flight_->remaining == 0 || flight_->t >= mdp_.episode_steps; }

bool PolicyEvaluation::advance(int steps) {
  flight_->fly(actor_, mdp_, steps, mdp_.episode_steps, [&](const BatchEnvironment& b, const std::vector<uint8_t>& alive,
                                                           int begin, int end) {
    for (int i = begin; i < end; ++i)
      if (alive[i]) {
        length_[i] += 1;
        total_[i] += b.reward()[i];
      }
  });
  return done();
}

EvaluationResult PolicyEvaluation::result() const {
  const int n = flight_->episodes;
  EvaluationResult r;
  r.episodes = n;
  for (int i = 0; i < n; ++i) {
    r.length_mean += length_[i] / n;
    r.return_mean += total_[i] / n;
  }
  for (int i = 0; i < n; ++i) {
    r.length_std += (length_[i] - r.length_mean) * (length_[i] - r.length_mean) / n;
    r.return_std += (total_[i] - r.return_mean) * (total_[i] - r.return_mean) / n;
  }
  r.length_std = std::sqrt(r.length_std);
  r.return_std = std::sqrt(r.return_std);
  return r;
}

EvaluationResult evaluate_policy(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                 int episodes, uint64_t seed, WorkerThread* helper) {
  PolicyEvaluation evaluation(actor, model, mdp, episodes, seed, helper);
  evaluation.advance(mdp.episode_steps);
  return evaluation.result();
}

namespace {
MdpConfig hover_flight(const MdpConfig& mdp, int steps) {
  MdpConfig hover = whole_episodes(mdp);
  hover.guidance = 1;  // every start level at the origin
  hover.episode_steps = steps;
  return hover;
}
}  // namespace

HoverTest::HoverTest(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                     uint64_t seed, int steps, WorkerThread* helper)
    : actor_(actor),
      mdp_(hover_flight(mdp, steps)),
      steps_(steps),
      flight_(std::make_unique<PolicyFlight>(actor_, model, mdp_, episodes, seed, helper)),
      error_(static_cast<size_t>(episodes), 0),
      error_xy_(static_cast<size_t>(episodes), 0),
      samples_(static_cast<size_t>(episodes), 0),
      crashed_(static_cast<size_t>(episodes), 0) {}

HoverTest::~HoverTest() = default;

bool HoverTest::done() const { return flight_->remaining == 0 || flight_->t >= steps_; }

bool HoverTest::advance(int steps) {
  flight_->fly(actor_, mdp_, steps, steps_, [&](const BatchEnvironment& b, const std::vector<uint8_t>& alive,
                                               int begin, int end) {
    const int t = flight_->t + 1;  // steps flown, this one included
    for (int i = begin; i < end; ++i) {
      if (!alive[i]) continue;
      if (b.terminated()[i]) crashed_[i] = 1;
      // The step a flight ends on gives no sample (its state there is its last).
      if (t > steps_ / 2 && !b.terminated()[i] && !b.truncated()[i]) {
        const auto s = b.state(i);
        const float* p = s.position();
        const float xy2 = p[0] * p[0] + p[1] * p[1];
        error_[i] += std::sqrt(xy2 + p[2] * p[2]);
        error_xy_[i] += std::sqrt(xy2);
        samples_[i] += 1;
      }
    }
  });
  return done();
}

HoverResult HoverTest::result() const {
  const int episodes = flight_->episodes;
  HoverResult r;
  r.episodes = episodes;
  int survivors = 0;
  for (int i = 0; i < episodes; ++i)
    if (!crashed_[i]) {
      ++survivors;
      r.position_error_m += error_[i] / std::max(samples_[i], 1.0);
      r.position_error_xy_m += error_xy_[i] / std::max(samples_[i], 1.0);
    }
  r.survival = static_cast<double>(survivors) / episodes;
  r.position_error_m = survivors ? r.position_error_m / survivors : INFINITY;
  r.position_error_xy_m = survivors ? r.position_error_xy_m / survivors : INFINITY;
  return r;
}

HoverResult hover_test(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                       uint64_t seed, int steps, WorkerThread* helper) {
  HoverTest test(actor, model, mdp, episodes, seed, steps, helper);
  test.advance(steps);
  return test.result();
}

}  // namespace rotorlab

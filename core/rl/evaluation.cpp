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
// each part acts for its own lanes with its own network workspace and steps their
// dynamics, then the batch finishes the step in lane order, so the numbers are the same
// with or without the helper.
struct PolicyFlight {
  struct Part {
    int begin, end;
    nn::MlpWorkspace<float> workspace;
  };
  BatchEnvironment batch;
  WorkerThread* helper;
  std::vector<Part> parts;
  Eigen::MatrixXf input;
  std::vector<float> actions;
  std::vector<uint8_t> alive;  // not ended before the current step
  int episodes, remaining, t = 0;

  PolicyFlight(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int n, uint64_t seed,
               WorkerThread* helper_thread)
      : batch(model, mdp, n, seed, 7),
        helper(helper_thread && helper_thread->enabled() ? helper_thread : nullptr),
        input(mdp.actor_observation_dim(), batch.width()),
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

  // The policy's actions for the part's lanes, and their dynamics.
  void act_and_step(const nn::Mlp<float>& actor, const RewardWeights& weights, Part& part) {
    using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const int dim = static_cast<int>(input.rows()), width = batch.width(), n = part.end - part.begin;
    // The batch stores observations feature-major; the network takes one column each.
    input.middleCols(part.begin, n) = Eigen::Map<const RowMajor>(batch.observation(), dim, width).middleCols(part.begin, n);
    Eigen::Map<RowMajor>(actions.data(), 4, width).middleCols(part.begin, n) =
        actor.forward(input.middleCols(part.begin, n), part.workspace);
    batch.step_lanes(actions.data(), weights, part.begin, part.end);
  }

  // Up to `steps` more steps (at most `limit` in all), calling per_step(batch, alive)
  // after each, alive[i] still true for episodes that had not ended before that step.
  template <class PerStep>
  void fly(const nn::Mlp<float>& actor, const MdpConfig& mdp, int steps, int limit, PerStep&& per_step) {
    struct Task {
      PolicyFlight* flight;
      const nn::Mlp<float>* actor;
      const RewardWeights* weights;
    } task{this, &actor, &mdp.reward.weights.target};
    const auto second_part = [](void* context) {
      auto* t = static_cast<Task*>(context);
      t->flight->act_and_step(*t->actor, *t->weights, t->flight->parts[1]);
    };
    for (int k = 0; k < steps && t < limit && remaining > 0; ++k, ++t) {
      if (helper) helper->start(second_part, &task);
      act_and_step(actor, mdp.reward.weights.target, parts[0]);
      if (helper) helper->wait();
      batch.finish_step(actions.data());
      per_step(batch, alive);
      for (int i = 0; i < episodes; ++i)
        if (alive[i] && (batch.terminated()[i] || batch.truncated()[i])) {
          alive[i] = 0;
          --remaining;
        }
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
  flight_->fly(actor_, mdp_, steps, mdp_.episode_steps, [&](const BatchEnvironment& b, const std::vector<uint8_t>& alive) {
    for (int i = 0; i < flight_->episodes; ++i)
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
  const int episodes = flight_->episodes;
  flight_->fly(actor_, mdp_, steps, steps_, [&](const BatchEnvironment& b, const std::vector<uint8_t>& alive) {
    const int t = flight_->t + 1;  // steps flown, this one included
    for (int i = 0; i < episodes; ++i) {
      if (!alive[i]) continue;
      if (b.terminated()[i]) crashed_[i] = 1;
      // A finished environment has already been restarted: its state is a new episode's.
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

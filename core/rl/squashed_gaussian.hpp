#pragma once
// SAC's policy distribution: a Gaussian per action, squashed by tanh into [-1, 1]. The
// actor's network gives 2|A| outputs per sample, the means and the raw log standard
// deviations x, bounded smoothly to log_std = min + (max - min) (tanh(x) + 1) / 2. With
// fixed standard-normal noise eps (the reparametrisation):
//   u = mean + exp(log_std) eps,   a = tanh(u),
//   log pi(a) = sum_i [ -eps_i^2 / 2 - log_std_i - log(2 pi) / 2 - log(1 - a_i^2 + 1e-6) ],
// and back from dL/da and dL/d(log pi) to dL/d(outputs), as the actor's update needs.
// One column per sample; rows 0..|A|-1 the means, |A|..2|A|-1 the raw log stds.
#include <Eigen/Core>
#include <cmath>

namespace rotorlab::squashed_gaussian {

// Keeps 1 - a^2 away from zero where tanh saturates (the papers' constant).
constexpr float kSquashEpsilon = 1e-6f;

struct Bounds {
  float log_std_min, log_std_max;
  float log_std(float raw) const { return log_std_min + 0.5f * (log_std_max - log_std_min) * (std::tanh(raw) + 1.0f); }
  // d log_std / d raw
  float slope(float raw) const {
    const float t = std::tanh(raw);
    return 0.5f * (log_std_max - log_std_min) * (1.0f - t * t);
  }
};

// Actions (|A| x n) and their log-probabilities (n) from the outputs and the noise.
template <class Outputs, class Noise, class Actions, class LogProbs>
void sample(const Outputs& out, const Noise& eps, const Bounds& b, Actions&& actions, LogProbs&& log_prob) {
  const int dim = static_cast<int>(eps.rows());
  const float half_log_2pi = 0.5f * std::log(2.0f * static_cast<float>(M_PI));
  for (int k = 0; k < eps.cols(); ++k) {
    float lp = 0;
    for (int i = 0; i < dim; ++i) {
      const float log_std = b.log_std(out(dim + i, k));
      const float a = std::tanh(out(i, k) + std::exp(log_std) * eps(i, k));
      actions(i, k) = a;
      lp += -0.5f * eps(i, k) * eps(i, k) - log_std - half_log_2pi - std::log(1.0f - a * a + kSquashEpsilon);
    }
    log_prob[k] = lp;
  }
}

// dL/d(outputs) (2|A| x n) for a loss L of the sampled actions and log-probabilities, given
// dL/da (|A| x n) and dL/d(log pi) (n), at the actions `sample` gave for the same noise.
template <class Outputs, class Noise, class Actions, class DActions, class DLogProb, class DOutputs>
void backward(const Outputs& out, const Noise& eps, const Bounds& b, const Actions& actions, const DActions& d_actions,
              const DLogProb& d_log_prob, DOutputs&& d_out) {
  const int dim = static_cast<int>(eps.rows());
  for (int k = 0; k < eps.cols(); ++k)
    for (int i = 0; i < dim; ++i) {
      const float a = actions(i, k), one_minus = 1.0f - a * a;
      // Through a = tanh(u): da/du = 1 - a^2; log pi's squash term: d/du -log(1 - a^2 + e).
      const float d_u = d_actions(i, k) * one_minus + d_log_prob[k] * 2.0f * a * one_minus / (one_minus + kSquashEpsilon);
      const float raw = out(dim + i, k), log_std = b.log_std(raw);
      d_out(i, k) = d_u;
      // u's noise term exp(log_std) eps, and log pi's -log_std.
      d_out(dim + i, k) = (d_u * std::exp(log_std) * eps(i, k) - d_log_prob[k]) * b.slope(raw);
    }
}

}  // namespace rotorlab::squashed_gaussian

#include "wasm/evaluation_job.hpp"

#include <cmath>

namespace rotorlab::web {

EvaluationJob::EvaluationJob(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                             int episodes, uint64_t seed)
    : actor_(actor),
      mdp_(mdp),
      episodes_(episodes),
      batch_(model, mdp, episodes, seed, 7),
      workspace_(actor_, batch_.width()),
      input_(mdp.actor_observation_dim(), batch_.width()),
      actions_(4 * static_cast<size_t>(batch_.width())),
      alive_(static_cast<size_t>(batch_.width()), 1),
      length_(static_cast<size_t>(episodes), 0),
      total_(static_cast<size_t>(episodes), 0),
      remaining_(episodes) {}

bool EvaluationJob::advance(int steps) {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int dim = mdp_.actor_observation_dim(), width = batch_.width();
  for (int k = 0; k < steps && !done(); ++k, ++t_) {
    input_ = Eigen::Map<const RowMajor>(batch_.observation(), dim, width);
    Eigen::Map<RowMajor>(actions_.data(), 4, width) = actor_.forward(input_, workspace_);
    batch_.step(actions_.data(), mdp_.reward_weights.target);
    for (int i = 0; i < episodes_; ++i)
      if (alive_[i]) {
        length_[i] += 1;
        total_[i] += batch_.reward()[i];
      }
    for (int i = 0; i < episodes_; ++i)
      if (alive_[i] && (batch_.terminated()[i] || batch_.truncated()[i])) {
        alive_[i] = 0;
        --remaining_;
      }
  }
  return done();
}

EvaluationResult EvaluationJob::result() const {
  EvaluationResult r;
  const int n = episodes_;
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

}  // namespace rotorlab::web

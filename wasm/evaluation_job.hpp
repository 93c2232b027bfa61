#pragma once
// evaluate_policy (core/rl/evaluation.hpp) cut into pieces: the same batch, the same
// steps, the same sums, so the result is the same number for number, but advance(n)
// flies only n steps at a time. The worker interleaves these pieces with training so it
// answers the page within its time slice; the job owns a copy of the actor, so training
// may go on while the snapshot is evaluated.
#include <cstdint>
#include <vector>

#include "core/batch_environment.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/evaluation.hpp"

namespace rotorlab::web {

class EvaluationJob {
 public:
  EvaluationJob(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                uint64_t seed);

  // Flies up to `steps` more steps of the batch; true once every episode has ended.
  bool advance(int steps);
  bool done() const { return remaining_ == 0 || t_ >= mdp_.episode_steps; }
  EvaluationResult result() const;

 private:
  nn::Mlp<float> actor_;
  MdpConfig mdp_;
  int episodes_;
  BatchEnvironment batch_;
  nn::MlpWorkspace<float> workspace_;
  Eigen::MatrixXf input_;
  std::vector<float> actions_;
  std::vector<uint8_t> alive_;
  std::vector<double> length_, total_;
  int remaining_;
  int t_ = 0;
};

}  // namespace rotorlab::web

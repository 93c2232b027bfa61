#pragma once
// What TD3 and SAC implement alike of the Trainer interface, on the experience they share
// (experience.hpp): the configuration, the step, model, curriculum and observation, the
// timing and work counts, the helper thread; and how a network or an optimiser becomes a
// checkpoint section. Each algorithm adds its networks, its acting and its learning.
#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/experience.hpp"
#include "core/rl/trainer.hpp"
#include "core/rl/worker_thread.hpp"

namespace rotorlab {

class OffPolicyTrainer : public Trainer {
 public:
  int64_t step() const override { return experience_.step(); }
  const TrainingConfig& config() const override { return config_; }
  const QuadrotorModel& model() const override { return experience_.environment().model(); }
  const Curriculum& curriculum() const override { return experience_.curriculum(); }
  const std::vector<float>& observation() const override { return experience_.observation(); }
  const TrainingTiming& timing() const override { return timing_; }
  const TrainingWork& work() const override { return work_; }
  WorkerThread& helper() override { return worker_; }

 protected:
  explicit OffPolicyTrainer(const TrainingConfig& config)
      : config_(config), experience_(config_), worker_(config.threads == 2) {}

  // The actor's and the critics' shape: two hidden layers of `hidden` units.
  static nn::Mlp<float> make_network(int inputs, int hidden, int outputs, nn::Activation activation,
                                     nn::Activation output, Rng& rng) {
    nn::Mlp<float> net({inputs, hidden, hidden, outputs}, activation, output);
    auto uniform = [&rng] { return rng.uniform(); };
    net.init(uniform);
    return net;
  }

  // A network's parameters, or an optimiser's moments and step count, as one section.
  static void visit_network(const StateVisitor& visit, nn::Mlp<float>& net, const char* section) {
    net.for_each_parameter([&](auto values, nn::ParameterKind) { visit(section, values.data(), values.size() * sizeof(float)); });
  }
  static void visit_optimizer(const StateVisitor& visit, nn::Adam<float>& adam, const char* section) {
    adam.state().for_each_tensor([&](auto values, nn::ParameterKind) { visit(section, values.data(), values.size() * sizeof(float)); });
    visit(section, &adam.state().step, sizeof adam.state().step);
  }

  TrainingConfig config_;
  Experience experience_;
  WorkerThread worker_;
  TrainingTiming timing_;
  TrainingWork work_;
};

}  // namespace rotorlab

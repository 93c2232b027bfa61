#include "core/rl/policy_export.hpp"

#include <algorithm>
#include <cmath>

namespace rotorlab {

PolicyHeaderInfo policy_header_info(const Trainer& trainer) { return policy_header_info(trainer, trainer.policy(), trainer.step()); }

PolicyHeaderInfo policy_header_info(const Trainer& trainer, const nn::Mlp<float>& actor, int64_t steps) {
  PolicyHeaderInfo info;
  const MdpConfig& mdp = trainer.mdp();
  info.observation_dim = mdp.actor_observation_dim();
  info.action_dim = MdpConfig::action_dim();
  info.action_history = mdp.action_history;
  // Bounded before the cast, so a tiny step gives a rate the header refuses, not overflow.
  info.control_hz = static_cast<int>(std::lround(std::min(1.0 / trainer.model().dt, 1e9)));
  info.seed = trainer.seed();
  info.steps = steps;
  info.algorithm = algorithm_name(trainer.config().algorithm);
  info.airframe = trainer.model().name;
  info.rpm_min = static_cast<float>(trainer.model().rpm_min);
  info.rpm_max = static_cast<float>(trainer.model().rpm_max);
  if (mdp.position_integral()) {
    info.position_integral_gain = mdp.position_integral_gain;
    info.position_integral_limit = mdp.position_integral_limit;
  }
  info.activation = trainer.config().activation == nn::Activation::tanh ? PolicyActivation::tanh : PolicyActivation::fast_tanh;
  for (int l = 0; l < actor.layer_count(); ++l) {
    const auto& layer = actor.layer(l);
    PolicyHeaderLayer out;
    out.inputs = static_cast<int>(layer.input_size());
    out.outputs = static_cast<int>(layer.output_size());
    out.weight.resize(static_cast<size_t>(out.inputs) * out.outputs);
    Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out.weight.data(), out.outputs,
                                                                                      out.inputs) = layer.weight;
    out.bias.assign(layer.bias.data(), layer.bias.data() + out.outputs);
    info.layers.push_back(std::move(out));
  }
  info.test_observation = trainer.observation();
  info.test_action.resize(4);
  nn::MlpWorkspace<float> workspace(actor, 1);
  const Eigen::Map<const Eigen::MatrixXf> input(info.test_observation.data(), mdp.actor_observation_dim(), 1);
  Eigen::Map<Eigen::MatrixXf>(info.test_action.data(), 4, 1) = actor.forward(input, workspace);
  return info;
}

std::string export_policy_header(const Trainer& trainer) { return write_policy_header(policy_header_info(trainer)); }

nn::Mlp<float> actor_from_header(const PolicyHeaderInfo& info) {
  std::vector<int> sizes = {info.layers.front().inputs};
  for (const auto& layer : info.layers) sizes.push_back(layer.outputs);
  const nn::Activation act = info.activation == PolicyActivation::tanh ? nn::Activation::tanh : nn::Activation::fast_tanh;
  nn::Mlp<float> actor(sizes, act, act);
  for (size_t l = 0; l < info.layers.size(); ++l) {
    const PolicyHeaderLayer& in = info.layers[l];
    auto& layer = actor.layer(static_cast<int>(l));
    layer.weight = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        in.weight.data(), in.outputs, in.inputs);
    layer.bias = Eigen::Map<const Eigen::VectorXf>(in.bias.data(), in.outputs);
  }
  return actor;
}

}  // namespace rotorlab

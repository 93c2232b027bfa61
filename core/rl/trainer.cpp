#include "core/rl/trainer.hpp"

#include "core/rl/sac.hpp"
#include "core/rl/td3.hpp"

namespace rotorlab {

bool all_finite(const nn::Mlp<float>& net) {
  bool finite = true;
  net.for_each_parameter([&](const auto& values, nn::ParameterKind) { finite = finite && values.allFinite(); });
  return finite;
}

std::unique_ptr<Trainer> make_trainer(const TrainingConfig& config) {
  switch (config.algorithm) {
    case Algorithm::sac: return std::make_unique<Sac>(config);
    case Algorithm::td3: break;
  }
  return std::make_unique<Td3>(config);
}

}  // namespace rotorlab

#pragma once
// Domain randomisation (MdpConfig::randomisation): per episode, the airframe's parameters
// are multiplied by factors drawn around 1, and the episode flies that model. The same
// draws, with one spread for every parameter, make the perturbed models of
// `rotorlab eval --perturb` (perturbed_model). Nothing here allocates: an environment
// redraws its model in place at every reset.
#include <array>

#include "core/mdp/mdp_config.hpp"
#include "core/sim/quadrotor_model.hpp"
#include "core/util/random.hpp"

namespace rotorlab {

// One factor per randomised parameter, in the order of kRandomisedFactors (mdp_config.hpp):
// mass, inertia x, y, z, thrust curve, torque constant, motor time constant, rotor positions.
using ModelFactors = std::array<float, kRandomisedFactors>;

// The spreads as one array in the same order.
ModelFactors randomisation_spreads(const RandomisationConfig& r);
// Factors uniform in [1 - spread, 1 + spread]; no draw for a spread of 0 (factor 1), so a
// configuration without randomisation consumes no random numbers.
ModelFactors draw_model_factors(const ModelFactors& spreads, Rng& rng);
// `nominal` with the factors applied, written into `out`'s numbers (its name and source
// untouched, so this allocates nothing). The inertia is scaled as S J S with
// S = diag(sqrt(factor)), which keeps it symmetric positive definite and scales a diagonal
// inertia's entries by their factors.
void apply_model_factors(const QuadrotorModel& nominal, const ModelFactors& factors, QuadrotorModel& out);
// What the critic sees of a draw: (factor - 1) / spread per parameter, in [-1, 1], 0 where
// the parameter is not randomised.
void write_model_factors(const ModelFactors& spreads, const ModelFactors& factors, float* out);

// `nominal` with every parameter perturbed by relative spread `spread`, drawn from `rng`.
QuadrotorModel perturbed_model(const QuadrotorModel& nominal, float spread, Rng& rng);

}  // namespace rotorlab

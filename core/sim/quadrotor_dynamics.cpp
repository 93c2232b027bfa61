#include "core/sim/quadrotor_dynamics.hpp"

namespace rotorlab {

template void rk4_step<float, float>(const DynamicsConstants<float>&, QuadrotorState<float>&, const float*,
                                     const Disturbance<float>&, float);

}  // namespace rotorlab

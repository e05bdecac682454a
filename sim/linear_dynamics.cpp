#include "sim/linear_dynamics.h"

namespace granwave {

void start_linear_dynamics(ResponseEngine& engine, const StaticSolution& network) {
  // The engine's linear mode is the forces K u − f over the solve's network, for any u: loaded at
  // u = 0 (the reference), it is the start of the linearised transient.
  StaticSolution at_rest;
  at_rest.dropped = network.dropped;
  const std::size_t n = engine.reference().size();
  at_rest.ux.assign(n, 0.0);
  at_rest.uy.assign(n, 0.0);
  at_rest.theta.assign(n, 0.0);
  engine.set_linear_response(at_rest);
}

}  // namespace granwave

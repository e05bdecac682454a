#pragma once
/// The linearised dynamics about the reference state (run.method = "linear", DESIGN §3):
///   M ü = f − K u − γ M u̇   (and the same for rotations, with γ_r and the inertia),
/// K the stiffness of the static solve (sim/stiffness.h: Hertz k_n, the −f/r term of the turning
/// normal, sticking Mindlin springs; rattlers out), fixed for the whole run. A transient without
/// nonlinearity: no contact opens, closes or slides, the contact dashpot is not applied, and the
/// response per unit force is the same for every f. Integrated by the response engine's own
/// damped velocity Verlet (same timestep, same global damping), so it is recorded like any run;
/// its t → ∞ limit is exactly the static solution K u = f.
#include "sim/response.h"
#include "sim/static_solve.h"

namespace granwave {

/// Puts `engine` at rest at u = 0 with the forces of the linear network of `network` (a static
/// solve of the same reference and force), from then on evaluated to first order in u: the next
/// steps integrate the equation above. The displacement in `network` is not used.
void start_linear_dynamics(ResponseEngine& engine, const StaticSolution& network);

}  // namespace granwave

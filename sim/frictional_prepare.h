#pragma once
/// Preparation of frictional packings (packing.friction = μ_prep > 0): the frictional isostatic
/// point. Compressed with the tangential springs on, a packing jams at a lower φ and Z than
/// without friction, Z → 3 (= d + 1 for discs with rotations) as μ_prep → ∞ in 2D, against 4
/// (= 2d) at μ_prep = 0. The springs are part of the equilibrium: forces and torques balance, and
/// the spring state is the packing's (Packing::springs).
#include "sim/engine.h"
#include "sim/prepare.h"
#include "sim/relax.h"

namespace granwave {

/// Largest |net force| and |net torque| / R over the mobile grains [N], at the engine's state.
double max_frictional_residual(const Engine& e);

/// FIRE (Bitzek et al., PRL 97, 170201, 2006) on the frictional dynamics: the engine's velocity
/// Verlet with friction advances the springs by the slip of each step, FIRE mixes the velocities
/// (ω R with v, τ / R with F) and stops them when the power turns negative. Not a minimiser of an
/// energy (friction dissipates and makes the path matter): a quench. Stops when
/// max_frictional_residual < force_tol [N] or after max_steps; no grain moves more than max_move [m]
/// a step.
RelaxResult relax_frictional_fire(Engine& e, double force_tol, long max_steps, double max_move);

/// Quasi-static Newton at fixed box on forces and torques: (K + λ diag K) u = (F, τ), K the sticking
/// stiffness with rotations (sim/stiffness.h), the springs advanced by each step's slip and capped
/// by Coulomb (as one step of the dynamics would), a step kept if it lowers Σ F² + (τ/R)².
/// Contacts at the cap make it converge linearly instead of quadratically.
RelaxResult relax_frictional_newton(Engine& e, double force_tol, int max_iterations);

/// The frictional preparation: a frictionless relaxed gas at φ = 0.70 (below any jamming point),
/// then friction on and affine compression steps of packing.fraction_step, each quenched with
/// frictional FIRE, until the packing jams; a pressure servo on p^{2/3} (the Hertz scaling) with
/// affine steps, FIRE far from the target and Newton near it, until |p − p_t| < pressure_tolerance
/// p_t and the force and torque residuals are below force_tolerance ⟨f⟩ (or the round-off floor);
/// walls frozen, grains in spatial order, springs kept. Tiling is refused (a spring state does not
/// tile without its periodic images). Called by prepare_packing when spec.friction > 0.
Packing prepare_frictional_packing(const PackingSpec& spec, const Material& material, const ProgressFn& progress = {});

}  // namespace granwave

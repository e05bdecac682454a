#pragma once
/// Relaxation to mechanical equilibrium: FIRE at fixed box to get near, Newton on the enthalpy
/// (grains and box) to finish at a pressure.
#include <functional>
#include <string>

#include "sim/engine.h"

namespace granwave {

/// Outcome of a relaxation.
struct RelaxResult {
  bool converged = false;
  long iterations = 0;        ///< FIRE steps or Newton iterations
  double max_residual = 0.0;  ///< largest |net force| on a mobile grain at the end [N]
};

/// FIRE 2.0 (Guénolé et al., Comput. Mater. Sci. 175, 109584, 2020; after Bitzek et al., PRL 97,
/// 170201, 2006) on the frictionless energy, semi-implicit Euler at fixed box. Stops when
/// max |F| < force_tol [N] or after max_steps. The step is capped so that no grain moves more
/// than max_move [m] per step.
RelaxResult relax_fire(Engine& e, double force_tol, long max_steps, double max_move,
                       const std::function<void(long, double)>& progress = {});

/// The 2D bulk modulus B = −A dp/dA [N/m] of the packing as it is, the grains relaxing
/// non-affinely with the contact network fixed (the Schur complement of relax_enthalpy's bordered
/// Hessian): the pressure servo's slope, dp/dφ = B / φ.
double relaxed_bulk_modulus(const Engine& e);

/// Newton on the enthalpy H = U + P·A of a periodic box: the grains and the box size (isotropic
/// strain ε, positions and box scaled by 1 + ε) relax together, so the pressure servo and the
/// force balance converge quadratically in one loop. The Hessian is K (sim/stiffness.h) bordered
/// by the affine column Ξ = −∂F/∂ε and ∂²H/∂ε² = Σ k_n r² + 2PA; one factorisation of K per step
/// (its symbolic analysis reused while the contact set stays), the border by a Schur complement.
/// A Levenberg shift keeps the solve defined with rattlers and the two translation modes; a
/// backtracking line search on the gradient or the enthalpy globalises it. Reaches round-off once
/// the contact set has settled. Stops when max |F| < force_tol [N] and |p − P| < pressure_tol·P
/// (`pressure` is P [N/m]), or early, not converged, when the residual stalls.
RelaxResult relax_enthalpy(Engine& e, double pressure, double force_tol, double pressure_tol, int max_iterations);

}  // namespace granwave

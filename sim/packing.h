#pragma once
/// A prepared packing and its statistics: what prepare writes, run and the readers take.
#include <cstdint>
#include <optional>
#include <vector>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/grains.h"
#include "sim/spring_state.h"

namespace granwave {

/// Statistics of a packing (DESIGN §5 `/stats`). One definition of a contact throughout: a
/// force-bearing pair of the packing as it is (walls frozen: at least one grain mobile), the
/// pairs of `/contacts` in packing.h5; ⟨f⟩ is their mean, and the point force of `run` is scaled
/// by it.
struct PackingStats {
  double phi = 0.0;                ///< packing fraction (disc area / box area) [1]
  double z = 0.0;                  ///< mean coordination of non-rattler mobile grains [1]
  double z_all = 0.0;              ///< mean coordination over all mobile grains [1]
  int rattlers = 0;                ///< grains excluded from z (iteratively, < min contacts)
  int contacts = 0;                ///< force-bearing contacts
  double pressure = 0.0;           ///< virial pressure of the pairs [N/m] (prepare: of the periodic
                                   ///< cell, before the walls drop the wall–wall pairs)
  double mean_force = 0.0;         ///< ⟨f⟩ over the force-bearing contacts [N]
  double max_residual = 0.0;       ///< largest |net force| on a mobile grain [N]
  double max_residual_rel = 0.0;   ///< max_residual / ⟨f⟩ [1]
  double max_torque_residual_rel = 0.0;  ///< largest |net torque| / R on a mobile grain, over ⟨f⟩ [1]
  double friction = 0.0;           ///< μ_prep the packing was compressed with [1] (0: frictionless)
  double sliding_fraction = 0.0;   ///< contacts at the Coulomb cap |f_t| = μ_prep f_n, of all [1]
  double wall_seconds = 0.0;       ///< time the preparation took [s]
  double gas_seconds = 0.0;        ///< of which placing the gas and building the engine [s]
  double compress_seconds = 0.0;   ///< FIRE at fixed boxes until the first jammed state [s]
  double servo_seconds = 0.0;      ///< affine steps in φ with FIRE, far from the target pressure [s]
  double newton_seconds = 0.0;     ///< Newton on the enthalpy: pressure and force balance [s]
  int outer_iterations = 0;        ///< servo iterations used
  // The work of each phase, in steps: unlike the seconds, the same on a loaded machine.
  int compress_fire_steps = 0;     ///< FIRE steps of the compression phase
  int servo_fire_steps = 0;        ///< FIRE steps of the servo phase
  int newton_iterations = 0;       ///< enthalpy-Newton iterations (each one factorisation or more)
};

/// A prepared packing: grains at rest, box, and its statistics.
struct Packing {
  Grains grains;
  Box box;
  PackingStats stats;
  std::vector<std::uint8_t> rattler;  ///< 1 for rattlers
  std::optional<Material> material;   ///< G, ν, ρ it was prepared with, when the file says (packing.h5)
  std::vector<TangentialSpring> springs;  ///< the contacts' tangential springs (frictional preparation;
                                          ///< empty: frictionless, every f_t = 0)
};

}  // namespace granwave

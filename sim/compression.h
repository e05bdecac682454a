#pragma once
/// The steps of a preparation that act on the whole box, shared by the frictionless
/// (sim/prepare.cpp) and frictional (sim/frictional_prepare.cpp) preparations.
#include "sim/box.h"
#include "sim/engine.h"
#include "sim/grains.h"
#include "sim/prepare.h"
#include "sim/random.h"

#include <vector>

namespace granwave {

/// The gas's radii [m]: half spec.radius_small, half spec.radius_large, in a random order
/// (Fisher–Yates with rng).
std::vector<double> bidisperse_radii(const PackingSpec& spec, Random& rng);

/// Area fraction φ of the grains in the box [1].
double packing_fraction(const Grains& g, const Box& box);

/// Affine rescaling of positions and box to the packing fraction phi [1], then the forces: an
/// isotropic strain moves every contact along its normal, so tangential springs stay as they are.
void compress_to(Engine& e, double phi);

/// Relative precision of a contact force from positions rounded to ε·L (L the box size):
/// δw = 2 ε L over a contact of half overlap w, so δf/f = 1.5 δw/w [1]; 0 without contacts.
double round_off_floor(const Engine& e);

}  // namespace granwave

#pragma once
/// The modes stage: the elastic moduli, lowest eigenmodes and density of states of a prepared
/// packing's stiffness (sim/modes.h) into <dir>/modes.h5 (io/modes_file.h).
#include <string>

#include "run/scene.h"
#include "run/stages.h"
#include "sim/modes.h"
#include "sim/packing.h"

namespace granwave {

/// A packing's stiffness as `modes` and a run that records the wave field take it: the contact
/// network of its positions for the scene's material at run.friction (tangential springs and
/// rotations when > 0), the rattlers left out (measured with packing.rattler_min_contacts into
/// `pk` when it does not carry them), K, M and the relaxed moduli of K.
struct PackingStiffness {
  ContactNetwork network;
  NetworkStiffness stiffness;
  StiffnessModuli moduli;
};
PackingStiffness packing_stiffness(const Scene& scene, Packing& pk);

/// What `modes` computes beyond the moduli.
struct ModesFlags {
  int count = 20;            ///< lowest eigenmodes [1]
  int moments = 400;         ///< Chebyshev moments of the density of states [1]
  int vectors = 10;          ///< random vectors of its trace estimate [1]
  int points = 400;          ///< frequencies it is evaluated at, 0 … ω_max [1]
  bool stiffness = false;    ///< also write K and M
  bool allow_material_change = false;  ///< a packing.h5 of another material: the scene's
};

/// modes: reads the packing (packing.h5 or .csv) and writes <dir>/modes.h5 for the scene's
/// material and run.friction (tangential springs and rotations when > 0). Prints what it found
/// unless quiet.
std::string stage_modes(const Scene& scene, const std::string& packing_path, const std::string& dir, bool quiet,
                        const ModesFlags& flags = {}, const StageOutput& output = {});

}  // namespace granwave

#pragma once
/// modes.h5 (`granwave modes`): the elastic moduli, lowest eigenmodes and density of states of a
/// packing's stiffness (sim/modes.h).
///   /                       provenance (write_provenance), description, friction (0 | 1: tangential
///                           springs and rotations), packing (the file read), position_frame
///   /moduli/c11 … c26 [N/m] the Voigt constants (ε_xx, ε_yy, γ_xy), relaxed; affine_c11 … [N/m]
///   /moduli/bulk, shear [N/m], area [m²], density [kg/m²], c_l, c_t [m/s]   (one value each)
///   /modes/omega2 (K) [rad²/s²], omega (K) [rad/s] (the dimension scale of omega2 and participation),
///                           participation (K) [1]
///   /modes/psi (K, U) [1]   mass-weighted eigenvectors over the U unknowns (unit norm)
///   /modes/grain (U) [1]    the grain of each unknown; /modes/component (U) [1]: 0 x, 1 y, 2 θ
///   /dos/omega (P) [rad/s] (dimension scale), density (P) [s/rad], error (P) [s/rad]; attrs moments, vectors, seed,
///                           omega_max [rad/s]
///   /stiffness (with --stiffness): K in compressed sparse columns, both triangles:
///                           data [N/m; N and N·m in the rotation rows], indices, indptr, mass (U)
///                           [kg; kg·m² for rotations] — scipy.sparse.csc_matrix((data, indices,
///                           indptr)) is K
#include <cstdint>
#include <string>
#include <vector>

#include "io/packing_io.h"
#include "sim/modes.h"

namespace granwave::io {

/// What modes.h5 holds.
struct ModesContent {
  StiffnessModuli moduli;
  LowestModes modes;
  std::vector<int> grain, component;  ///< per unknown
  DensityOfStates dos;
  std::uint64_t dos_seed = 0;
  bool friction = false;
  std::string packing;  ///< the packing file the modes are of
  /// K and M, written when `with_stiffness`.
  bool with_stiffness = false;
  Eigen::SparseMatrix<double> stiffness;
  Eigen::VectorXd mass;
};

/// Writes `path` (under a temporary name, renamed when complete).
void write_modes(const std::string& path, const ModesContent& m, const Provenance& provenance);
/// Reads a modes.h5 (not /stiffness); InputError naming the file if a dataset is missing or of
/// another size.
ModesContent read_modes(const std::string& path);

}  // namespace granwave::io

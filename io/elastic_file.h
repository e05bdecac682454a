#pragma once
/// elastic.h5 (`granwave elastic`): the elastic reference field of a unit point force on a grid of
/// depths × x, lengths in units of the coarse-graining cell l, stresses per unit force σ·l/f [1].
///   /                 attrs: description, parameters (the problem in words, with its modes),
///                            problem (layer | strip), walls (rough | smooth), height, width,
///                            load_width, force_height [l], nu [1], modes [1], length_unit,
///                            granwave_version, git_hash
///   /x (X) [l]        horizontal position from the force (periodic, period = width)
///   /d (D) [l]        depth below the force, d = −y (negative above it)
///   /sigma_xx, sigma_yy, sigma_xy (D, X) [1]  σ·l/f, compression positive
#include <string>
#include <vector>

namespace granwave::io {

/// What elastic.h5 holds.
struct ElasticField {
  std::vector<double> x;                       ///< [l]
  std::vector<double> depth;                   ///< [l] d = −y
  std::vector<double> sigma_xx, sigma_yy, sigma_xy;  ///< [1] per unit force, row-major depth × x
  std::string parameters;                      ///< the problem in words, e.g. "problem=layer … modes=40"
  std::string problem, walls;                  ///< layer | strip; rough | smooth
  double height = 0.0, width = 0.0;            ///< [l] H and the period L_x
  double nu = 0.0;                             ///< [1] Poisson ratio
  double load_width = 0.0;                     ///< [l] standard deviation of the Gaussian load
  double force_height = 0.0;                   ///< [l] of the force above the bottom wall (strip)
  long modes = 0;                              ///< Fourier modes summed
};

/// Writes `path` (under a temporary name, renamed when complete).
void write_elastic(const std::string& path, const ElasticField& e);
/// Reads an elastic.h5; InputError naming the file if a dataset is missing or of another size.
ElasticField read_elastic(const std::string& path);

}  // namespace granwave::io

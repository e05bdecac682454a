#pragma once
/// The wave field of a run: the displacement and velocity of the mobile grains averaged over the
/// cells of a grid of `nx` bins along the periodic x and bands of height l along y, sampled every
/// few steps while the wave runs. It is what the dispersion analysis (analysis/dispersion.h)
/// Fourier-transforms along x and t; run.h5 stores it as /wavefield (docs/formats.md).
///
/// Grid conventions (those of probes/coarse_grain.h's rows, with finer columns):
/// - bin ix (0 ≤ ix < nx) covers x − x0 ∈ [(ix − ½) w, (ix + ½) w) modulo L_x, w = L_x / nx, so
///   bin 0 is centred on the source and bin ix at x − x0 = ix·w (the upper half, ix > nx/2, is the
///   left of the source: x − x0 = (ix − nx)·w);
/// - band iy (iy_min ≤ iy < iy_min + ny) covers y − y0 ∈ [(iy − ½) l, (iy + ½) l), y upward, so
///   the depth below the source is −iy·l.
/// A grain belongs to the cell of its reference centre (the displacement is ≪ a grain, the
/// linear regime the waves are recorded in), so the assignment is made once.
#include <cstdint>
#include <vector>

#include "sim/box.h"
#include "sim/grains.h"

namespace granwave::probes {

struct WaveGrid {
  double x0 = 0.0;    ///< [m] x of the centre of bin 0 (the source)
  double y0 = 0.0;    ///< [m] y of the centre of band 0 (the source)
  double lx = 0.0;    ///< [m] period in x
  double band = 0.0;  ///< [m] band height l
  int nx = 0;         ///< bins along x
  int iy_min = 0;     ///< index of the lowest band
  int ny = 0;         ///< number of bands
  double bin() const { return lx / nx; }  ///< [m] bin width w
};

/// The components stored per cell, in this order.
enum WaveComponent : int { wave_ux = 0, wave_uy = 1, wave_vx = 2, wave_vy = 3, wave_components = 4 };

class WaveFieldBinner {
 public:
  /// Assigns every grain of `ref` (reference positions in `box`) that is not a wall grain and not
  /// excluded (`excluded[i] != 0`, e.g. rattlers; empty = none) to its cell; grains outside the
  /// bands are left out. InvalidArgument (std::invalid_argument) for an empty grid.
  WaveFieldBinner(const Grains& ref, const WaveGrid& grid, const std::vector<std::uint8_t>& excluded = {});

  /// The cell averages of (ux, uy, vx, vy) of the grains (engine order, the arrays of the
  /// response engine): out[(((iy − iy_min)·nx + ix)·4 + c] [m, m, m/s, m/s]; 0 in an empty cell.
  void bin(const std::vector<double>& ux, const std::vector<double>& uy, const std::vector<double>& vx,
           const std::vector<double>& vy, std::vector<double>& out) const;

  const WaveGrid& grid() const { return grid_; }
  /// Grains per cell, ((iy − iy_min)·nx + ix).
  const std::vector<int>& counts() const { return count_; }
  std::size_t values() const { return count_.size() * wave_components; }  ///< per sample

 private:
  WaveGrid grid_;
  std::vector<int> grain_;   // grains binned, increasing
  std::vector<int> cell_;    // their cell
  std::vector<int> count_;   // grains per cell
  std::vector<double> inv_;  // 1 / count, 0 for an empty cell
};

/// The default number of bins: L_x over the mean diameter of the mobile grains, rounded (about
/// one grain per bin and row), at least 4.
int default_wave_bins(const Grains& ref, double lx);

}  // namespace granwave::probes

#include "probes/wave_field.h"

#include <cmath>
#include <stdexcept>

namespace granwave::probes {

WaveFieldBinner::WaveFieldBinner(const Grains& ref, const WaveGrid& grid, const std::vector<std::uint8_t>& excluded)
    : grid_(grid) {
  if (grid.nx < 1 || grid.ny < 1 || !(grid.lx > 0.0) || !(grid.band > 0.0))
    throw std::invalid_argument("wave field grid: needs nx, ny >= 1 and positive L_x and band height");
  count_.assign(static_cast<std::size_t>(grid.nx) * grid.ny, 0);
  const double w = grid.bin();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (ref.is_wall[i] || (!excluded.empty() && excluded[i])) continue;
    const int iy = static_cast<int>(std::floor((ref.y[i] - grid.y0) / grid.band + 0.5));
    if (iy < grid.iy_min || iy >= grid.iy_min + grid.ny) continue;
    int ix = static_cast<int>(std::floor(Box::wrap(ref.x[i] - grid.x0 + 0.5 * w, grid.lx) / w));
    if (ix >= grid.nx) ix = grid.nx - 1;  // round-off at the seam
    const int c = (iy - grid.iy_min) * grid.nx + ix;
    grain_.push_back(static_cast<int>(i));
    cell_.push_back(c);
    ++count_[c];
  }
  inv_.resize(count_.size());
  for (std::size_t c = 0; c < count_.size(); ++c) inv_[c] = count_[c] ? 1.0 / count_[c] : 0.0;
}

void WaveFieldBinner::bin(const std::vector<double>& ux, const std::vector<double>& uy,
                          const std::vector<double>& vx, const std::vector<double>& vy,
                          std::vector<double>& out) const {
  out.assign(values(), 0.0);
  for (std::size_t k = 0; k < grain_.size(); ++k) {
    const int i = grain_[k];
    double* o = &out[static_cast<std::size_t>(cell_[k]) * wave_components];
    o[wave_ux] += ux[i];
    o[wave_uy] += uy[i];
    o[wave_vx] += vx[i];
    o[wave_vy] += vy[i];
  }
  for (std::size_t c = 0; c < count_.size(); ++c)
    for (int j = 0; j < wave_components; ++j) out[c * wave_components + j] *= inv_[c];
}

int default_wave_bins(const Grains& ref, double lx) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
    if (!ref.is_wall[i]) {
      sum += 2.0 * ref.radius[i];
      ++n;
    }
  if (n == 0) return 4;
  const int bins = static_cast<int>(std::lround(lx / (sum / n)));
  return bins < 4 ? 4 : bins;
}

}  // namespace granwave::probes

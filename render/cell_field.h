#pragma once
/// A coarse-grained field (e.g. σ_yy response) on a regular grid of cells, as plain data.
#include <cstdint>
#include <vector>

namespace granwave::render {

/// nx × ny cells of size dx × dy; cell (ix, iy) covers
/// [x0 + ix·dx, x0 + (ix+1)·dx] × [y0 + iy·dy, y0 + (iy+1)·dy].
struct CellField {
  int nx = 0, ny = 0;
  double dx = 0.0, dy = 0.0;   // [m] cell size
  double x0 = 0.0, y0 = 0.0;   // [m] lower-left corner of cell (0, 0)
  std::vector<double> values;  // row-major: values[iy * nx + ix], row iy = 0 at the bottom
  std::vector<std::uint8_t> masked;  // 1: not a measurement (e.g. a wall row); empty: none
  bool is_masked(std::size_t k) const { return k < masked.size() && masked[k] != 0; }
};

}  // namespace granwave::render

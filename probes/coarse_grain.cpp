#include "probes/coarse_grain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/errors.h"

namespace granwave::probes {
namespace {

/// Columns of a periodic grid whose outer width falls below this fraction of l are merged into
/// their neighbour: they only arise from round-off when lx/l is an odd integer.
constexpr double kSliver = 1e-6;

bool finite(double v) { return std::isfinite(v); }

/// Periodic: index M of the outermost column (columns −M..M).
int periodic_half_count(double cell, double lx) {
  const double m = std::ceil(0.5 * lx / cell - 0.5 - kSliver);
  return std::max(0, static_cast<int>(m));
}

/// The tensor a contact deposits [N·m], same layout for both contact kinds.
struct Dyad {
  double xx, yy, xy;
};
Dyad dyad_of(const ContactForce& c) {
  return {c.fx * c.bx, c.fy * c.by, 0.5 * (c.fx * c.by + c.fy * c.bx)};
}
Dyad dyad_of(const ContactDyad& c) { return {c.txx, c.tyy, c.txy}; }

/// Cell-edge geometry of a grid, derived once per call.
struct Edges {
  double l, half, lx;
  int m;  // periodic: outermost column index; unused otherwise
  bool periodic;
  explicit Edges(const CellGrid& g)
      : l(g.cell), half(0.5 * g.lx), lx(g.lx), m(-g.ix_min), periodic(g.lx > 0) {}
  double right(int c) const { return (periodic && c == m) ? half : (c + 0.5) * l; }
  double left(int c) const { return (periodic && c == -m) ? -half : (c - 0.5) * l; }
  /// x − x0 brought into [−lx/2, lx/2) when periodic.
  double local_x(double u) const {
    if (!periodic) return u;
    u -= lx * std::floor((u + half) / lx);
    if (u >= half) u -= lx;  // round-off at the seam
    if (u < -half) u = -half;
    return u;
  }
  int column(double u) const {
    const int c = static_cast<int>(std::floor(u / l + 0.5));
    return periodic ? std::clamp(c, -m, m) : c;
  }
  int row(double v) const { return static_cast<int>(std::floor(v / l + 0.5)); }
};

/// Walks the segment (xa, ya) → (xa + bx, ya + by) through the cells (Amanatides–Woo), calling
/// sink(ix, iy, fraction) for every piece of positive length. Cells may lie outside the grid.
template <class Sink>
void walk_segment(const CellGrid& g, const Edges& e, double xa, double ya, double bx, double by,
                  Sink&& sink) {
  if (!(finite(xa) && finite(ya) && finite(bx) && finite(by))) {
    throw NumericalError("coarse-graining: a contact has a non-finite position or branch vector");
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double u0 = e.local_x(xa - g.x0);
  const double v0 = ya - g.y0;
  int c = e.column(u0);
  int r = e.row(v0);
  double shift = 0.0;  // unwrapped − local x, changes by ±lx at each seam crossing
  auto next_tx = [&]() {
    if (bx > 0) return (e.right(c) + shift - u0) / bx;
    if (bx < 0) return (e.left(c) + shift - u0) / bx;
    return inf;
  };
  auto next_ty = [&]() {
    if (by > 0) return ((r + 0.5) * e.l - v0) / by;
    if (by < 0) return ((r - 0.5) * e.l - v0) / by;
    return inf;
  };
  // A straight segment crosses at most this many edges; the bound only guards against a bug.
  const double x_steps = e.periodic ? (std::abs(bx) / e.lx + 1.0) * (g.nx + 1.0)
                                    : std::abs(bx) / e.l + 1.0;
  const double limit = x_steps + std::abs(by) / e.l + 8.0;
  double t = 0.0, tx = next_tx(), ty = next_ty();
  for (double steps = 0; steps <= limit; steps += 1) {
    const double te = std::min(std::min(tx, ty), 1.0);
    if (te > t) {
      sink(c, r, te - t);
      t = te;
    }
    if (te >= 1.0) return;
    const bool step_x = tx <= te;  // both on an exact corner
    const bool step_y = ty <= te;
    if (step_x) {
      if (bx > 0) {
        if (e.periodic && c == e.m) {
          c = -e.m;
          shift += e.lx;
        } else {
          ++c;
        }
      } else {
        if (e.periodic && c == -e.m) {
          c = e.m;
          shift -= e.lx;
        } else {
          --c;
        }
      }
      tx = next_tx();
    }
    if (step_y) {
      r += by > 0 ? 1 : -1;
      ty = next_ty();
    }
  }
  throw NumericalError("coarse-graining: segment walk did not terminate");
}

void check_shape(const CellGrid& g, const StressField& f) {
  const std::size_t n = g.size();
  if (f.nx != g.nx || f.ny != g.ny || f.ix_min != g.ix_min || f.iy_min != g.iy_min ||
      f.xx.size() != n || f.yy.size() != n || f.xy.size() != n) {
    throw InputError("coarse-graining: stress field is not shaped like the grid");
  }
}

template <class C>
double accumulate_impl(const CellGrid& g, const C* contacts, std::size_t n, StressField& out) {
  check_shape(g, out);
  const Edges e(g);
  double outside = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const C& c = contacts[k];
    const Dyad d = dyad_of(c);
    walk_segment(g, e, c.xa, c.ya, c.bx, c.by, [&](int ix, int iy, double w) {
      if (!g.contains(ix, iy)) {
        outside += w;
        return;
      }
      const std::size_t i = g.index(ix, iy);
      const double s = w / g.area(ix, iy);
      out.xx[i] += s * d.xx;
      out.yy[i] += s * d.yy;
      out.xy[i] += s * d.xy;
    });
  }
  return outside;
}

void check_cell(double cell) {
  if (!(cell > 0) || !finite(cell)) {
    throw InputError("coarse-graining: cell size must be positive, got " + std::to_string(cell));
  }
}

}  // namespace

double CellGrid::column_width(int ix) const {
  const Edges e(*this);
  return e.right(ix) - e.left(ix);
}

double CellGrid::centre_x(int ix) const {
  const Edges e(*this);
  return 0.5 * (e.right(ix) + e.left(ix)) / cell;
}

CellGrid make_periodic_grid(double x0, double y0, double cell, double lx, double y_lo,
                            double y_hi) {
  check_cell(cell);
  if (!(lx > 0) || !finite(lx)) {
    throw InputError("coarse-graining: period lx must be positive, got " + std::to_string(lx));
  }
  if (!(y_hi >= y_lo) || !finite(y_lo) || !finite(y_hi) || !finite(x0) || !finite(y0)) {
    throw InputError("coarse-graining: need finite origin and y_lo <= y_hi");
  }
  CellGrid g;
  g.x0 = x0;
  g.y0 = y0;
  g.cell = cell;
  g.lx = lx;
  const int m = periodic_half_count(cell, lx);
  g.ix_min = -m;
  g.nx = 2 * m + 1;
  const int lo = static_cast<int>(std::floor((y_lo - y0) / cell + 0.5));
  const int hi = std::max(lo, static_cast<int>(std::ceil((y_hi - y0) / cell - 0.5)));
  g.iy_min = lo;
  g.ny = hi - lo + 1;
  return g;
}

CellGrid make_grid(double x0, double y0, double cell, int ix_min, int nx, int iy_min, int ny) {
  check_cell(cell);
  if (nx <= 0 || ny <= 0 || !finite(x0) || !finite(y0)) {
    throw InputError("coarse-graining: need nx, ny > 0 and a finite origin");
  }
  CellGrid g;
  g.x0 = x0;
  g.y0 = y0;
  g.cell = cell;
  g.lx = 0.0;
  g.ix_min = ix_min;
  g.iy_min = iy_min;
  g.nx = nx;
  g.ny = ny;
  return g;
}

double periodic_cell_size(double lx, double target) {
  check_cell(target);
  if (!(lx > 0) || !finite(lx)) {
    throw InputError("coarse-graining: period lx must be positive");
  }
  auto n = static_cast<long long>(std::ceil(lx / target - 1e-9));
  if (n < 1) n = 1;
  if (n % 2 == 0) ++n;
  return lx / static_cast<double>(n);
}

StressField StressField::zeros(const CellGrid& grid) {
  StressField f;
  f.ix_min = grid.ix_min;
  f.iy_min = grid.iy_min;
  f.nx = grid.nx;
  f.ny = grid.ny;
  f.xx.assign(grid.size(), 0.0);
  f.yy.assign(grid.size(), 0.0);
  f.xy.assign(grid.size(), 0.0);
  return f;
}

Stress StressField::at(int ix, int iy) const {
  const std::size_t i = static_cast<std::size_t>(iy - iy_min) * static_cast<std::size_t>(nx) +
                        static_cast<std::size_t>(ix - ix_min);
  return {xx.at(i), yy.at(i), xy.at(i)};
}

double accumulate_stress(const CellGrid& grid, const ContactForce* contacts, std::size_t n,
                         StressField& out) {
  return accumulate_impl(grid, contacts, n, out);
}

double accumulate_stress(const CellGrid& grid, const ContactDyad* contacts, std::size_t n,
                         StressField& out) {
  return accumulate_impl(grid, contacts, n, out);
}

StressField coarse_grain(const CellGrid& grid, const std::vector<ContactForce>& contacts) {
  StressField f = StressField::zeros(grid);
  accumulate_stress(grid, contacts.data(), contacts.size(), f);
  return f;
}

std::vector<SegmentPiece> clip_segment(const CellGrid& grid, double xa, double ya, double bx,
                                       double by) {
  std::vector<SegmentPiece> pieces;
  const Edges e(grid);
  walk_segment(grid, e, xa, ya, bx, by, [&](int ix, int iy, double w) {
    pieces.push_back({{ix, iy}, w});
  });
  return pieces;
}

Stress probe_stress(const CellGrid& grid, const StressField& field, const Probe& probe) {
  Stress s;
  double area = 0.0;
  for (const CellIndex& c : probe) {
    if (!grid.contains(c.ix, c.iy)) {
      throw InputError("probe cell (" + std::to_string(c.ix) + ", " + std::to_string(c.iy) +
                       ") is outside the grid");
    }
    const double a = grid.area(c.ix, c.iy);
    const Stress v = field.at(c.ix, c.iy);
    s.xx += a * v.xx;
    s.yy += a * v.yy;
    s.xy += a * v.xy;
    area += a;
  }
  if (area > 0) {
    s.xx /= area;
    s.yy /= area;
    s.xy /= area;
  }
  return s;
}

void row_profile(const CellGrid& grid, const StressField& field, int iy, Component component,
                 std::vector<double>& x, std::vector<double>& value) {
  if (iy < grid.iy_min || iy >= grid.iy_min + grid.ny) {
    throw InputError("row " + std::to_string(iy) + " is outside the grid");
  }
  x.clear();
  value.clear();
  for (int ix = grid.ix_min; ix < grid.ix_min + grid.nx; ++ix) {
    const Stress s = field.at(ix, iy);
    x.push_back(grid.centre_x(ix));
    value.push_back(component == Component::xx ? s.xx : component == Component::yy ? s.yy : s.xy);
  }
}

// ---------------------------------------------------------------------------------------------
// ProbeSampler

ProbeSampler::ProbeSampler(const CellGrid& grid, std::vector<Probe> probes)
    : grid_(grid), probes_(std::move(probes)) {
  check_cell(grid_.cell);
  slot_.assign(grid_.size(), -1);
  column_mask_.assign(static_cast<std::size_t>(grid_.nx), 0);
  row_mask_.assign(static_cast<std::size_t>(grid_.ny), 0);
  row_lo_ = std::numeric_limits<int>::max();
  row_hi_ = std::numeric_limits<int>::min();
  for (std::size_t p = 0; p < probes_.size(); ++p) {
    if (probes_[p].empty()) throw InputError("probe " + std::to_string(p) + " has no cell");
    for (const CellIndex& c : probes_[p]) {
      if (!grid_.contains(c.ix, c.iy)) {
        throw InputError("probe " + std::to_string(p) + ": cell (" + std::to_string(c.ix) + ", " +
                         std::to_string(c.iy) + ") is outside the grid");
      }
      int& s = slot_[grid_.index(c.ix, c.iy)];
      if (s < 0) {
        s = static_cast<int>(cells_.size());
        cells_.push_back(c);
      }
      column_mask_[static_cast<std::size_t>(c.ix - grid_.ix_min)] = 1;
      row_mask_[static_cast<std::size_t>(c.iy - grid_.iy_min)] = 1;
      row_lo_ = std::min(row_lo_, c.iy);
      row_hi_ = std::max(row_hi_, c.iy);
    }
  }
}

bool ProbeSampler::box_touches(double xa, double ya, double bx, double by, double margin) const {
  if (cells_.empty()) return false;
  const Edges e(grid_);
  // A hair of slack keeps the test conservative against round-off; the walk itself is exact.
  const double pad = margin + 1e-9 * e.l;
  const int r_lo = std::max(row_lo_, e.row(std::min(ya, ya + by) - grid_.y0 - pad));
  const int r_hi = std::min(row_hi_, e.row(std::max(ya, ya + by) - grid_.y0 + pad));
  if (r_lo > r_hi) return false;
  auto column_hits = [&](int c) {
    if (!column_mask_[static_cast<std::size_t>(c - grid_.ix_min)]) return false;
    for (int r = r_lo; r <= r_hi; ++r) {
      if (row_mask_[static_cast<std::size_t>(r - grid_.iy_min)] && slot_[grid_.index(c, r)] >= 0) {
        return true;
      }
    }
    return false;
  };
  const double u_lo = std::min(xa, xa + bx) - grid_.x0 - pad;
  const double extent = std::abs(bx) + 2.0 * pad;
  if (!e.periodic) {
    const int c_lo = std::max(grid_.ix_min, e.column(u_lo));
    const int c_hi = std::min(grid_.ix_min + grid_.nx - 1, e.column(u_lo + extent));
    for (int c = c_lo; c <= c_hi; ++c) {
      if (column_hits(c)) return true;
    }
    return false;
  }
  // Periodic: walk the columns from the box's left end rightwards, wrapping at the seam, for at
  // most one period. `end` is kept in the frame of the current column's edges.
  int c = e.column(e.local_x(u_lo));
  double end = e.local_x(u_lo) + extent;
  for (int k = 0; k < grid_.nx; ++k) {
    if (column_hits(c)) return true;
    if (e.right(c) >= end) return false;
    if (c == e.m) {
      c = -e.m;
      end -= e.lx;
    } else {
      ++c;
    }
  }
  return false;
}

template <class C>
void ProbeSampler::add(const C& c, std::vector<Stress>& sums) const {
  if (!box_touches(c.xa, c.ya, c.bx, c.by, 0.0)) return;
  const Dyad d = dyad_of(c);
  walk_segment(grid_, Edges(grid_), c.xa, c.ya, c.bx, c.by, [&](int ix, int iy, double w) {
    if (!grid_.contains(ix, iy)) return;
    const int s = slot_[grid_.index(ix, iy)];
    if (s < 0) return;
    Stress& a = sums[static_cast<std::size_t>(s)];
    a.xx += w * d.xx;
    a.yy += w * d.yy;
    a.xy += w * d.xy;
  });
}

void ProbeSampler::accumulate(const ContactDyad* contacts, std::size_t n, std::vector<Stress>& sums) const {
  if (sums.size() != cells_.size()) throw std::logic_error("ProbeSampler::accumulate: sums not sized cell_count()");
  for (std::size_t k = 0; k < n; ++k) add(contacts[k], sums);
}

void ProbeSampler::probe_means(const std::vector<Stress>& sums, std::vector<Stress>& out) const {
  // σ A summed over a probe's cells over Σ A is the area-weighted mean of the cell stresses.
  out.assign(probes_.size(), Stress{});
  for (std::size_t p = 0; p < probes_.size(); ++p) {
    double area = 0.0;
    for (const CellIndex& c : probes_[p]) {
      const Stress& a = sums[static_cast<std::size_t>(slot_[grid_.index(c.ix, c.iy)])];
      out[p].xx += a.xx;
      out[p].yy += a.yy;
      out[p].xy += a.xy;
      area += grid_.area(c.ix, c.iy);
    }
    out[p].xx /= area;
    out[p].yy /= area;
    out[p].xy /= area;
  }
}

template <class C>
std::vector<Stress> ProbeSampler::sample_impl(const C* contacts, std::size_t n,
                                              const std::vector<std::size_t>* subset) const {
  std::vector<Stress> acc(cells_.size());  // Σ w·T per probe cell [N·m]
  if (subset) {
    for (std::size_t k : *subset) {
      if (k >= n) throw InputError("probe sampler: contact subset index out of range");
      add(contacts[k], acc);
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) add(contacts[k], acc);
  }
  std::vector<Stress> out;
  probe_means(acc, out);
  return out;
}

template <class C>
std::vector<std::size_t> ProbeSampler::touching_impl(const C* contacts, std::size_t n,
                                                     double margin) const {
  if (!(margin >= 0) || !finite(margin)) {
    throw InputError("probe sampler: margin must be >= 0");
  }
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < n; ++k) {
    const C& c = contacts[k];
    if (box_touches(c.xa, c.ya, c.bx, c.by, margin)) out.push_back(k);
  }
  return out;
}

std::vector<Stress> ProbeSampler::sample(const ContactForce* contacts, std::size_t n) const {
  return sample_impl(contacts, n, nullptr);
}
std::vector<Stress> ProbeSampler::sample(const ContactDyad* contacts, std::size_t n) const {
  return sample_impl(contacts, n, nullptr);
}
std::vector<Stress> ProbeSampler::sample(const ContactForce* contacts, std::size_t n,
                                         const std::vector<std::size_t>& subset) const {
  return sample_impl(contacts, n, &subset);
}
std::vector<Stress> ProbeSampler::sample(const ContactDyad* contacts, std::size_t n,
                                         const std::vector<std::size_t>& subset) const {
  return sample_impl(contacts, n, &subset);
}
std::vector<std::size_t> ProbeSampler::touching(const ContactForce* contacts, std::size_t n,
                                                double margin) const {
  return touching_impl(contacts, n, margin);
}
std::vector<std::size_t> ProbeSampler::touching(const ContactDyad* contacts, std::size_t n,
                                                double margin) const {
  return touching_impl(contacts, n, margin);
}

}  // namespace granwave::probes

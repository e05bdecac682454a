#pragma once
/// Coarse-grained contact stress on a grid of square cells (DESIGN §4).
///
///   σ_ij(cell) = (1/A_cell) Σ_c w_c(cell) f_i^c b_j^c
///
/// b^c is the branch vector of contact c (centre of grain a → centre of grain b, minimum image,
/// [m]) and f^c the force exerted BY a ON b [N]; a repulsive contact has f ∥ b, so σ_ii > 0 is
/// compression (the paper's sign). w_c(cell) is the fraction of the branch segment's length that
/// lies inside the cell, found by exact segment–grid clipping (an Amanatides–Woo walk that computes
/// the parameter t of every crossing), so Σ_cells w_c = 1 and Σ_cells σ A = Σ_c f⊗b exactly.
/// 2D stress is a force per length [N/m]. σ_xy is stored symmetrised, ½(f_x b_y + f_y b_x): the
/// antisymmetric part vanishes for grains in torque balance and is not a stress of the continuum.
///
/// Grid conventions:
/// - cell (0,0) is centred on (x0, y0), the perturbed grain; cell (ix,iy) covers
///   x − x0 ∈ [(ix−½)l, (ix+½)l), y − y0 ∈ [(iy−½)l, (iy+½)l); indices may be negative and y is
///   upward, so a cell centre in units of l is simply (ix, iy) and the depth below the force is −iy.
/// - periodic in x (lx > 0): the grid covers exactly one period, x − x0 ∈ [−lx/2, lx/2), with the
///   seam opposite the perturbed grain. When lx/l is not an odd integer the two columns touching the
///   seam are clipped to their real width and their real area is used (the columns stay symmetric
///   about the force, which is what profiles need; a column narrower than 10⁻⁶ l, which only
///   round-off can make, is merged into its neighbour). `periodic_cell_size` picks an l that tiles
///   exactly if you prefer full cells; narrow clipped columns sample little area and are noisy.
/// - bounded in y: rows are full squares; segment length outside the grid is dropped and reported.
///
/// All functions are pure; nothing here allocates per contact.
#include <cstddef>
#include <vector>

namespace granwave::probes {

/// Index of a cell relative to cell (0,0) (the perturbed grain); y upward.
struct CellIndex {
  int ix = 0;
  int iy = 0;
};

/// Square cells of side `cell` on a grid periodic in x (lx > 0) or not (lx = 0), bounded in y.
/// Build with `make_periodic_grid` or `make_grid`, which check their inputs.
struct CellGrid {
  double x0 = 0.0;       ///< [m] x of the centre of cell (0,0)
  double y0 = 0.0;       ///< [m] y of the centre of cell (0,0)
  double cell = 0.5e-3;  ///< [m] side l (paper: 0.5 mm)
  double lx = 0.0;       ///< [m] period in x; 0 = not periodic
  int ix_min = 0;        ///< index of the first column (periodic: −M, with nx = 2M+1)
  int iy_min = 0;        ///< index of the first row
  int nx = 0;            ///< number of columns
  int ny = 0;            ///< number of rows

  /// True if (ix, iy) is a cell of the grid.
  bool contains(int ix, int iy) const {
    return ix >= ix_min && ix < ix_min + nx && iy >= iy_min && iy < iy_min + ny;
  }
  /// Row-major storage index, (iy − iy_min)·nx + (ix − ix_min); requires contains(ix, iy).
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy - iy_min) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(ix - ix_min);
  }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  /// [m] width of column ix: l, or less for the two columns clipped at the periodic seam.
  double column_width(int ix) const;
  /// [m²] area of cell (ix, iy) = column_width(ix)·l.
  double area(int ix, int iy) const { return column_width(ix) * cell; }
  /// [l] x of the centroid of column ix relative to x0 (= ix except for clipped columns).
  double centre_x(int ix) const;
  /// [l] y of the centre of row iy relative to y0 (= iy).
  double centre_y(int iy) const { return static_cast<double>(iy); }
};

/// Grid periodic in x with period lx [m], cell (0,0) centred on (x0, y0) [m], rows covering
/// [y_lo, y_hi] [m] (the extreme rows may overhang). Throws InputError on bad sizes.
CellGrid make_periodic_grid(double x0, double y0, double cell, double lx, double y_lo, double y_hi);

/// Non-periodic grid of nx × ny full cells starting at cell (ix_min, iy_min). Throws InputError.
CellGrid make_grid(double x0, double y0, double cell, int ix_min, int nx, int iy_min, int ny);

/// Largest side ≤ target [m] for which lx/side is an odd integer, so that a periodic grid has no
/// clipped column and the seam falls on a cell edge. Throws InputError on bad sizes.
double periodic_cell_size(double lx, double target);

/// One contact as the coarse-graining sees it.
struct ContactForce {
  double xa = 0, ya = 0;  ///< [m] centre of grain a
  double bx = 0, by = 0;  ///< [m] branch vector a → b (minimum image)
  double fx = 0, fy = 0;  ///< [N] force on b from a (repulsive: along b)
};

/// A branch segment carrying a precomputed dyad T_ij = (f⊗b)_ij [N·m], e.g. the change
/// Δ(f⊗b) = Δf⊗b + f⊗Δb + Δf⊗Δb computed from accurate increments, so that a small response is
/// coarse-grained without subtracting two large stresses. txy is the symmetrised off-diagonal.
struct ContactDyad {
  double xa = 0, ya = 0;  ///< [m] start of the segment (centre of grain a)
  double bx = 0, by = 0;  ///< [m] segment vector (branch a → b)
  double txx = 0, tyy = 0, txy = 0;  ///< [N·m]
};

/// Stress of one cell or probe [N/m]; compression positive.
struct Stress {
  double xx = 0, yy = 0, xy = 0;
};

/// Stress on every cell of a grid [N/m], row-major (iy − iy_min)·nx + (ix − ix_min).
struct StressField {
  int ix_min = 0, iy_min = 0, nx = 0, ny = 0;
  std::vector<double> xx, yy, xy;

  /// Zero field shaped like `grid`.
  static StressField zeros(const CellGrid& grid);
  /// Stress of cell (ix, iy); requires the cell to be in the field.
  Stress at(int ix, int iy) const;
};

/// Which component of the stress tensor.
enum class Component { xx, yy, xy };

/// Adds the coarse-grained stress of `n` contacts to `out` (which must be shaped like `grid`).
/// Returns the total branch-length fraction that fell outside the grid (0 if all segments are
/// inside; 1 = one whole contact). Linear in the forces: call again to add more contacts.
double accumulate_stress(const CellGrid& grid, const ContactForce* contacts, std::size_t n,
                         StressField& out);
/// Same for precomputed dyads.
double accumulate_stress(const CellGrid& grid, const ContactDyad* contacts, std::size_t n,
                         StressField& out);

/// The whole coarse-grained field of a contact list.
StressField coarse_grain(const CellGrid& grid, const std::vector<ContactForce>& contacts);

/// Branch-length fraction of one segment in each cell it crosses, in order along the segment;
/// cells outside the grid are reported too (check grid.contains). Exposed for tests and renderers.
struct SegmentPiece {
  CellIndex cell;
  double fraction = 0;  ///< of the segment's length, in (0, 1]
};
std::vector<SegmentPiece> clip_segment(const CellGrid& grid, double xa, double ya, double bx,
                                       double by);

/// A probe is a list of cells; its stress is the area-weighted mean of its cells.
using Probe = std::vector<CellIndex>;

/// Area-weighted mean stress of the probe's cells in a full field. Throws InputError if a cell
/// is outside the grid.
Stress probe_stress(const CellGrid& grid, const StressField& field, const Probe& probe);

/// One component along row iy: x [l] (column centroids) and values [N/m], for profile analysis.
void row_profile(const CellGrid& grid, const StressField& field, int iy, Component component,
                 std::vector<double>& x, std::vector<double>& value);

/// Stress at a few probes without computing the whole field.
///
/// Built once per grid and probe list: it keeps a cell → probe-slot table (one int per grid cell)
/// and per-row / per-column masks. `sample` then tests each contact's branch bounding box against
/// the masks (a few integer operations) and walks only the segments that touch a probe cell, so a
/// call costs O(contacts) with a tiny constant and allocates only the per-probe result
/// (`accumulate` and `probe_means` allocate nothing).
///
/// For many probes sampled often, `touching` returns the indices of the contacts whose bounding
/// box, inflated by `margin` [m], touches a probe cell; `sample` over that subset is exact as long
/// as the contact list keeps its order and no grain has moved more than `margin` since the subset
/// was built (both ends of a branch move by at most that). Rebuild it when contacts are created or
/// broken (the list is re-indexed) or when displacements exceed the margin; with the paper's tiny
/// perturbation (f = 10⁻⁶⟨f⟩) one subset usually lasts the whole run.
class ProbeSampler {
 public:
  /// Throws InputError if a probe is empty or has a cell outside the grid.
  ProbeSampler(const CellGrid& grid, std::vector<Probe> probes);

  const CellGrid& grid() const { return grid_; }
  const std::vector<Probe>& probes() const { return probes_; }

  /// Stress of every probe [N/m], in the order given to the constructor.
  std::vector<Stress> sample(const ContactForce* contacts, std::size_t n) const;
  std::vector<Stress> sample(const ContactDyad* contacts, std::size_t n) const;
  /// Same, walking only contacts[subset[k]] (e.g. from `touching`).
  std::vector<Stress> sample(const ContactForce* contacts, std::size_t n,
                             const std::vector<std::size_t>& subset) const;
  std::vector<Stress> sample(const ContactDyad* contacts, std::size_t n,
                             const std::vector<std::size_t>& subset) const;

  /// Indices of the contacts whose branch bounding box, grown by margin [m], touches a probe cell.
  std::vector<std::size_t> touching(const ContactForce* contacts, std::size_t n,
                                    double margin = 0.0) const;
  std::vector<std::size_t> touching(const ContactDyad* contacts, std::size_t n,
                                    double margin = 0.0) const;
  /// True if the bounding box of the segment (xa, ya) → (xa + bx, ya + by) [m], grown by
  /// margin [m], touches a probe cell (a point with a margin: a square around it).
  bool box_touches(double xa, double ya, double bx, double by, double margin) const;

  // Without allocating, for a sampler called every few steps:
  /// Number of distinct probe cells: the size of the sums below.
  std::size_t cell_count() const { return cells_.size(); }
  /// Adds Σ w·T [N·m] of the contacts to `sums`, one entry per distinct probe cell
  /// (size cell_count()), walking only the segments whose bounding box touches a probe cell.
  void accumulate(const ContactDyad* contacts, std::size_t n, std::vector<Stress>& sums) const;
  /// The probes' stress [N/m] from such sums into `out` (resized to the number of probes).
  void probe_means(const std::vector<Stress>& sums, std::vector<Stress>& out) const;

 private:
  template <class C>
  std::vector<Stress> sample_impl(const C* contacts, std::size_t n,
                                  const std::vector<std::size_t>* subset) const;
  template <class C>
  void add(const C& contact, std::vector<Stress>& sums) const;
  template <class C>
  std::vector<std::size_t> touching_impl(const C* contacts, std::size_t n, double margin) const;

  CellGrid grid_;
  std::vector<Probe> probes_;
  std::vector<CellIndex> cells_;    ///< unique probe cells
  std::vector<int> slot_;           ///< grid cell → index in cells_, or −1
  std::vector<char> column_mask_;   ///< column has a probe cell
  std::vector<char> row_mask_;      ///< row has a probe cell
  int row_lo_ = 0, row_hi_ = -1;    ///< range of rows holding probe cells
};

}  // namespace granwave::probes

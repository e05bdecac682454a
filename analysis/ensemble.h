#pragma once
/// Ensemble averages over realisations (DESIGN §1 `green`, §4; paper: "we average the stress
/// response functions over many configurations of particles (about 20)").
///
/// Every realisation is a different packing, so its box, and therefore its grid of cells, differs
/// a little. Cells are indexed relative to the perturbed grain (cell (0,0) is centred on it, y
/// upward, probes/coarse_grain.h), so the natural average is cell by cell over the index range
/// common to all realisations. Stresses are averaged per unit force, σ·l/f [1], because f =
/// 10⁻⁶⟨f⟩ differs between packings.
///
/// Statistics: mean x̄ = Σx/n, sample standard deviation s = √(Σ(x − x̄)²/(n − 1)) (Welford's
/// update, stable for any n), standard error of the mean s/√n. Non-finite samples are skipped
/// point by point, so each point has its own count. With n < 2 the deviation and error are NaN.
#include <cstddef>
#include <string>
#include <vector>

namespace granwave::analysis {

/// Running mean and variance of equally sized samples, point by point (Welford).
class FieldAccumulator {
 public:
  /// `size` values per sample; 0 takes the size of the first sample added.
  explicit FieldAccumulator(std::size_t size = 0);
  /// Adds one sample; throws InputError if its size differs. Non-finite values are skipped.
  void add(const std::vector<double>& sample);
  std::size_t size() const { return mean_.size(); }
  /// Number of samples added (including ones whose values were all skipped).
  std::size_t samples() const { return samples_; }
  /// Finite values seen at each point.
  const std::vector<long>& counts() const { return count_; }
  /// Mean at each point [unit of the samples]; NaN where no finite value was seen.
  std::vector<double> mean() const;
  /// Sample standard deviation (n − 1) at each point; NaN where n < 2.
  std::vector<double> std_dev() const;
  /// Standard error of the mean, s/√n, at each point; NaN where n < 2.
  std::vector<double> std_error() const;

 private:
  std::size_t samples_ = 0;
  std::vector<long> count_;
  std::vector<double> mean_, m2_;
};

/// Mean, deviation and standard error of a list of numbers (non-finite ones skipped).
struct ScalarStats {
  double mean = 0.0;       ///< NaN if no finite value
  double std_dev = 0.0;    ///< sample standard deviation; NaN if n < 2
  double std_error = 0.0;  ///< std_dev / √n; NaN if n < 2
  long n = 0;              ///< finite values used
};
ScalarStats scalar_stats(const std::vector<double>& values);

/// A static response field on the cells of one run (or the average of several), per unit force.
/// Row-major: value(ix, iy) at (iy − iy_min)·nx + (ix − ix_min); x and y in units of l from the
/// force, y upward (cell centres are at (x[ix − ix_min], iy)).
struct ResponseField {
  int ix_min = 0, iy_min = 0, nx = 0, ny = 0;
  std::vector<double> x;               ///< [l] column centroids, size nx
  std::vector<double> xx, yy, xy;      ///< [1] σ_ij · l / f, compression positive
  std::vector<double> xx_error, yy_error, xy_error;  ///< [1] standard errors; empty for one run
  long samples = 1;                    ///< realisations averaged

  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy - iy_min) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(ix - ix_min);
  }
  bool contains(int ix, int iy) const {
    return ix >= ix_min && ix < ix_min + nx && iy >= iy_min && iy < iy_min + ny;
  }
  bool has_errors() const { return !yy_error.empty(); }
  /// Throws InputError (naming `what`) if the sizes are inconsistent.
  void validate(const std::string& what) const;
};

/// Cell-by-cell mean and standard error over the cells common to every field (their index
/// ranges intersected); x is the mean column centroid. Throws InputError if the list is empty,
/// a field is malformed, or no cell is common to all.
ResponseField average_fields(const std::vector<ResponseField>& fields);

}  // namespace granwave::analysis

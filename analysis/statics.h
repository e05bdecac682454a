#pragma once
///
/// Statics (from /static, per unit force σ·l/f [1], x and y in l from the force, y upward): the
/// rows strictly inside the elastic body (cell centre at least `wall_margin` from a wall), above
/// and below the force; per row the width W of σ_yy (of −σ_yy above the force, where it is
/// dilatation: the FWHM of the width model fitted to the row, analysis/profile_fit.h fit_width) and
/// the number of peaks; the slopes W/|y| below and above; the up–down symmetry
/// (analysis/static_profile.h symmetry, where it is defined).
///
/// Elastic references (analysis/elastic.h) with the run's geometry: (a) the layer between the force
/// and the bottom wall, height h₀ = force height above the bottom wall, loaded by the whole force;
/// (b) the whole strip, height H between the walls, the force at h₀; each with rough and with smooth
/// walls. Each is compared with the simulation over the rows below the force (the layer exists only
/// there) by its own W/|y| and the relative RMS difference of each component. The run "follows" the
/// one of (a), (b) with the run's walls (rough if friction > 0, else smooth) whose σ_yy is closer.
///
/// Theory fits (analysis/static_profile.h compare_theories): elastic (the strip with the run's walls),
/// parabolic and hyperbolic, per row and jointly, separately below and above the force (the sign
/// of the response flips across it). Ensemble averages pass their standard errors as per-point
/// uncertainties (absolute weights 1/err²; points with zero error get the smallest non-zero one).
#include <string>
#include <vector>

#include "analysis/elastic.h"
#include "analysis/ensemble.h"
#include "analysis/options.h"
#include "analysis/profile_fit.h"
#include "analysis/run_data.h"

namespace granwave::analysis {

/// The geometry of the elastic references, in units of l.
struct Geometry {
  double lx = 0.0;            ///< [l] period in x
  double force_height = 0.0;  ///< [l] h₀: force above the bottom wall (the layer's height)
  double strip_height = 0.0;  ///< [l] H: bottom wall to top wall
  double nu = 0.28;           ///< [1] Poisson ratio of the references (scene analysis.elastic_nu)
  bool rough = true;          ///< walls of the run: rough (friction > 0) or smooth
};

/// Geometry of a run with the given ν.
Geometry geometry_of(const RunInfo& info, double nu);

/// "rough" or "smooth".
const char* walls_name(bool rough);

/// Whether the row of cells centred at height y [l] (relative to the force) lies inside the
/// elastic body: its centre at least `wall_margin` [l] from either wall. The analysis reads only
/// these rows; pictures mask the others (walls, not measurements).
bool inside_body(double y, const Geometry& geometry, double wall_margin);

/// One analysed row of the static field.
struct RowProfile {
  double y = 0.0;                        ///< [l] height relative to the force (< 0 below)
  int iy = 0;                            ///< row index
  std::vector<double> xx, yy, xy;        ///< [1] per unit force
  std::vector<double> xx_error, yy_error, xy_error;  ///< [1] (ensemble only)
  Fwhm fwhm;                             ///< of the sampled σ_yy (below) or −σ_yy (above) [l]: noise narrows it
  WidthFit width;                        ///< the width model fitted to ±σ_yy: W(y) is width.width [l]
  int peaks = 0;                         ///< significant peaks of ±σ_yy
};

/// One elastic reference compared with the simulation.
struct ReferenceComparison {
  std::string name;                      ///< "layer_rough", "layer_smooth", "strip_rough", "strip_smooth"
  elastic::ElasticProblem problem;
  std::vector<double> y;                 ///< [l] rows where it was evaluated (heights relative to the force)
  std::vector<std::vector<double>> xx, yy, xy;  ///< [1] per row, on the simulation's x
  std::vector<double> fwhm;              ///< [l] FWHM of the sampled ±σ_yy per row (NaN if unbounded)
  std::vector<double> width;             ///< [l] W of the width model fitted to each row, as the simulation's
  WidthSlope slope_below, slope_above;   ///< W/|y| of the fitted widths, as the simulation's (above: strip only)
  WidthSlope fwhm_slope_below;           ///< W/|y| of the sampled FWHM (exact for this noiseless field)
  double rms_xx = 0, rms_yy = 0, rms_xy = 0;  ///< [1] ‖sim − ref‖/‖ref‖ over the rows below the force
  int modes = 0;                         ///< Fourier modes summed
};

/// Up–down symmetry at one distance from the force.
struct SymmetryAt {
  double distance = 0.0;                 ///< [l] |y|
  double xx = 0.0, yy = 0.0, xy = 0.0;   ///< [1] relative differences (0: mirror image)
};

/// The static response.
struct StaticAnalysis {
  std::vector<double> x;                 ///< [l] column centroids
  std::vector<RowProfile> rows;          ///< analysed rows, ascending y, y = 0 excluded
  std::vector<double> map_y;             ///< [l] every row of the field, ascending (iy_min, iy_min + 1, ...)
  std::vector<double> map_yy;            ///< [1] σ_yy·l/f on map_y × x, row-major; NaN outside the body (inside_body)
  WidthSlope slope_below, slope_above;   ///< W/|y| of the simulation's fitted widths [1] (analysis/estimators.h)
  bool single_peak = false;              ///< every analysed row has exactly one peak
  std::vector<SymmetryAt> symmetry;
  ScalarStats symmetry_xx, symmetry_yy, symmetry_xy;  ///< over the distances
  std::vector<ReferenceComparison> references;  ///< layer_rough, layer_smooth, strip_rough, strip_smooth
  std::string follows;                   ///< "layer" or "strip" (the run's walls), by σ_yy
  std::string closest;                   ///< the reference (of the four) with the smallest rms_yy
  bool has_fits_below = false, has_fits_above = false;
  TheoryComparison fits_below, fits_above;  ///< on σ_yy, elastic = strip with the run's walls
  std::vector<std::string> notes;
};

/// The width model fitted to a row's positive-peaked profile (±σ_yy) of period `period` [l]; a
/// failed fit gives NaN widths and a note.
WidthFit fitted_width(const std::vector<double>& x, const std::vector<double>& positive, double y, double period,
                      std::vector<std::string>& notes);

/// Analyses a static field (one run's, or an ensemble mean with its errors).
StaticAnalysis analyze_static(const ResponseField& field, const Geometry& geometry,
                              const AnalysisOptions& options = {});

}  // namespace granwave::analysis

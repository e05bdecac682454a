#pragma once
/// What `granwave paper` finds in the gathered numbers (paper_results.h): the fits against
/// pressure (Z − Z_c ∼ p^a, the wave speed, the width trend, the wall shear), the elastic widths
/// in the paper's geometry and in the run's, and the finite-size differences. report.md and
/// paper.json (paper_report_md.h) judge and print them; they compute nothing of their own.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/paper_report.h"
#include "analysis/spectrum.h"
#include "studies/paper_plan.h"
#include "studies/paper_results.h"

namespace granwave::studies::paper {

/// The elastic width slopes in the paper's geometry: its square of side L = size_l with the force
/// at the centre, rough walls L/2 below and above, ν = the run's (the paper's ν_e if not finite),
/// the references' Gaussian load, depths 2 l … L/2 − 2 l (the FWHM measure of the analysis).
struct PaperGeometry {
  double size = 0, nu = 0, load_width = 0;  // [l], [1], [l]
  std::vector<double> depths;               // [l]
  double half_plane = kNaN, layer = kNaN, strip = kNaN;  // W/|y| [1]
};

/// Elastic W/|y| of the run's geometry (its L_x, force height h₀ and wall distance H, all [l])
/// against ν: at each ν, layer and strip with rough walls, then with smooth walls; NaN where a
/// problem cannot be solved.
struct RunGeometryWidths {
  double lx = kNaN, force_height = kNaN, strip_height = kNaN;  // [l]
  std::vector<std::pair<double, std::vector<double>>> by_nu;  // ν, {layer rough, strip rough, layer smooth, strip smooth}
};

/// Everything the report states, gathered and derived once.
struct Findings {
  const Plan* plan = nullptr;
  std::vector<CellStats> cells;             // per pressure (kPressures)
  std::map<std::string, CaseResult> cases;  // by case id
  double cell_l = kNaN;                     // L of one cell [l]

  // Fig. 2: the paper's Z counts its floaters, so Z over all mobile grains is fitted.
  std::vector<Measured> phi_compared;  // φ with the protocol's spread (analysis::kPhiProtocolSpread)
  double zc = kNaN;                    // the paper's Z_c
  analysis::LineFit z_fit;             // Z − Z_c = A p^a at the paper's Z_c
  analysis::OffsetPowerFit z_free, z_backbone_free;  // Z_c free: all mobile grains, backbone

  // Fig. 3: the transient at 2·10³ N/m, and the front speed against p.
  std::optional<bool> a_decreases, all_events;  // A smaller deeper; A, B, A′, B′ at every probe
  std::vector<Measured> speed;                  // [m/s] per pressure
  std::vector<double> hertz_pressures;          // [N/m] those whose cells hold Hertz (w/R ≤ hertz_warn_overlap)
  analysis::LineFit speed_fit;                  // c = A p^b over hertz_pressures
  Measured speed_reference;                     // b = half the effective-medium moduli exponent the paper cites

  // Fig. 4: the elastic references.
  PaperGeometry geometry;
  RunGeometryWidths run_widths;

  // Fig. 5: L = 2 cells, μ = 0.3 rough (a) and μ = 0 (b).
  std::vector<Measured> width_rough, width_smooth, wall_shear;  // per pressure; wall shear of μ = 0
  analysis::LineFit width_trend;  // W/|y| (μ = 0.3) against log₁₀ p
  analysis::LineFit shear_fit;    // wall shear (μ = 0) = A p^b

  // Finite size at 2·10³ N/m, L = 1, 2, 3 cells.
  std::vector<std::string> size_h5;  // their analysis.h5
  double size_half = kNaN;           // |x| ≤ this [l] in the differences (L/4 of the smallest box)
  std::map<std::string, std::pair<double, double>> size_difference;  // component → (Δ(L₁, L₂), Δ(L₂, L₃))
  std::vector<Measured> width_size;  // W/|y| at L₁, L₂, L₃

  /// The case of a pressure, tiling, friction and method.
  const CaseResult& of(int p, int tile, double friction, const std::string& method) const;
  /// Fig. 3/4's case: 2·10³ N/m, one cell, μ = 0.3, hybrid.
  const CaseResult& main_result() const { return of(kMain, 1, 0.3, "hybrid"); }
  /// The misfit of σ_yy against the smooth-wall strip, μ = 0, at pressure p (NaN if not there).
  double smooth_misfit(int p) const;
};

/// A value of a name → value map, NaN if the name is not there.
double value_of(const std::map<std::string, double>& m, const std::string& name);

/// Gathers every cell and case of the plan (cell_stats, case_result) and derives the findings.
Findings gather_findings(const Plan& plan);

}  // namespace granwave::studies::paper

#include "analysis/statics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/number_text.h"
#include "core/errors.h"

namespace granwave::analysis {

using detail::num;

Geometry geometry_of(const RunInfo& info, double nu) {
  Geometry g;
  g.lx = info.lx / info.cell;
  g.force_height = -info.wall_bottom;
  g.strip_height = info.wall_top - info.wall_bottom;
  g.nu = nu;
  g.rough = info.friction > 0;
  return g;
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double relative_rms(const std::vector<std::vector<double>>& sim, const std::vector<std::vector<double>>& ref) {
  double num2 = 0, den2 = 0;
  for (std::size_t r = 0; r < sim.size(); ++r)
    for (std::size_t j = 0; j < sim[r].size(); ++j) {
      const double d = sim[r][j] - ref[r][j];
      num2 += d * d;
      den2 += ref[r][j] * ref[r][j];
    }
  return den2 > 0 ? std::sqrt(num2 / den2) : kNan;
}

/// Per-point errors usable as absolute fit weights: the smallest positive error replaces zero or
/// missing ones; empty if no positive error exists (then the fits are unweighted).
void sanitise_errors(std::vector<Profile>& profiles) {
  double floor_err = std::numeric_limits<double>::infinity();
  for (const Profile& p : profiles)
    for (double e : p.error)
      if (std::isfinite(e) && e > 0) floor_err = std::min(floor_err, e);
  for (Profile& p : profiles) {
    if (!std::isfinite(floor_err) || p.error.size() != p.value.size()) {
      p.error.clear();
      continue;
    }
    for (double& e : p.error)
      if (!(std::isfinite(e) && e > 0)) e = floor_err;
  }
  const bool any_empty = std::any_of(profiles.begin(), profiles.end(), [](const Profile& p) { return p.error.empty(); });
  if (any_empty)
    for (Profile& p : profiles) p.error.clear();
}

}  // namespace

WidthFit fitted_width(const std::vector<double>& x, const std::vector<double>& positive, double y, double period,
                      std::vector<std::string>& notes) {
  Profile p;
  p.y = y;
  p.x = x;
  p.value = positive;
  try {
    return fit_width(p, period);
  } catch (const NumericalError& e) {
    notes.push_back("row y = " + num(y) + " l: no width (" + e.what() + ")");
    return {};
  }
}

const char* walls_name(bool rough) { return rough ? "rough" : "smooth"; }

bool inside_body(double y, const Geometry& g, double wall_margin) {
  return y >= -g.force_height + wall_margin && y <= g.strip_height - g.force_height - wall_margin;
}

namespace {

/// The four elastic references (layer and strip, rough and smooth walls) on the field's columns and
/// rows, each compared with the simulation below the force: widths, W/|y| and relative RMS.
void compare_references(const ResponseField& f, const Geometry& g, const AnalysisOptions& o,
                        const std::vector<const RowProfile*>& below, StaticAnalysis& sa) {
  // Elastic references: the layer (below the force only) and the strip, rough and smooth.
  std::vector<std::vector<double>> sim_xx, sim_yy, sim_xy;
  for (const RowProfile* b : below) {
    sim_xx.push_back(b->xx);
    sim_yy.push_back(b->yy);
    sim_xy.push_back(b->xy);
  }
  for (bool strip : {false, true})
    for (bool rough : {true, false}) {
      ReferenceComparison rc;
      rc.name = std::string(strip ? "strip_" : "layer_") + walls_name(rough);
      elastic::ElasticProblem& p = rc.problem;
      p.kind = strip ? elastic::ElasticProblem::Kind::Strip : elastic::ElasticProblem::Kind::Layer;
      p.walls = rough ? elastic::ElasticProblem::Walls::Rough : elastic::ElasticProblem::Walls::Smooth;
      p.height = strip ? g.strip_height : g.force_height;
      p.width = g.lx;
      p.nu = g.nu;
      p.load_width = o.load_width;
      p.force_height = strip ? g.force_height : -1.0;
      std::vector<double> depths;
      for (const RowProfile& r : sa.rows)
        if (strip || r.y < 0) {
          rc.y.push_back(r.y);
          depths.push_back(-r.y);
        }
      if (depths.empty()) continue;
      const elastic::StressProfile sol = elastic::solve(p, f.x, depths);
      rc.modes = sol.modes;
      std::vector<double> rdb, rwb, rda, rwa, rfb;
      std::vector<std::vector<double>> ref_xx, ref_yy, ref_xy;
      for (std::size_t i = 0; i < depths.size(); ++i) {
        rc.xx.push_back(sol.row(sol.sigma_xx, i));
        rc.yy.push_back(sol.row(sol.sigma_yy, i));
        rc.xy.push_back(sol.row(sol.sigma_xy, i));
        std::vector<double> pos = rc.yy.back();
        if (rc.y[i] > 0)
          for (double& v : pos) v = -v;
        rc.fwhm.push_back(fwhm(f.x, pos).width);
        rc.width.push_back(fitted_width(f.x, pos, rc.y[i], g.lx, sa.notes).width);
        (rc.y[i] < 0 ? rdb : rda).push_back(std::abs(rc.y[i]));
        (rc.y[i] < 0 ? rwb : rwa).push_back(rc.width.back());
        if (rc.y[i] < 0) rfb.push_back(rc.fwhm.back());
        if (rc.y[i] < 0) {
          ref_xx.push_back(rc.xx.back());
          ref_yy.push_back(rc.yy.back());
          ref_xy.push_back(rc.xy.back());
        }
      }
      rc.slope_below = width_slope(rdb, rwb);
      rc.slope_above = width_slope(rda, rwa);
      rc.fwhm_slope_below = width_slope(rdb, rfb);
      rc.rms_xx = relative_rms(sim_xx, ref_xx);
      rc.rms_yy = relative_rms(sim_yy, ref_yy);
      rc.rms_xy = relative_rms(sim_xy, ref_xy);
      sa.references.push_back(std::move(rc));
    }
}

}  // namespace

StaticAnalysis analyze_static(const ResponseField& f, const Geometry& g, const AnalysisOptions& o) {
  f.validate("static field");
  if (!(g.lx > 0 && g.force_height > 0 && g.strip_height > g.force_height))
    throw InputError("static analysis: the geometry must have Lx > 0 and the force strictly between the walls (h0 = " +
                     num(g.force_height) + " l, H = " + num(g.strip_height) + " l)");
  StaticAnalysis sa;
  sa.x = f.x;
  for (int iy = f.iy_min; iy < f.iy_min + f.ny; ++iy) {
    const double y = iy;
    const std::size_t off = f.index(f.ix_min, iy), n = static_cast<std::size_t>(f.nx);
    const bool inside = inside_body(y, g, o.wall_margin);
    sa.map_y.push_back(y);
    for (std::size_t j = 0; j < n; ++j) sa.map_yy.push_back(inside ? f.yy[off + j] : kNan);
    if (iy == 0 || !inside) continue;
    RowProfile row;
    row.y = y;
    row.iy = iy;
    auto slice = [&](const std::vector<double>& v) {
      return v.empty() ? std::vector<double>{} : std::vector<double>(v.begin() + long(off), v.begin() + long(off + n));
    };
    row.xx = slice(f.xx);
    row.yy = slice(f.yy);
    row.xy = slice(f.xy);
    row.xx_error = slice(f.xx_error);
    row.yy_error = slice(f.yy_error);
    row.xy_error = slice(f.xy_error);
    bool ok = true;
    for (const auto* v : {&row.xx, &row.yy, &row.xy})
      for (double x : *v) ok = ok && std::isfinite(x);
    if (!ok) {
      sa.notes.push_back("row y = " + std::to_string(iy) + " l has non-finite values: skipped");
      continue;
    }
    std::vector<double> pos = row.yy;
    if (y > 0)
      for (double& v : pos) v = -v;
    row.fwhm = fwhm(f.x, pos);
    row.width = fitted_width(f.x, pos, y, g.lx, sa.notes);
    row.peaks = count_peaks(f.x, pos, o.peak_prominence);
    sa.rows.push_back(std::move(row));
  }
  if (sa.rows.empty())
    throw InputError("static analysis: no row of the static field lies inside the packing (walls at " +
                     num(-g.force_height) + " l and " + num(g.strip_height - g.force_height) + " l from the force)");

  std::vector<double> db, wb, da, wa;
  std::vector<const RowProfile*> below, above;
  for (const RowProfile& r : sa.rows) {
    (r.y < 0 ? db : da).push_back(std::abs(r.y));
    (r.y < 0 ? wb : wa).push_back(r.width.width);
    (r.y < 0 ? below : above).push_back(&r);
  }
  sa.slope_below = width_slope(db, wb);
  sa.slope_above = width_slope(da, wa);
  sa.single_peak = std::all_of(sa.rows.begin(), sa.rows.end(), [](const RowProfile& r) { return r.peaks == 1; });

  // Up–down symmetry.
  std::vector<double> sxx, syy, sxy;
  for (const RowProfile* b : below)
    for (const RowProfile* a : above)
      if (a->iy == -b->iy) {
        SymmetryAt s;
        s.distance = -b->y;
        s.xx = symmetry(b->xx, a->xx, Parity::odd);
        s.yy = symmetry(b->yy, a->yy, Parity::odd);
        s.xy = symmetry(b->xy, a->xy, Parity::even);
        sa.symmetry.push_back(s);
        sxx.push_back(s.xx);
        syy.push_back(s.yy);
        sxy.push_back(s.xy);
      }
  std::sort(sa.symmetry.begin(), sa.symmetry.end(), [](const SymmetryAt& a, const SymmetryAt& b) { return a.distance < b.distance; });
  sa.symmetry_xx = scalar_stats(sxx);
  sa.symmetry_yy = scalar_stats(syy);
  sa.symmetry_xy = scalar_stats(sxy);

  compare_references(f, g, o, below, sa);
  auto find_ref = [&](const std::string& name) -> const ReferenceComparison* {
    for (const auto& r : sa.references)
      if (r.name == name) return &r;
    return nullptr;
  };
  const ReferenceComparison* layer = find_ref(std::string("layer_") + walls_name(g.rough));
  const ReferenceComparison* strip = find_ref(std::string("strip_") + walls_name(g.rough));
  if (layer && strip) {
    sa.follows = layer->rms_yy < strip->rms_yy ? "layer" : "strip";
  } else if (strip) {
    sa.follows = "strip";
    sa.notes.push_back("no row below the force: only the strip reference was compared");
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : sa.references)
    if (std::isfinite(r.rms_yy) && r.rms_yy < best) best = r.rms_yy, sa.closest = r.name;

  // Theory fits on σ_yy, below and above separately; elastic = strip with the run's walls.
  auto fit_side = [&](const std::vector<const RowProfile*>& side, TheoryComparison& out, const char* label) {
    if (side.empty() || !strip) return false;
    std::vector<Profile> profiles;
    std::vector<std::vector<double>> refs;
    for (const RowProfile* r : side) {
      Profile p;
      p.y = r->y;
      p.x = f.x;
      p.value = r->yy;
      p.error = r->yy_error;
      profiles.push_back(std::move(p));
      for (std::size_t i = 0; i < strip->y.size(); ++i)
        if (strip->y[i] == r->y) refs.push_back(strip->yy[i]);
    }
    sanitise_errors(profiles);
    try {
      out = compare_theories(profiles, refs);
      return true;
    } catch (const std::exception& e) {
      sa.notes.push_back(std::string("theory fits ") + label + " the force failed: " + e.what());
      return false;
    }
  };
  sa.has_fits_below = fit_side(below, sa.fits_below, "below");
  sa.has_fits_above = fit_side(above, sa.fits_above, "above");
  return sa;
}

}  // namespace granwave::analysis

#include "analysis/estimators.h"

#include <algorithm>
#include <cmath>

#include "analysis/profile_fit.h"
#include "core/errors.h"

namespace granwave::analysis {

namespace {

constexpr double kNan = Estimate::nan;

/// Where each statistic sits in the flat vector `statistics` returns.
struct Layout {
  std::vector<int> row_iy;        // analysed rows, ascending
  std::vector<double> row_y;      // [l]
  std::vector<std::size_t> below;  // indices into row_iy of the rows below the force
  struct Reference {
    std::string name;
    std::vector<std::vector<double>> xx, yy, xy;  // at the rows below the force, in their order
  };
  std::vector<Reference> references;
  int wall_iy = 0;                // the analysed row nearest the bottom wall
  std::vector<double> wall_shape;  // rough-wall elastic σ_xy there; empty: no wall shear
  double period = 0.0;            // [l]

  std::size_t rows() const { return row_iy.size(); }
  // [0] slope below, [1] slope above, rows × width, rows × peak, references × (xx, yy, xy) squared
  // misfits, the wall shear.
  std::size_t width_at(std::size_t r) const { return 2 + r; }
  std::size_t peak_at(std::size_t r) const { return 2 + rows() + r; }
  std::size_t misfit_at(std::size_t ref, int component) const { return 2 + 2 * rows() + 3 * ref + component; }
  std::size_t wall_at() const { return 2 + 2 * rows() + 3 * references.size(); }
  std::size_t symmetry_at(int component) const { return wall_at() + 1 + component; }
  std::size_t size() const { return symmetry_at(2) + 1; }
  std::vector<std::pair<int, int>> mirrored;  // (row below, row above) at the same |y|
};

Layout layout_of(const StaticAnalysis& s, const Geometry& g) {
  Layout l;
  l.period = g.lx;
  for (const RowProfile& r : s.rows) {
    if (r.y < 0) l.below.push_back(l.row_iy.size());
    l.row_iy.push_back(r.iy);
    l.row_y.push_back(r.y);
  }
  const ReferenceComparison* rough_strip = nullptr;
  for (const ReferenceComparison& rc : s.references) {
    Layout::Reference ref;
    ref.name = rc.name;
    for (std::size_t i = 0; i < rc.y.size(); ++i)
      if (rc.y[i] < 0) {
        ref.xx.push_back(rc.xx[i]);
        ref.yy.push_back(rc.yy[i]);
        ref.xy.push_back(rc.xy[i]);
      }
    if (ref.yy.size() != l.below.size()) continue;  // a reference that is not on every row below
    l.references.push_back(std::move(ref));
    if (rc.name == "strip_rough") rough_strip = &rc;
  }
  for (std::size_t b = 0; b < l.row_iy.size(); ++b)
    for (std::size_t a = 0; a < l.row_iy.size(); ++a)
      if (l.row_iy[b] < 0 && l.row_iy[a] == -l.row_iy[b]) l.mirrored.push_back({l.row_iy[b], l.row_iy[a]});
  if (!l.below.empty()) {
    l.wall_iy = l.row_iy[l.below.front()];
    if (rough_strip)
      for (std::size_t i = 0; i < rough_strip->y.size(); ++i)
        if (rough_strip->y[i] == l.row_y[l.below.front()]) l.wall_shape = rough_strip->xy[i];
  }
  return l;
}

std::vector<double> row_of(const ResponseField& f, const std::vector<double>& v, int iy) {
  const auto off = static_cast<long>(f.index(f.ix_min, iy));
  return std::vector<double>(v.begin() + off, v.begin() + off + f.nx);
}

/// Every statistic of one mean field, with `var_*` the variances of its mean per cell (zero when
/// unknown). `starts` (per row, empty: the default starts) are where the width fits begin; `fits`
/// receives the rows' fitted parameters. `errors` receives each statistic's standard error from
/// the variances alone, as if the cells were independent (k ≥ 2), or from the fits' residuals
/// (one run: variances zero).
struct Pass {
  const std::vector<std::vector<double>>* starts = nullptr;
  std::vector<std::vector<double>>* fits = nullptr;
  std::vector<double>* errors = nullptr;
};

std::vector<double> statistics(const Layout& l, const ResponseField& mean, const std::vector<double>& var_xx,
                               const std::vector<double>& var_yy, const std::vector<double>& var_xy, Pass pass = {}) {
  std::vector<double> out(l.size(), kNan), err(l.size(), kNan);
  const bool known = std::any_of(var_yy.begin(), var_yy.end(), [](double v) { return v > 0; });
  if (pass.fits) pass.fits->assign(l.rows(), {});
  std::vector<double> db, wb, vb, da, wa, va;
  for (std::size_t r = 0; r < l.rows(); ++r) {
    Profile p;
    p.y = l.row_y[r];
    p.x = mean.x;
    p.value = row_of(mean, mean.yy, l.row_iy[r]);
    if (p.y > 0)
      for (double& v : p.value) v = -v;
    if (pass.errors && known) {
      p.error = row_of(mean, var_yy, l.row_iy[r]);
      for (double& e : p.error) e = std::sqrt(e);
    }
    WidthFit w;
    try {
      w = fit_width(p, l.period, pass.starts ? (*pass.starts)[r] : std::vector<double>{});
    } catch (const NumericalError&) {  // no width in this row: NaN, as the statics note it
    }
    out[l.width_at(r)] = w.width;
    out[l.peak_at(r)] = w.peak;
    err[l.width_at(r)] = w.width_error;
    err[l.peak_at(r)] = w.peak_error;
    if (pass.fits) (*pass.fits)[r] = w.fit.params;
    if (!std::isfinite(w.width)) continue;
    (p.y < 0 ? db : da).push_back(std::abs(p.y));
    (p.y < 0 ? wb : wa).push_back(w.width);
    (p.y < 0 ? vb : va).push_back(w.width_error * w.width_error);
  }
  // The slope through the origin, k = Σ d W / Σ d², and its variance Σ d² var W / (Σ d²)² from
  // the rows' own errors (known variances) — or the residual one (one run).
  auto slope = [&](const std::vector<double>& d, const std::vector<double>& w, const std::vector<double>& v,
                   std::size_t at) {
    const WidthSlope ws = width_slope(d, w);
    out[at] = ws.slope_origin;
    if (!known) {
      err[at] = ws.slope_origin_error;
      return;
    }
    double dd = 0.0, dv = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) dd += d[i] * d[i], dv += d[i] * d[i] * v[i];
    err[at] = dd > 0 ? std::sqrt(dv) / dd : kNan;
  };
  slope(db, wb, vb, 0);
  slope(da, wa, va, 1);

  for (std::size_t k = 0; k < l.references.size(); ++k) {
    const Layout::Reference& ref = l.references[k];
    const std::vector<double>* sim[3] = {&mean.xx, &mean.yy, &mean.xy};
    const std::vector<double>* var[3] = {&var_xx, &var_yy, &var_xy};
    const std::vector<std::vector<double>>* rv[3] = {&ref.xx, &ref.yy, &ref.xy};
    for (int c = 0; c < 3; ++c) {
      // E(σ̄ − r)² = (μ − r)² + v per cell: Σ v is the noise part. Var of Σ(σ̄ − r)² − Σ v for
      // Gaussian cells: Σ 4(μ − r)² v + 2v².
      double d2 = 0.0, noise = 0.0, r2 = 0.0, var_d2 = 0.0;
      for (std::size_t b = 0; b < l.below.size(); ++b) {
        const std::vector<double> s = row_of(mean, *sim[c], l.row_iy[l.below[b]]);
        const std::vector<double> v = row_of(mean, *var[c], l.row_iy[l.below[b]]);
        const std::vector<double>& r = (*rv[c])[b];
        for (std::size_t j = 0; j < s.size() && j < r.size(); ++j) {
          const double d = s[j] - r[j];
          d2 += d * d;
          noise += v[j];
          r2 += r[j] * r[j];
          var_d2 += 4.0 * std::max(d * d - v[j], 0.0) * v[j] + 2.0 * v[j] * v[j];
        }
      }
      out[l.misfit_at(k, c)] = r2 > 0 ? (d2 - noise) / r2 : kNan;
      err[l.misfit_at(k, c)] = r2 > 0 && known ? std::sqrt(var_d2) / r2 : kNan;
    }
  }
  if (!l.wall_shape.empty()) {
    const std::vector<double> s = row_of(mean, mean.xy, l.wall_iy), v = row_of(mean, var_xy, l.wall_iy);
    double sr = 0.0, rr = 0.0, rvr = 0.0, peak = 0.0;
    for (std::size_t j = 0; j < s.size() && j < l.wall_shape.size(); ++j) {
      const double r = l.wall_shape[j];
      sr += s[j] * r, rr += r * r, rvr += r * r * v[j];
      peak = std::max(peak, std::abs(r));
    }
    out[l.wall_at()] = rr > 0 ? std::abs(sr / rr) * peak : kNan;
    err[l.wall_at()] = rr > 0 && known ? std::sqrt(rvr) / rr * peak : kNan;
  }
  // Up–down symmetry pooled over the mirrored rows: ‖b + p a‖²/‖b‖² (p = +1 for the odd σ_xx,
  // σ_yy, −1 for the even σ_xy; statics.h symmetry), each square without its noise part.
  for (int c = 0; c < 3; ++c) {
    const std::vector<double>& v = c == 0 ? mean.xx : c == 1 ? mean.yy : mean.xy;
    const std::vector<double>& var = c == 0 ? var_xx : c == 1 ? var_yy : var_xy;
    const double p = c == 2 ? -1.0 : 1.0;
    double num = 0.0, num_noise = 0.0, den = 0.0, den_noise = 0.0, var_num = 0.0;
    for (const auto& [ib, ia] : l.mirrored) {
      const std::vector<double> b = row_of(mean, v, ib), a = row_of(mean, v, ia);
      const std::vector<double> vb = row_of(mean, var, ib), va = row_of(mean, var, ia);
      for (std::size_t j = 0; j < b.size(); ++j) {
        const double d = b[j] + p * a[j];
        num += d * d, num_noise += vb[j] + va[j], den += b[j] * b[j], den_noise += vb[j];
        var_num += 4.0 * std::max(d * d - vb[j] - va[j], 0.0) * (vb[j] + va[j]) + 2.0 * (vb[j] + va[j]) * (vb[j] + va[j]);
      }
    }
    const double d2 = den - den_noise;
    out[l.symmetry_at(c)] = d2 > 0 ? (num - num_noise) / d2 : kNan;
    err[l.symmetry_at(c)] = d2 > 0 && known ? std::sqrt(var_num) / d2 : kNan;
  }
  if (pass.errors) *pass.errors = std::move(err);
  return out;
}

/// The factor on a standard error estimated with `dof` degrees of freedom that makes ±error the
/// central 68.3 % interval: Student's t quantile at 0.8413 (1.837 for one, → 1 for many).
double student68(long dof) {
  static const double t[] = {1.8373, 1.3213, 1.1969, 1.1416, 1.1105, 1.0906, 1.0767, 1.0665, 1.0587, 1.0526,
                             1.0476, 1.0434, 1.0400, 1.0370, 1.0345, 1.0322, 1.0303, 1.0286, 1.0270, 1.0256};
  if (dof < 1) return kNan;
  return dof <= 20 ? t[dof - 1] : 1.0 + 0.51 / static_cast<double>(dof);
}

/// Mean and per-cell variance of the mean of fields[first, first + n) skipping `skip` (−1: none),
/// all on the same cells; the variance is `cell_var` / n (the spread of all the realisations, so a
/// subset of one still has it), or zero where cell_var is empty.
struct Mean {
  ResponseField field;
  std::vector<double> var_xx, var_yy, var_xy;
};

Mean mean_of(const std::vector<ResponseField>& fields, std::size_t n, long skip, const std::vector<double>* cell_var) {
  const ResponseField& f0 = fields.front();
  Mean m;
  m.field = f0;
  m.field.xx_error.clear(), m.field.yy_error.clear(), m.field.xy_error.clear();
  const std::size_t cells = f0.xx.size();
  FieldAccumulator axx(cells), ayy(cells), axy(cells), ax(f0.x.size());
  long used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<long>(i) == skip) continue;
    axx.add(fields[i].xx), ayy.add(fields[i].yy), axy.add(fields[i].xy), ax.add(fields[i].x);
    ++used;
  }
  m.field.xx = axx.mean(), m.field.yy = ayy.mean(), m.field.xy = axy.mean(), m.field.x = ax.mean();
  m.field.samples = used;
  for (int c = 0; c < 3; ++c) {
    std::vector<double>& v = c == 0 ? m.var_xx : c == 1 ? m.var_yy : m.var_xy;
    v.assign(cells, 0.0);
    if (cell_var)
      for (std::size_t j = 0; j < cells; ++j) v[j] = cell_var[c][j] / static_cast<double>(used);
  }
  return m;
}

/// The flat statistics of the first n fields, jackknifed (n ≥ 2) or with their fit errors (n = 1).
struct Jackknifed {
  std::vector<double> value, error, plain, bias;
};

Jackknifed jackknife(const Layout& l, const std::vector<ResponseField>& fields, std::size_t n) {
  Jackknifed j;
  if (n == 1) {
    const Mean m = mean_of(fields, 1, -1, nullptr);
    Pass pass;
    pass.errors = &j.error;
    j.plain = statistics(l, m.field, m.var_xx, m.var_yy, m.var_xy, pass);
    j.value = j.plain;
    j.bias.assign(j.plain.size(), kNan);
    return j;
  }
  // The spread of the realisations per cell: s², each component.
  std::vector<double> cell_var[3];
  {
    const std::size_t cells = fields.front().xx.size();
    FieldAccumulator a[3] = {FieldAccumulator(cells), FieldAccumulator(cells), FieldAccumulator(cells)};
    for (std::size_t i = 0; i < n; ++i) a[0].add(fields[i].xx), a[1].add(fields[i].yy), a[2].add(fields[i].xy);
    for (int c = 0; c < 3; ++c) {
      cell_var[c] = a[c].std_dev();
      for (double& v : cell_var[c]) v = std::isfinite(v) ? v * v : 0.0;
    }
  }
  const Mean all = mean_of(fields, n, -1, cell_var);
  std::vector<std::vector<double>> fits;
  std::vector<double> independent;  // the errors as if the cells were independent
  Pass first;
  first.fits = &fits;
  first.errors = &independent;
  j.plain = statistics(l, all.field, all.var_xx, all.var_yy, all.var_xy, first);
  const std::size_t s = j.plain.size();
  std::vector<std::vector<double>> loo;
  Pass again;
  again.starts = &fits;  // each resample's rows start from the full sample's fits
  for (std::size_t i = 0; i < n; ++i) {
    const Mean m = mean_of(fields, n, static_cast<long>(i), cell_var);
    loo.push_back(statistics(l, m.field, m.var_xx, m.var_yy, m.var_xy, again));
  }
  const double k = static_cast<double>(n);
  j.value.assign(s, kNan), j.error.assign(s, kNan), j.bias.assign(s, kNan);
  for (std::size_t q = 0; q < s; ++q) {
    double sum = 0.0;
    long finite = 0;
    for (const auto& v : loo)
      if (std::isfinite(v[q])) sum += v[q], ++finite;
    if (finite != static_cast<long>(n) || !std::isfinite(j.plain[q])) continue;  // undefined in some resample
    const double mean = sum / k;
    double ss = 0.0;
    for (const auto& v : loo) ss += (v[q] - mean) * (v[q] - mean);
    j.value[q] = k * j.plain[q] - (k - 1.0) * mean;
    j.bias[q] = j.plain[q] - j.value[q];
    // The jackknife's error has only k − 1 degrees of freedom (one at k = 2: it can come out
    // small by chance): widened by Student's factor, and never below the error the cells' own
    // spread gives (exact for independent cells; correlated cells make the jackknife's larger).
    const double jack = std::sqrt((k - 1.0) / k * ss) * student68(static_cast<long>(n) - 1);
    j.error[q] = std::isfinite(independent[q]) ? std::max(jack, independent[q]) : jack;
  }
  return j;
}

Estimate estimate(const Jackknifed& j, std::size_t q, long k) {
  Estimate e;
  e.value = j.value[q];
  e.error = j.error[q];
  e.plain = j.plain[q];
  e.bias = j.bias[q];
  e.realizations = k;
  return e;
}

/// A misfit from its squared estimate: √ of the value, the error carried through the square root
/// (when the squared misfit is not resolved from zero, the interval up to √(m² + δ)).
Estimate misfit(const Jackknifed& j, std::size_t q, long k) {
  Estimate sq = estimate(j, q, k), e = sq;
  auto root = [](double v) { return std::isfinite(v) ? std::sqrt(std::max(v, 0.0)) : kNan; };
  e.value = root(sq.value);
  e.plain = root(sq.plain);
  e.bias = e.plain - e.value;
  if (k == 1) {
    e.error = kNan;
    e.bias = kNan;
  } else if (std::isfinite(sq.error)) {
    e.error = sq.value > sq.error ? sq.error / (2.0 * e.value) : root(sq.value + sq.error) - e.value;
  }
  return e;
}

StaticEstimates assemble(const Layout& l, const std::vector<ResponseField>& fields) {
  const std::size_t n = fields.size();
  const long k = static_cast<long>(n);
  const Jackknifed j = jackknife(l, fields, n);
  StaticEstimates e;
  e.method = n > 1 ? "jackknife over realisations" : "fit (one run)";
  e.realizations = k;
  e.width_slope_below = estimate(j, 0, k);
  e.width_slope_above = estimate(j, 1, k);
  e.row_y = l.row_y;
  for (std::size_t r = 0; r < l.rows(); ++r) {
    e.row_width.push_back(estimate(j, l.width_at(r), k));
    e.row_peak.push_back(estimate(j, l.peak_at(r), k));
  }
  for (std::size_t r = 0; r < l.references.size(); ++r) {
    e.references.push_back(l.references[r].name);
    e.misfit_xx.push_back(misfit(j, l.misfit_at(r, 0), k));
    e.misfit_yy.push_back(misfit(j, l.misfit_at(r, 1), k));
    e.misfit_xy.push_back(misfit(j, l.misfit_at(r, 2), k));
  }
  if (!l.mirrored.empty()) {
    e.symmetry_xx = misfit(j, l.symmetry_at(0), k);
    e.symmetry_yy = misfit(j, l.symmetry_at(1), k);
    e.symmetry_xy = misfit(j, l.symmetry_at(2), k);
  }
  if (!l.wall_shape.empty()) {
    e.wall_shear = estimate(j, l.wall_at(), k);
    e.wall_row_y = static_cast<double>(l.wall_iy);
  }
  // Convergence of W/|y| below: the first ⌈K/4⌉, ⌈K/2⌉ realisations, then all.
  std::vector<std::size_t> sizes;
  for (std::size_t m : {(n + 3) / 4, (n + 1) / 2})
    if (m >= 1 && m < n && (sizes.empty() || sizes.back() != m)) sizes.push_back(m);
  for (const std::size_t m : sizes) e.width_convergence.push_back({static_cast<long>(m), estimate(jackknife(l, fields, m), 0, static_cast<long>(m))});
  e.width_convergence.push_back({k, e.width_slope_below});
  const Estimate& last = e.width_slope_below;
  for (const ConvergencePoint& p : e.width_convergence) {
    if (p.realizations == k || !std::isfinite(p.estimate.error)) continue;
    // Nested samples: the difference's variance is about e_m² − e_K²; at least a quarter of e_m².
    const double e2 = p.estimate.error * p.estimate.error, l2 = std::isfinite(last.error) ? last.error * last.error : 0.0;
    const double allowed = 2.0 * std::sqrt(std::max(e2 - l2, 0.25 * e2));
    if (!(std::abs(p.estimate.value - last.value) <= allowed)) e.settled = false;
  }
  return e;
}

}  // namespace

std::vector<ResponseField> on_common_cells(const std::vector<ResponseField>& fields) {
  if (fields.empty()) throw InputError("estimates: no realisation");
  ResponseField common = average_fields(fields);  // its index range is the intersection
  std::vector<ResponseField> out;
  for (const ResponseField& f : fields) {
    ResponseField c;
    c.ix_min = common.ix_min, c.iy_min = common.iy_min, c.nx = common.nx, c.ny = common.ny;
    const std::size_t cells = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
    c.xx.resize(cells), c.yy.resize(cells), c.xy.resize(cells);
    for (int iy = c.iy_min; iy < c.iy_min + c.ny; ++iy)
      for (int ix = c.ix_min; ix < c.ix_min + c.nx; ++ix) {
        const std::size_t src = f.index(ix, iy), dst = c.index(ix, iy);
        c.xx[dst] = f.xx[src], c.yy[dst] = f.yy[src], c.xy[dst] = f.xy[src];
      }
    for (int ix = c.ix_min; ix < c.ix_min + c.nx; ++ix) c.x.push_back(f.x[static_cast<std::size_t>(ix - f.ix_min)]);
    out.push_back(std::move(c));
  }
  return out;
}

StaticEstimates static_estimates(const std::vector<ResponseField>& fields, const StaticAnalysis& mean_statics,
                                 const Geometry& geometry) {
  return assemble(layout_of(mean_statics, geometry), on_common_cells(fields));
}

}  // namespace granwave::analysis

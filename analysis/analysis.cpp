#include "analysis/analysis.h"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "granwave_version.h"
#include "probes/coarse_grain.h"
#include "probes/h5.h"
#include "sim/errors.h"

namespace granwave::analysis {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const std::vector<std::string> kEventKinds = {"A", "B", "A'", "B'"};

bool finite(double v) { return std::isfinite(v); }

/// A number for humans: %.*g, "n/a" when not finite.
std::string num(double v, int precision = 4) {
  if (!finite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

/// value ± error, "n/a" parts when not finite.
std::string pm(double v, double e, int precision = 4) {
  if (!finite(e)) return num(v, precision);
  return num(v, precision) + " ± " + num(e, 2);
}

WaveSpeed nan_speed() {
  WaveSpeed w;
  w.speed = w.speed_error = w.delay = w.delay_error = kNan;
  w.fit.intercept = w.fit.slope = w.fit.intercept_error = w.fit.slope_error = kNan;
  w.fit.points = 0;
  return w;
}

// ---------------------------------------------------------------------------------------------
// Reading

std::string attr_string(const h5::File& f, const std::string& obj, const std::string& name,
                        const std::string& fallback) {
  return f.has_attr(obj, name) ? f.read_attr_string(obj, name) : fallback;
}

double attr_double(const h5::File& f, const std::string& obj, const std::string& name, double fallback) {
  return f.has_attr(obj, name) ? f.read_attr_double(obj, name) : fallback;
}

double required_attr(const h5::File& f, const std::string& obj, const std::string& name) {
  if (!f.exists(obj) || !f.has_attr(obj, name))
    throw InputError(f.path() + ": missing attribute " + obj + "@" + name + " (run.h5 layout: probes/run_file.h)");
  const double v = f.read_attr_double(obj, name);
  if (!finite(v)) throw InputError(f.path() + ": attribute " + obj + "@" + name + " is not a finite number");
  return v;
}

std::vector<double> required(const h5::File& f, const std::string& name) {
  if (!f.exists(name)) throw InputError(f.path() + ": missing dataset " + name + " (run.h5 layout: probes/run_file.h)");
  return f.read_doubles(name);
}

/// Locates the walls from the reference packing; heights in l relative to the force.
void locate_walls(const h5::File& f, RunInfo& in, int iy_min, int ny) {
  const double grid_lo = iy_min - 0.5, grid_hi = iy_min + ny - 0.5;
  in.wall_bottom = grid_lo;
  in.wall_top = grid_hi;
  in.wall_source = "grid edges (no wall grains in /reference)";
  if (!f.exists("/reference/y") || !f.exists("/reference/is_wall")) return;
  const std::vector<double> y = f.read_doubles("/reference/y");
  const std::vector<std::uint8_t> wall = f.read_bytes("/reference/is_wall");
  if (y.size() != wall.size() || y.empty()) return;
  const std::size_t n = y.size();
  std::vector<char> touching(n, 0);
  bool have_contacts = false;
  if (f.exists("/reference/contact_i") && f.exists("/reference/contact_j")) {
    const std::vector<int> ci = f.read_ints("/reference/contact_i"), cj = f.read_ints("/reference/contact_j");
    if (ci.size() == cj.size()) {
      for (std::size_t k = 0; k < ci.size(); ++k) {
        const long a = ci[k], b = cj[k];
        if (a < 0 || b < 0 || std::size_t(a) >= n || std::size_t(b) >= n) continue;
        if (wall[a] && !wall[b]) touching[a] = 1, have_contacts = true;
        if (wall[b] && !wall[a]) touching[b] = 1, have_contacts = true;
      }
    }
  }
  const double oy = in.cell > 0 ? 1.0 / in.cell : 0.0;
  double sb = 0, st = 0, mb = -std::numeric_limits<double>::infinity(), mt = std::numeric_limits<double>::infinity();
  long nb = 0, nt = 0;
  const double origin = f.read_attr_double("/grid", "origin_y");
  for (std::size_t a = 0; a < n; ++a) {
    if (!wall[a]) continue;
    const double h = (y[a] - origin) * oy;  // [l]
    if (h < 0) {
      mb = std::max(mb, h);
      if (touching[a]) sb += h, ++nb;
    } else {
      mt = std::min(mt, h);
      if (touching[a]) st += h, ++nt;
    }
  }
  if (have_contacts && nb > 0 && nt > 0) {
    in.wall_bottom = sb / nb;
    in.wall_top = st / nt;
    in.wall_source = "mean height of the wall grains touching mobile grains (/reference)";
  } else if (finite(mb) && finite(mt)) {
    in.wall_bottom = mb;
    in.wall_top = mt;
    in.wall_source = "innermost wall-grain centres (/reference)";
  }
}

/// The period from the reference contacts that cross the seam (NaN if none): for touching grains
/// L_x = |Δx| + √((R_i + R_j)² − Δy²), exact up to the overlap; the median over those contacts.
double seam_period(const h5::File& f) {
  for (const char* name : {"/reference/x", "/reference/y", "/reference/radius", "/reference/contact_i", "/reference/contact_j"})
    if (!f.exists(name)) return kNan;
  const auto x = f.read_doubles("/reference/x"), y = f.read_doubles("/reference/y"), r = f.read_doubles("/reference/radius");
  const auto ci = f.read_ints("/reference/contact_i"), cj = f.read_ints("/reference/contact_j");
  if (x.size() != y.size() || x.size() != r.size() || x.empty() || ci.size() != cj.size()) return kNan;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double span = *hi - *lo;
  std::vector<double> est;
  for (std::size_t k = 0; k < ci.size(); ++k) {
    const long a = ci[k], b = cj[k];
    if (a < 0 || b < 0 || std::size_t(a) >= x.size() || std::size_t(b) >= x.size()) continue;
    const double dx = std::abs(x[a] - x[b]), dy = y[a] - y[b], reach = r[a] + r[b];
    if (dx > 0.5 * span && std::abs(dy) < reach) est.push_back(dx + std::sqrt(reach * reach - dy * dy));
  }
  if (est.empty()) return kNan;
  std::nth_element(est.begin(), est.begin() + long(est.size() / 2), est.end());
  return est[est.size() / 2];
}

std::vector<std::vector<double>> split_columns(const std::vector<double>& flat, std::size_t rows, std::size_t cols) {
  std::vector<std::vector<double>> out(cols, std::vector<double>(rows));
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) out[c][r] = flat[r * cols + c];
  return out;
}

}  // namespace

double RunInfo::force() const { return std::hypot(force_x, force_y); }

void write_strings(h5::File& file, const std::string& name, const std::vector<std::string>& values,
                   const std::string& units, const std::string& description) {
  const auto slash = name.find_last_of('/');
  if (slash != std::string::npos && slash > 0) file.ensure_group(name.substr(0, slash));
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hsize_t dims[1] = {values.size()};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t d = H5Dcreate2(file.id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = d < 0 ? -1 : 0;
  if (d >= 0 && !values.empty()) {
    std::vector<const char*> ptr;
    for (const std::string& s : values) ptr.push_back(s.c_str());
    st = H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptr.data());
  }
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
  H5Tclose(type);
  if (st < 0) throw std::runtime_error("HDF5: write string dataset " + name);
  file.attr(name, "units", units);
  file.attr(name, "description", description);
}

RunData read_run(const std::string& path) {
  const h5::File f = h5::File::open(path);
  RunData run;
  RunInfo& in = run.info;
  in.path = path;
  if (!f.has_attr("/", "scene"))
    throw InputError(path + ": missing root attribute 'scene' (the resolved scene); is this a granwave run.h5?");
  in.scene_text = f.read_attr_string("/", "scene");
  in.scene_name = attr_string(f, "/", "scene_name", "");
  in.status = attr_string(f, "/", "status", "unknown");
  in.granwave_version = attr_string(f, "/", "granwave_version", "unknown");
  in.git_hash = attr_string(f, "/", "git_hash", "unknown");
  in.seed = f.has_attr("/", "seed") ? f.read_attr_integer("/", "seed", std::numeric_limits<long>::min(),
                                                         std::numeric_limits<long>::max())
                                     : 0;
  // The name with its unit suffix; earlier versions wrote the bare name.
  auto named = [&](const std::string& name, const std::string& suffix) {
    return f.has_attr("/", name + suffix) || !f.has_attr("/", name) ? name + suffix : name;
  };
  in.force_x = required_attr(f, "/", named("force_x", "_N"));
  in.force_y = required_attr(f, "/", named("force_y", "_N"));
  in.mean_force = attr_double(f, "/", named("mean_force", "_N"), kNan);
  in.timestep = attr_double(f, "/", named("timestep", "_s"), kNan);
  in.friction = required_attr(f, "/", "friction");
  in.damping = attr_double(f, "/", named("damping", "_per_s"), kNan);
  if (!(in.force() > 0)) throw InputError(path + ": the point force (force_x_N, force_y_N) is zero");

  // Grid.
  in.cell = required_attr(f, "/grid", "cell");
  if (!(in.cell > 0)) throw InputError(path + ": /grid@cell must be > 0");
  const double ox = required_attr(f, "/grid", "origin_x"), oy = required_attr(f, "/grid", "origin_y");
  const auto grid_int = [&](const char* name) {
    required_attr(f, "/grid", name);  // present and finite
    const int lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
    return static_cast<int>(f.read_attr_integer("/grid", name, lo, hi));
  };
  const int ix_min = grid_int("ix_min"), iy_min = grid_int("iy_min"), nx = grid_int("nx"), ny = grid_int("ny");
  if (nx <= 0 || ny <= 0) throw InputError(path + ": /grid has no cells (nx = " + std::to_string(nx) + ", ny = " + std::to_string(ny) + ")");
  in.lx = nx * in.cell;
  in.lx_source = "nx*cell (upper bound: the run file stores no period and no contact crosses the seam)";
  if (const double seam = seam_period(f); seam > (nx - 2 - 1e-6) * in.cell && seam <= (nx + 1e-6) * in.cell) {
    in.lx = seam;
    in.lx_source = "reference contacts across the periodic seam";
  }
  if (f.has_attr("/grid", "lx")) {
    in.lx = f.read_attr_double("/grid", "lx");
    in.lx_source = "/grid@lx";
  } else if (f.exists("/box")) {
    const auto box = f.read_doubles("/box");
    if (!box.empty() && box[0] > 0) {
      in.lx = box[0];
      in.lx_source = "/box";
    }
  }
  if (!(in.lx > 0)) throw InputError(path + ": the period in x must be > 0");

  // Static field, per unit force: read first, so nx x ny is known to be the grid of the file.
  probes::ResponseField& fld = run.field;
  fld.ix_min = ix_min;
  fld.iy_min = iy_min;
  fld.nx = nx;
  fld.ny = ny;
  const double scale = in.cell / in.force();
  for (auto [name, dst] : {std::pair{"/static/sigma_xx", &fld.xx}, {"/static/sigma_yy", &fld.yy}, {"/static/sigma_xy", &fld.xy}}) {
    *dst = required(f, name);
    if (dst->size() != std::size_t(nx) * std::size_t(ny))
      throw InputError(path + ": " + name + " has " + std::to_string(dst->size()) + " values, expected ny x nx = " +
                       std::to_string(std::size_t(nx) * std::size_t(ny)));
    for (double& v : *dst) v *= scale;
  }

  // The grid spans the period: nx = 2M + 1 cells with M = ⌈lx/2l − 1/2⌉ (probes::make_periodic_grid).
  if (!(in.lx <= (nx + 2.0) * in.cell))
    throw InputError(path + ": the period in x, " + num(in.lx) + " m (" + in.lx_source + "), is wider than the " +
                     std::to_string(nx) + " cells of /grid");

  // Column centroids: a periodic grid's seam columns may be clipped.
  std::vector<double> cx(static_cast<std::size_t>(nx));
  for (int i = 0; i < nx; ++i) cx[static_cast<std::size_t>(i)] = ix_min + i;
  {
    const probes::CellGrid g = probes::make_periodic_grid(ox, oy, in.cell, in.lx, oy, oy);
    if (g.nx == nx && g.ix_min == ix_min)
      for (int i = 0; i < nx; ++i) cx[static_cast<std::size_t>(i)] = g.centre_x(ix_min + i);
  }
  fld.x = cx;

  locate_walls(f, in, iy_min, ny);
  if (!(in.wall_bottom < 0 && in.wall_top > 0))
    throw InputError(path + ": the force is not between the walls (bottom " + num(in.wall_bottom) + " l, top " +
                     num(in.wall_top) + " l relative to it)");

  // Probes.
  if (f.exists("/probes/position")) {
    const auto pos = f.read_doubles("/probes/position");
    if (pos.size() % 2) throw InputError(path + ": /probes/position must be P x 2");
    const std::size_t P = pos.size() / 2;
    for (std::size_t p = 0; p < P; ++p) {
      run.probe_x.push_back(pos[2 * p]);
      run.probe_y.push_back(pos[2 * p + 1]);
    }
    if (P > 0) {
      run.time = required(f, "/probes/time");
      const std::size_t T = run.time.size();
      for (std::size_t i = 1; i < T; ++i)
        if (!(run.time[i] > run.time[i - 1]))
          throw InputError(path + ": /probes/time is not strictly increasing at sample " + std::to_string(i));
      for (auto [name, dst] : {std::pair{"/probes/sigma_xx", &run.sigma_xx}, {"/probes/sigma_yy", &run.sigma_yy},
                               {"/probes/sigma_xy", &run.sigma_xy}}) {
        const auto flat = required(f, name);
        if (flat.size() != T * P)
          throw InputError(path + ": " + name + " has " + std::to_string(flat.size()) + " values, expected T x P = " +
                           std::to_string(T) + " x " + std::to_string(P));
        *dst = split_columns(flat, T, P);
      }
    }
  }

  // Events.
  if (f.exists("/events/kind")) {
    const auto kind = f.read_strings("/events/kind");
    const std::size_t E = kind.size();
    const auto rule = f.exists("/events/rule") ? f.read_strings("/events/rule") : std::vector<std::string>(E);
    const auto step = f.exists("/events/step") ? f.read_doubles("/events/step") : std::vector<double>(E, 0.0);
    const auto time = required(f, "/events/time");
    const auto probe = required(f, "/events/probe");
    const auto value = f.exists("/events/value") ? f.read_doubles("/events/value") : std::vector<double>(E, kNan);
    if (rule.size() != E || step.size() != E || time.size() != E || probe.size() != E || value.size() != E)
      throw InputError(path + ": the /events columns have different lengths");
    for (std::size_t e = 0; e < E; ++e) {
      if (!(std::abs(step[e]) < 9e18 && std::abs(probe[e]) <= std::numeric_limits<int>::max()))
        throw InputError(path + ": /events row " + std::to_string(e) + " has a step or probe index out of range");
      run.events.push_back({kind[e], rule[e], static_cast<long>(step[e]), time[e], static_cast<int>(probe[e]), value[e]});
    }
  }
  return run;
}

probes::EventRules event_rules(const EventSpec& spec, double force, double cell) {
  probes::EventRules r;
  r.arrival_fraction = spec.arrival_fraction;
  r.noise_factor = spec.noise_factor;
  r.min_amplitude = spec.threshold * force / cell;
  r.peak_window = spec.peak_window;
  r.settle_window = spec.settle_window;
  r.smooth_window = spec.smooth_window;
  r.rise_fraction = spec.rise_fraction;
  r.arrival_tolerance = spec.arrival_tolerance;
  return r;
}

AnalysisOptions analysis_options(const Scene& scene, const RunInfo& info) {
  AnalysisOptions o;
  o.rules = event_rules(scene.events, info.force(), info.cell);
  return o;
}

Geometry geometry_of(const RunInfo& info, double nu) {
  Geometry g;
  g.lx = info.lx / info.cell;
  g.force_height = -info.wall_bottom;
  g.strip_height = info.wall_top - info.wall_bottom;
  g.nu = nu;
  g.rough = info.friction > 0;
  return g;
}

// ---------------------------------------------------------------------------------------------
// Waves

namespace {

/// Central differences (one-sided at the ends) [unit/s].
std::vector<double> derivative(const std::vector<double>& x, double dt) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (x[1] - x[0]) / dt;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt;
  for (std::size_t i = 1; i + 1 < n; ++i) d[i] = (x[i + 1] - x[i - 1]) / (2 * dt);
  return d;
}

/// Linear interpolation of (t, x) at the times u (t increasing; clamped at the ends).
std::vector<double> interpolate(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& u) {
  std::vector<double> out(u.size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    while (j + 2 < t.size() && t[j + 1] < u[i]) ++j;
    const double a = std::clamp((u[i] - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    out[i] = x[j] + a * (x[j + 1] - x[j]);
  }
  return out;
}

/// c from arrival times; NaN speed (with a note) if fewer than two distinct distances.
WaveSpeed speed_from(const std::vector<double>& distance, const std::vector<double>& time, const std::string& what,
                     std::vector<std::string>& notes) {
  std::vector<double> d, t;
  for (std::size_t i = 0; i < distance.size(); ++i)
    if (finite(distance[i]) && finite(time[i])) d.push_back(distance[i]), t.push_back(time[i]);
  try {
    if (d.size() < 2) throw InputError("fewer than two probes with an arrival");
    return wave_speed_from_arrivals(d, t);
  } catch (const InputError& e) {
    notes.push_back("wave speed (" + what + "): not computed: " + e.what());
    return nan_speed();
  }
}

}  // namespace

WaveAnalysis analyze_waves(const RunData& run, const AnalysisOptions& o) {
  WaveAnalysis w;
  w.envelope = w.correlation = w.front = nan_speed();
  const std::size_t P = run.probe_x.size();
  if (P == 0 || run.time.size() < 8) {
    w.notes.push_back(P == 0 ? "the run has no probes" : "the probe series has fewer than 8 samples");
    return w;
  }
  const RunInfo& in = run.info;
  const std::vector<double>& t_orig = run.time;
  std::vector<double> t = run.time;
  const std::size_t T = t.size();
  double dt = (t.back() - t.front()) / double(T - 1);
  double worst = 0;
  for (std::size_t i = 0; i < T; ++i) worst = std::max(worst, std::abs(t[i] - (t.front() + double(i) * dt)));
  std::vector<double> uniform;
  if (worst > 1e-3 * dt) {  // resample on the median interval (robust to a stray short one)
    std::vector<double> steps;
    for (std::size_t i = 1; i < T; ++i) steps.push_back(t[i] - t[i - 1]);
    std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
    const double step = steps[steps.size() / 2];
    const std::size_t n = static_cast<std::size_t>(std::floor((t.back() - t.front()) / step)) + 1;
    uniform.resize(n);
    for (std::size_t i = 0; i < n; ++i) uniform[i] = t.front() + double(i) * step;
    dt = step;
    w.resampled = true;
    w.notes.push_back("probe times are not uniform (worst deviation " + num(worst) + " s): series interpolated linearly "
                      "onto a uniform step of " + num(step) + " s");
  }
  auto get = [&](const std::vector<double>& x) { return w.resampled ? interpolate(t_orig, x, uniform) : x; };
  if (w.resampled) t = uniform;
  w.dt = dt;
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), -1e-9 * dt) - t.begin());
  if (first >= t.size() || t.size() - first < 8) {
    w.notes.push_back("fewer than 8 samples after the force was switched on");
    return w;
  }
  w.duration = t.back() - std::max(0.0, t[first]);

  std::vector<std::vector<double>> deriv(P);
  std::vector<double> distance(P);
  for (std::size_t p = 0; p < P; ++p) {
    ProbeWaves pw;
    pw.x = run.probe_x[p];
    pw.y = run.probe_y[p];
    pw.distance = std::hypot(pw.x, pw.y) * in.cell;
    pw.wall_distance = (pw.y < 0 ? pw.y - in.wall_bottom
                        : pw.y > 0 ? in.wall_top - pw.y
                                   : std::min(-in.wall_bottom, in.wall_top)) * in.cell;
    distance[p] = pw.distance;
    const std::vector<double> s = get(run.sigma_yy[p]);
    double base = 0;
    if (first > 0) {
      for (std::size_t i = 0; i < first; ++i) base += s[i];
      base /= double(first);
    } else {
      base = s[0];
    }
    std::vector<double> r(s.begin() + long(first), s.end());
    for (double& v : r) v -= base;

    SpectrumOptions so;
    so.window = o.window;
    so.baseline = SpectralBaseline::final_value;
    pw.spectrum = amplitude_spectrum(r, dt, so);
    // Peaks ranked in the spectrum of dσ/dt, |X(f)|·2πf: a step's 1/f background and the ripple
    // the echo adds at low frequency would otherwise outrank the oscillations.
    Spectrum rate = pw.spectrum;
    for (std::size_t k = 0; k < rate.amplitude.size(); ++k) rate.amplitude[k] *= rate.frequency[k];
    pw.dominant = dominant_frequencies(rate, o.dominant_count);
    for (SpectralPeak& pk : pw.dominant) pk.amplitude = pk.frequency > 0 ? pk.amplitude / pk.frequency : kNan;

    deriv[p] = derivative(r, dt);
    pw.arrival_envelope = envelope_arrival_time(deriv[p], dt, t[first], o.envelope_fraction);

    // Offline events with what the run knew (as the recorder sets it up): the force at t0 = 0, a
    // response of exactly 0 before it, the probe's distances, and the sign of the response from
    // the force's direction: compression below a downward force, dilatation above it.
    probes::ResponseContext ctx;
    ctx.t0 = 0.0;
    ctx.sigma_t0 = 0.0;
    ctx.distance = pw.distance;
    if (pw.wall_distance > 0) ctx.wall_distance = pw.wall_distance;
    const bool down = in.force_y < 0;
    ctx.sign = (pw.y < 0) == down ? 1 : -1;
    pw.offline = probes::detect_events(t, s, ctx, o.rules);
    pw.arrival_front = pw.offline.front ? pw.offline.front->time : kNan;
    w.probes.push_back(std::move(pw));
  }

  // Cross-correlation with the probe nearest the force, over the direct passage only (from the
  // force to two peak windows after the latest A), so the reverberations that follow do not
  // decide the lag; the whole series if no probe has an A.
  w.reference_probe = static_cast<int>(std::min_element(distance.begin(), distance.end()) - distance.begin());
  const ProbeWaves& ref = w.probes[static_cast<std::size_t>(w.reference_probe)];
  double last_a = -std::numeric_limits<double>::infinity();
  for (const ProbeWaves& pw : w.probes)
    for (const probes::ResponseEvent& ev : pw.offline.events)
      if (ev.kind == "A") last_a = std::max(last_a, ev.time);
  std::size_t window = deriv.front().size();
  if (finite(last_a)) {
    w.correlation_window = last_a + 2 * o.rules.peak_window - t[first];
    window = std::min(window, static_cast<std::size_t>(std::ceil(w.correlation_window / dt)) + 1);
  } else {
    w.correlation_window = t.back() - t[first];
  }
  for (auto& d : deriv) d.resize(std::min(d.size(), window));
  for (std::size_t p = 0; p < P; ++p) {
    ProbeWaves& pw = w.probes[p];
    if (static_cast<int>(p) == w.reference_probe) {
      pw.arrival_correlation = pw.arrival_envelope;
      pw.correlation_coefficient = 1.0;
      continue;
    }
    try {
      const CorrelationLag lag =
          correlation_lag(deriv[static_cast<std::size_t>(w.reference_probe)], deriv[p], dt, w.correlation_window);
      pw.arrival_correlation = ref.arrival_envelope + lag.lag;
      pw.correlation_coefficient = lag.coefficient;
    } catch (const InputError& e) {
      pw.arrival_correlation = pw.correlation_coefficient = kNan;
      w.notes.push_back("probe " + std::to_string(p) + ": no cross-correlation: " + e.what());
    }
  }
  std::vector<double> te, tc, tf;
  for (const ProbeWaves& pw : w.probes) {
    te.push_back(pw.arrival_envelope);
    tc.push_back(pw.arrival_correlation);
    tf.push_back(pw.arrival_front);
  }
  w.envelope = speed_from(distance, te, "envelope", w.notes);
  w.correlation = speed_from(distance, tc, "cross-correlation", w.notes);
  w.front = speed_from(distance, tf, "event front", w.notes);

  // Offline events against the stored ones.
  for (const StoredEvent& e : run.events)
    if (e.probe >= 0 && std::find(kEventKinds.begin(), kEventKinds.end(), e.kind) != kEventKinds.end())
      w.has_stored_events = true;
  const double tol = o.event_tolerance * dt;
  bool all = w.has_stored_events;
  for (std::size_t p = 0; p < P; ++p) {
    ProbeWaves& pw = w.probes[p];
    bool ok = true;
    for (const std::string& kind : kEventKinds) {
      EventCheck c;
      c.kind = kind;
      c.offline_time = c.stored_time = c.offline_value = c.stored_value = c.delta = kNan;
      for (const probes::ResponseEvent& ev : pw.offline.events)
        if (ev.kind == kind) {
          c.offline_found = true;
          c.offline_time = ev.time;
          c.offline_value = ev.value;
          break;
        }
      for (const StoredEvent& ev : run.events)
        if (ev.probe == static_cast<int>(p) && ev.kind == kind) {
          c.stored_found = true;
          c.stored_time = ev.time;
          c.stored_value = ev.value;
          pw.has_stored = true;
          break;
        }
      if (c.offline_found && c.stored_found) c.delta = c.offline_time - c.stored_time;
      c.match = c.offline_found == c.stored_found && (!c.offline_found || std::abs(c.delta) <= tol);
      ok = ok && c.match;
      pw.checks.push_back(c);
    }
    pw.events_match = w.has_stored_events && ok;
    all = all && ok;
  }
  w.events_match = all;
  if (!w.has_stored_events) w.notes.push_back("the run stored no A/B/A'/B' events: nothing to compare with");
  return w;
}

// ---------------------------------------------------------------------------------------------
// Statics

namespace {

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
      if (finite(e) && e > 0) floor_err = std::min(floor_err, e);
  for (Profile& p : profiles) {
    if (!finite(floor_err) || p.error.size() != p.value.size()) {
      p.error.clear();
      continue;
    }
    for (double& e : p.error)
      if (!(finite(e) && e > 0)) e = floor_err;
  }
  const bool any_empty = std::any_of(profiles.begin(), profiles.end(), [](const Profile& p) { return p.error.empty(); });
  if (any_empty)
    for (Profile& p : profiles) p.error.clear();
}

const char* walls_name(bool rough) { return rough ? "rough" : "smooth"; }

}  // namespace

StaticAnalysis analyze_static(const probes::ResponseField& f, const Geometry& g, const AnalysisOptions& o) {
  f.validate("static field");
  if (!(g.lx > 0 && g.force_height > 0 && g.strip_height > g.force_height))
    throw InputError("static analysis: the geometry must have Lx > 0 and the force strictly between the walls (h0 = " +
                     num(g.force_height) + " l, H = " + num(g.strip_height) + " l)");
  StaticAnalysis sa;
  sa.x = f.x;
  const double y_lo = -g.force_height + o.wall_margin, y_hi = g.strip_height - g.force_height - o.wall_margin;
  for (int iy = f.iy_min; iy < f.iy_min + f.ny; ++iy) {
    const double y = iy;
    if (iy == 0 || y < y_lo || y > y_hi) continue;
    RowProfile row;
    row.y = y;
    row.iy = iy;
    const std::size_t off = f.index(f.ix_min, iy), n = static_cast<std::size_t>(f.nx);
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
      for (double x : *v) ok = ok && finite(x);
    if (!ok) {
      sa.notes.push_back("row y = " + std::to_string(iy) + " l has non-finite values: skipped");
      continue;
    }
    std::vector<double> pos = row.yy;
    if (y > 0)
      for (double& v : pos) v = -v;
    row.fwhm = fwhm(f.x, pos);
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
    (r.y < 0 ? wb : wa).push_back(r.fwhm.width);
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
  sa.symmetry_xx = probes::scalar_stats(sxx);
  sa.symmetry_yy = probes::scalar_stats(syy);
  sa.symmetry_xy = probes::scalar_stats(sxy);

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
      std::vector<double> rdb, rwb, rda, rwa;
      std::vector<std::vector<double>> ref_xx, ref_yy, ref_xy;
      for (std::size_t i = 0; i < depths.size(); ++i) {
        rc.xx.push_back(sol.row(sol.sigma_xx, i));
        rc.yy.push_back(sol.row(sol.sigma_yy, i));
        rc.xy.push_back(sol.row(sol.sigma_xy, i));
        std::vector<double> pos = rc.yy.back();
        if (rc.y[i] > 0)
          for (double& v : pos) v = -v;
        rc.fwhm.push_back(fwhm(f.x, pos).width);
        (rc.y[i] < 0 ? rdb : rda).push_back(std::abs(rc.y[i]));
        (rc.y[i] < 0 ? rwb : rwa).push_back(rc.fwhm.back());
        if (rc.y[i] < 0) {
          ref_xx.push_back(rc.xx.back());
          ref_yy.push_back(rc.yy.back());
          ref_xy.push_back(rc.xy.back());
        }
      }
      rc.slope_below = width_slope(rdb, rwb);
      rc.slope_above = width_slope(rda, rwa);
      rc.rms_xx = relative_rms(sim_xx, ref_xx);
      rc.rms_yy = relative_rms(sim_yy, ref_yy);
      rc.rms_xy = relative_rms(sim_xy, ref_xy);
      sa.references.push_back(std::move(rc));
    }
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
    if (finite(r.rms_yy) && r.rms_yy < best) best = r.rms_yy, sa.closest = r.name;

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

Analysis analyze_run(const RunData& run, double nu, const AnalysisOptions& options) {
  Analysis a;
  a.kind = "run";
  a.info = run.info;
  a.options = options;
  a.geometry = geometry_of(run.info, nu);
  if (run.info.status != "complete")
    a.notes.push_back("the run's status is '" + run.info.status + "', not 'complete': its static field may not be final");
  a.waves = analyze_waves(run, options);
  a.statics = analyze_static(run.field, a.geometry, options);
  return a;
}

// ---------------------------------------------------------------------------------------------
// JSON

Json Json::object() {
  Json j;
  j.type_ = Type::object;
  return j;
}

Json Json::array() {
  Json j;
  j.type_ = Type::array;
  return j;
}

Json Json::numbers(const std::vector<double>& v) {
  Json j = array();
  for (double x : v) j.push(x);
  return j;
}

Json& Json::set(const std::string& key, Json value) {
  if (type_ != Type::object) throw std::logic_error("Json::set on a non-object");
  for (auto& m : members_)
    if (m.first == key) {
      m.second = std::move(value);
      return *this;
    }
  members_.emplace_back(key, std::move(value));
  return *this;
}

Json& Json::push(Json value) {
  if (type_ != Type::array) throw std::logic_error("Json::push on a non-array");
  items_.push_back(std::move(value));
  return *this;
}

const Json& Json::at(const std::string& key) const {
  for (const auto& m : members_)
    if (m.first == key) return m.second;
  throw std::out_of_range("Json: no key '" + key + "'");
}

bool Json::has(const std::string& key) const {
  for (const auto& m : members_)
    if (m.first == key) return true;
  return false;
}

namespace {
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}
}  // namespace

void Json::write(std::string& out, int indent, int depth) const {
  const std::string pad = indent > 0 ? "\n" + std::string(std::size_t(indent * (depth + 1)), ' ') : "";
  const std::string end = indent > 0 ? "\n" + std::string(std::size_t(indent * depth), ' ') : "";
  switch (type_) {
    case Type::null: out += "null"; break;
    case Type::boolean: out += bool_ ? "true" : "false"; break;
    case Type::number: {
      if (!finite(number_)) {
        out += "null";
      } else {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.12g", number_);
        out += buf;
      }
      break;
    }
    case Type::string: escape(out, string_); break;
    case Type::array: {
      // Arrays of scalars stay on one line.
      const bool flat = std::all_of(items_.begin(), items_.end(), [](const Json& j) {
        return j.type_ != Type::array && j.type_ != Type::object;
      });
      out += '[';
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) out += flat ? ", " : ",";
        if (!flat) out += pad;
        items_[i].write(out, indent, depth + 1);
      }
      if (!flat && !items_.empty()) out += end;
      out += ']';
      break;
    }
    case Type::object: {
      out += '{';
      for (std::size_t i = 0; i < members_.size(); ++i) {
        if (i) out += ',';
        out += pad;
        escape(out, members_[i].first);
        out += indent > 0 ? ": " : ":";
        members_[i].second.write(out, indent, depth + 1);
      }
      if (!members_.empty()) out += end;
      out += '}';
      break;
    }
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  write(out, indent, 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// summary.json

namespace {

/// Suffix of a fit parameter's unit in summary.json.
std::string param_key(const std::string& name) {
  if (name == "D" || name == "w") return name + "_l";
  return name;  // c [-], amplitude [f]
}

Json fit_json(const FitResult& r) {
  Json j = Json::object();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    j.set(param_key(r.names[i]), r.params[i]);
    j.set(param_key(r.names[i]) + "_error", r.std_errors[i]);
  }
  j.set("amplitude_used", r.amplitude);
  j.set("reduced_chi2", r.reduced_chi2);
  j.set("chi2", r.chi2);
  j.set("rms_per_l", r.rms);
  j.set("dof", r.dof);
  j.set("converged", r.converged);
  return j;
}

Json comparison_json(const TheoryComparison& c) {
  Json j = Json::object();
  j.set("best", to_string(c.best));
  Json joint = Json::object();
  joint.set("elastic", fit_json(c.elastic));
  joint.set("parabolic", fit_json(c.parabolic));
  joint.set("hyperbolic", fit_json(c.hyperbolic));
  j.set("joint", joint);
  Json y = Json::array(), best = Json::array(), ce = Json::array(), cp = Json::array(), ch = Json::array();
  std::map<std::string, long> counts{{"elastic", 0}, {"parabolic", 0}, {"hyperbolic", 0}};
  for (const auto& h : c.heights) {
    y.push(h.y);
    best.push(to_string(h.best));
    ++counts[to_string(h.best)];
    ce.push(h.elastic.reduced_chi2);
    cp.push(h.parabolic.reduced_chi2);
    ch.push(h.hyperbolic.reduced_chi2);
  }
  Json per = Json::object();
  per.set("y_l", y);
  per.set("best", best);
  per.set("reduced_chi2_elastic", ce);
  per.set("reduced_chi2_parabolic", cp);
  per.set("reduced_chi2_hyperbolic", ch);
  j.set("per_row", per);
  Json cnt = Json::object();
  for (const auto& [k, v] : counts) cnt.set(k, v);
  j.set("best_counts", cnt);
  return j;
}

void slope_json(const WidthSlope& s, const std::string& prefix, Json& j) {
  j.set(prefix, s.slope_origin);
  j.set(prefix + "_error", s.slope_origin_error);
  j.set(prefix + "_affine", s.slope);
  j.set(prefix + "_affine_error", s.slope_error);
  j.set(prefix + "_intercept_l", s.intercept);
  j.set(prefix + "_points", s.n);
}

Json stats_json(const probes::ScalarStats& s) {
  Json j = Json::object();
  j.set("mean", s.mean);
  j.set("std_dev", s.std_dev);
  j.set("std_error", s.std_error);
  j.set("n", s.n);
  return j;
}

}  // namespace

Json summary_json(const Analysis& a) {
  Json root = Json::object();
  root.set("format", "granwave-analysis-summary/1");
  root.set("kind", a.kind);
  root.set("source", a.info.path);
  root.set("scene_name", a.info.scene_name);
  root.set("seed", a.info.seed);
  root.set("status", a.info.status);
  root.set("run_granwave_version", a.info.granwave_version);
  root.set("run_git_hash", a.info.git_hash);
  root.set("granwave_version", GRANWAVE_VERSION);
  root.set("git_hash", GRANWAVE_GIT_HASH);

  Json geo = Json::object();
  geo.set("cell_m", a.info.cell);
  geo.set("lx_l", a.geometry.lx);
  geo.set("lx_source", a.info.lx_source);
  geo.set("force_height_l", a.geometry.force_height);
  geo.set("strip_height_l", a.geometry.strip_height);
  geo.set("wall_source", a.info.wall_source);
  geo.set("nu", a.geometry.nu);
  geo.set("walls", walls_name(a.geometry.rough));
  geo.set("friction", a.info.friction);
  geo.set("force_N", a.info.force());
  geo.set("mean_force_N", a.info.mean_force);
  root.set("geometry", geo);

  if (a.waves) {
    const WaveAnalysis& w = *a.waves;
    Json wj = Json::object();
    wj.set("component", "sigma_yy");
    wj.set("dt_s", w.dt);
    wj.set("duration_s", w.duration);
    wj.set("resampled", w.resampled);
    wj.set("reference_probe", w.reference_probe);
    wj.set("correlation_window_s", w.correlation_window);
    Json probes = Json::array();
    for (const ProbeWaves& p : w.probes) {
      Json pj = Json::object();
      pj.set("x_l", p.x);
      pj.set("y_l", p.y);
      pj.set("distance_m", p.distance);
      pj.set("arrival_envelope_s", p.arrival_envelope);
      pj.set("arrival_correlation_s", p.arrival_correlation);
      pj.set("correlation_coefficient", p.correlation_coefficient);
      pj.set("arrival_front_s", p.arrival_front);
      Json fr = Json::array(), am = Json::array();
      for (const SpectralPeak& pk : p.dominant) fr.push(pk.frequency), am.push(pk.amplitude);
      pj.set("dominant_frequencies_Hz", fr);
      pj.set("dominant_amplitudes_N_per_m", am);
      pj.set("spectrum_resolution_Hz", p.spectrum.resolution);
      Json ev = Json::array();
      for (const EventCheck& c : p.checks) {
        Json cj = Json::object();
        cj.set("kind", c.kind);
        cj.set("offline_time_s", c.offline_time);
        cj.set("stored_time_s", c.stored_time);
        cj.set("delta_s", c.delta);
        cj.set("offline_value_N_per_m", c.offline_value);
        cj.set("stored_value_N_per_m", c.stored_value);
        cj.set("match", c.match);
        ev.push(cj);
      }
      pj.set("events", ev);
      pj.set("events_match", p.events_match);
      probes.push(pj);
    }
    wj.set("probes", probes);
    for (auto [name, s] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
      wj.set(std::string("speed_") + name + "_m_per_s", s->speed);
      wj.set(std::string("speed_") + name + "_error_m_per_s", s->speed_error);
      wj.set(std::string("delay_") + name + "_s", s->delay);
    }
    wj.set("events_stored", w.has_stored_events);
    wj.set("events_match", w.has_stored_events ? Json(w.events_match) : Json());
    wj.set("event_tolerance_s", a.options.event_tolerance * w.dt);
    Json notes = Json::array();
    for (const auto& n : w.notes) notes.push(n);
    wj.set("notes", notes);
    root.set("waves", wj);
  }

  const StaticAnalysis& s = a.statics;
  Json st = Json::object();
  Json y = Json::array(), wd = Json::array(), pk = Json::array(), yy0 = Json::array(), area = Json::array();
  for (const RowProfile& r : s.rows) {
    y.push(r.y);
    wd.push(r.fwhm.width);
    pk.push(r.peaks);
    yy0.push(r.fwhm.peak_value * (r.y > 0 ? -1.0 : 1.0));
    double sum = 0;
    for (std::size_t j = 0; j + 1 < s.x.size(); ++j) sum += 0.5 * (r.yy[j] + r.yy[j + 1]) * (s.x[j + 1] - s.x[j]);
    area.push(sum);
  }
  st.set("rows_y_l", y);
  st.set("fwhm_l", wd);
  st.set("peaks", pk);
  st.set("peak_sigma_yy_per_l", yy0);
  st.set("force_fraction", area);
  slope_json(s.slope_below, "width_slope_below", st);
  slope_json(s.slope_above, "width_slope_above", st);
  st.set("single_peak", s.single_peak);
  Json sym = Json::object();
  Json sd = Json::array(), sx = Json::array(), sy = Json::array(), sxy = Json::array();
  for (const SymmetryAt& m : s.symmetry) sd.push(m.distance), sx.push(m.xx), sy.push(m.yy), sxy.push(m.xy);
  sym.set("distance_l", sd);
  sym.set("xx", sx);
  sym.set("yy", sy);
  sym.set("xy", sxy);
  sym.set("mean_xx", s.symmetry_xx.mean);
  sym.set("mean_yy", s.symmetry_yy.mean);
  sym.set("mean_xy", s.symmetry_xy.mean);
  st.set("symmetry", sym);
  Json snotes = Json::array();
  for (const auto& n : s.notes) snotes.push(n);
  st.set("notes", snotes);
  root.set("statics", st);

  Json el = Json::object();
  el.set("walls", walls_name(a.geometry.rough));
  el.set("follows", s.follows);
  el.set("closest", s.closest);
  el.set("load_width_l", a.options.load_width);
  Json refs = Json::object();
  for (const ReferenceComparison& r : s.references) {
    Json rj = Json::object();
    rj.set("height_l", r.problem.height);
    rj.set("force_height_l", r.problem.resolved_force_height());
    slope_json(r.slope_below, "width_slope_below", rj);
    if (r.problem.kind == elastic::ElasticProblem::Kind::Strip) slope_json(r.slope_above, "width_slope_above", rj);
    rj.set("rms_xx", r.rms_xx);
    rj.set("rms_yy", r.rms_yy);
    rj.set("rms_xy", r.rms_xy);
    rj.set("modes", r.modes);
    refs.set(r.name, rj);
  }
  el.set("references", refs);
  root.set("elastic", el);

  Json fits = Json::object();
  if (s.has_fits_below) fits.set("below", comparison_json(s.fits_below));
  if (s.has_fits_above) fits.set("above", comparison_json(s.fits_above));
  fits.set("weighted", !s.rows.empty() && !s.rows.front().yy_error.empty());
  root.set("fits", fits);

  if (a.ensemble) {
    const EnsembleInfo& e = *a.ensemble;
    Json ej = Json::object();
    ej.set("realizations", static_cast<long>(e.seeds.size()));
    Json seeds = Json::array(), runs = Json::array();
    for (long sd2 : e.seeds) seeds.push(sd2);
    for (const auto& r : e.runs) runs.push(r);
    ej.set("seeds", seeds);
    ej.set("runs", runs);
    ej.set("speed_envelope_m_per_s", stats_json(e.speed_envelope));
    ej.set("speed_correlation_m_per_s", stats_json(e.speed_correlation));
    ej.set("speed_front_m_per_s", stats_json(e.speed_front));
    ej.set("width_slope_below", stats_json(e.width_slope_below));
    ej.set("lx_l", stats_json(e.lx));
    ej.set("force_height_l", stats_json(e.force_height));
    ej.set("strip_height_l", stats_json(e.strip_height));
    root.set("ensemble", ej);
  }
  Json notes = Json::array();
  for (const auto& n : a.notes) notes.push(n);
  root.set("notes", notes);
  return root;
}

std::string wave_speed_guidance() {
  return "Which speed to quote: the **event front**. It times the rising edge of σ_yy itself (the last crossing of "
         "10 % of the first maximum A before A, probes/events.h rule 3), independent of the amplitude and of any "
         "threshold: the arrival of the wave. The envelope (first time |analytic(dσ/dt)| reaches half its maximum) "
         "and the cross-correlation (lag of dσ/dt behind the probe nearest the force, over the direct passage) time "
         "the bulk of the pulse instead. The three agree within their standard errors when the pulse keeps its "
         "shape from probe to probe (a front of fixed shape: within 1 % in tests/analysis/test_analysis.cpp); in a "
         "packing the pulse broadens with distance (dispersion of the contact network, damping, scattering by "
         "disorder), so they differ, and their spread measures that broadening, not an error of the fit. With "
         "fewer than three probe distances or a standard error of more than a few % none of them is reliable.\n";
}

std::string summary_docs() {
  return R"(## summary.json

`summary.json` holds the numbers a script wants; `analysis.h5` holds the arrays (profiles, spectra,
references), each dataset with `units` and `description`. In summary.json every key ends with its
unit: `_m` metres, `_l` units of the coarse-graining cell l, `_s` seconds, `_Hz` hertz, `_m_per_s`
m/s, `_N` newtons, `_N_per_m` N/m (2D stress), `_per_l` stress per unit force σ·l/f in 1/l; keys
without a suffix are dimensionless (ratios, counts, flags, names). Numbers that could not be
computed are `null`. x, y are measured from the perturbed grain, y upward (y < 0: below the force).

| key | unit | meaning |
| --- | --- | --- |
| `format` | – | `granwave-analysis-summary/1` |
| `kind` | – | `run` (one run.h5) or `ensemble` (the mean over realisations, `granwave green`) |
| `source`, `scene_name`, `seed`, `status` | – | the run file analysed, its scene name, seed and status |
| `granwave_version`, `git_hash` | – | of the analysis; `run_granwave_version`, `run_git_hash` of the run |
| `geometry.cell_m` | m | coarse-graining cell l |
| `geometry.lx_l` | l | period in x (`lx_source`: where it came from) |
| `geometry.force_height_l` | l | h₀, force above the bottom wall (height of the layer reference) |
| `geometry.strip_height_l` | l | H, bottom wall to top wall (height of the strip reference); `wall_source` says how the walls were located |
| `geometry.nu` | – | Poisson ratio of the references (`analysis.elastic_nu`) |
| `geometry.walls` | – | `rough` (friction > 0) or `smooth`: the walls used for `elastic.follows` and the fits |
| `geometry.friction`, `geometry.force_N`, `geometry.mean_force_N` | –, N, N | μ_f of the run, \|f\|, ⟨f⟩ |
| `waves.component` | – | the probe component analysed (`sigma_yy`) |
| `waves.dt_s`, `waves.duration_s` | s | sampling interval, time covered after the force; `resampled`: times were not uniform |
| `waves.reference_probe` | – | index of the probe nearest the force (cross-correlation reference) |
| `waves.correlation_window_s` | s | the correlation uses dσ/dt from the force to two event peak windows after the latest A |
| `waves.probes[].x_l`, `y_l` | l | probe cell |
| `waves.probes[].distance_m` | m | distance from the force |
| `waves.probes[].arrival_envelope_s` | s | first time the envelope of dσ/dt reaches half its maximum |
| `waves.probes[].arrival_correlation_s` | s | reference arrival + lag of the cross-correlation of dσ/dt; `correlation_coefficient` [–] |
| `waves.probes[].arrival_front_s` | s | front arrival by the event rules (probes/events.h rule 3) |
| `waves.probes[].dominant_frequencies_Hz` | Hz | largest spectral peaks of the rate dσ_yy/dt (amplitude × f; Hann window), largest first |
| `waves.probes[].dominant_amplitudes_N_per_m` | N/m | amplitude of σ_yy there; `spectrum_resolution_Hz`: bin spacing |
| `waves.probes[].events[]` | s, N/m | per kind A, B, A', B': `offline_time_s`, `stored_time_s`, `delta_s`, `offline_value_N_per_m`, `stored_value_N_per_m`, `match` |
| `waves.probes[].events_match` | – | every event of the probe matched |
| `waves.speed_{envelope,correlation,front}_m_per_s` | m/s | wave speed c = 1/slope of arrival time against distance |
| `waves.speed_*_error_m_per_s` | m/s | its standard error (null with two probes) |
| `waves.delay_*_s` | s | intercept of that fit |
| `waves.events_stored`, `waves.events_match` | – | the run stored A/B/A'/B' events; all offline events match them within `event_tolerance_s` (null if none stored) |
| `statics.rows_y_l` | l | heights of the analysed rows (cells fully inside the packing, y ≠ 0) |
| `statics.fwhm_l` | l | full width at half maximum of σ_yy (of −σ_yy above the force), null if unbounded |
| `statics.peaks` | – | number of peaks of ±σ_yy per row (prominence ≥ 25 % of the maximum) |
| `statics.peak_sigma_yy_per_l` | 1/l | σ_yy·l/f at the peak of each row |
| `statics.force_fraction` | – | ∫σ_yy dx / f per row: the fraction of the force crossing it (negative above) |
| `statics.width_slope_below`, `_error` | – | W/\|y\| below the force: least-squares slope of W = k\|y\| |
| `statics.width_slope_below_affine`, `_affine_error`, `_intercept_l`, `_points` | –, –, l, – | fit W = a + k\|y\| |
| `statics.width_slope_above*` | – | the same above the force |
| `statics.single_peak` | – | every analysed row has one peak |
| `statics.symmetry.distance_l` | l | \|y\| of the compared row pairs |
| `statics.symmetry.{xx,yy,xy}`, `mean_*` | – | ‖σ(x,−\|y\|) ± σ(x,\|y\|)‖/‖σ(x,−\|y\|)‖ (+ for xx, yy; − for xy): 0 = mirror image |
| `elastic.walls` | – | walls of the run |
| `elastic.follows` | – | `layer` or `strip` (with the run's walls): the reference whose σ_yy is closer below the force |
| `elastic.closest` | – | the closest of the four references by σ_yy |
| `elastic.load_width_l` | l | standard deviation of the Gaussian load |
| `elastic.references.<name>` | | `layer_rough`, `layer_smooth`, `strip_rough`, `strip_smooth` |
| `….height_l`, `….force_height_l` | l | height of the body, height of the force above its bottom wall |
| `….width_slope_below*`, `….width_slope_above*` | – | W/\|y\| of the reference, same fits as the simulation's |
| `….rms_xx`, `rms_yy`, `rms_xy` | – | ‖σ_sim − σ_ref‖/‖σ_ref‖ over the rows below the force |
| `….modes` | – | Fourier modes summed |
| `fits.below`, `fits.above` | | σ_yy fitted per row and jointly (elastic = strip with the run's walls, parabolic, hyperbolic) |
| `….best` | – | lowest reduced χ² of the joint fits |
| `….joint.<model>` | | parameters and their `_error`s: `amplitude` [f, fraction of the force], `D_l` [l] (parabolic: s² = 2D\|y\|), `c` [–] and `w_l` [l] (hyperbolic: peaks at x = ±c\|y\|, width w); `amplitude_used` [f] (fitted or fixed); `reduced_chi2`, `chi2` (dimensionless when `fits.weighted`, else the residual variance in (1/l)² and the residual sum of squares), `rms_per_l` [1/l], `dof`, `converged` |
| `….per_row.y_l`, `best`, `reduced_chi2_*` | l, –, – | the per-row fits |
| `….best_counts` | – | rows won by each model |
| `fits.weighted` | – | the fits used per-point standard errors (ensemble) |
| `ensemble.realizations`, `seeds`, `runs` | – | (kind `ensemble`) the realisations averaged |
| `ensemble.speed_*_m_per_s` | m/s | `mean`, `std_dev`, `std_error`, `n` of the per-realisation wave speeds |
| `ensemble.width_slope_below` | – | the same for each realisation's own W/\|y\| |
| `ensemble.{lx,force_height,strip_height}_l` | l | the geometry over the realisations (the mean is used) |
| `notes`, `waves.notes`, `statics.notes` | – | what could not be computed, and why |
)";
}

// ---------------------------------------------------------------------------------------------
// report.md

namespace {

std::string us(double s) { return num(s * 1e6); }  // seconds → µs text

std::string fit_params(const FitResult& r) {
  std::string out;
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    if (i) out += ", ";
    const std::string& n = r.names[i];
    const std::string unit = n == "D" || n == "w" ? " l" : n == "amplitude" ? " f" : "";
    out += n + " = " + pm(r.params[i], r.std_errors[i]) + unit;
  }
  return out.empty() ? "(none fitted)" : out;
}

void fits_section(std::ostringstream& md, const TheoryComparison& c, const char* side) {
  md << "\n### σ_yy " << side << " the force\n\n";
  md << "| model | joint parameters | reduced χ² | RMS [1/l] | dof | rows won |\n| --- | --- | --- | --- | --- | --- |\n";
  std::map<Model, int> won;
  for (const auto& h : c.heights) ++won[h.best];
  for (const FitResult* r : {&c.elastic, &c.parabolic, &c.hyperbolic})
    md << "| " << to_string(r->model) << (r->model == c.best ? " **(best)**" : "") << " | " << fit_params(*r) << " | "
       << num(r->reduced_chi2) << " | " << num(r->rms) << " | " << r->dof << " | " << won[r->model] << " of "
       << c.heights.size() << " |\n";
  md << "\nPer row (reduced χ²):\n\n| y [l] | elastic | parabolic | hyperbolic | best |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& h : c.heights)
    md << "| " << num(h.y) << " | " << num(h.elastic.reduced_chi2) << " | " << num(h.parabolic.reduced_chi2) << " | "
       << num(h.hyperbolic.reduced_chi2) << " | " << to_string(h.best) << " |\n";
}

}  // namespace

std::string report_markdown(const Analysis& a) {
  std::ostringstream md;
  const RunInfo& in = a.info;
  const Geometry& g = a.geometry;
  const StaticAnalysis& s = a.statics;
  md << "# granwave analysis: " << (in.scene_name.empty() ? "run" : in.scene_name);
  if (a.ensemble) md << " (ensemble of " << a.ensemble->seeds.size() << " realisations)";
  md << "\n\n";
  md << "- source: `" << in.path << "`" << (a.ensemble ? " (first realisation)" : "") << "\n";
  md << "- seed " << in.seed << ", status " << in.status << ", run made by granwave " << in.granwave_version << " ("
     << in.git_hash << "); analysed by granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ")\n";
  for (const auto& n : a.notes) md << "- note: " << n << "\n";

  md << "\n## Geometry\n\n| quantity | value |\n| --- | --- |\n";
  md << "| cell l | " << num(in.cell * 1e3) << " mm |\n";
  md << "| period L_x | " << num(g.lx) << " l = " << num(g.lx * in.cell * 1e3) << " mm (" << in.lx_source << ") |\n";
  md << "| force above the bottom wall h₀ | " << num(g.force_height) << " l |\n";
  md << "| wall to wall H | " << num(g.strip_height) << " l (walls: " << in.wall_source << ") |\n";
  md << "| point force \\|f\\| | " << num(in.force()) << " N";
  if (finite(in.mean_force) && in.mean_force > 0) md << " = " << num(in.force() / in.mean_force) << " ⟨f⟩";
  md << " |\n| friction μ_f | " << num(in.friction) << " → " << walls_name(g.rough) << " walls |\n";
  md << "| Poisson ratio ν of the references | " << num(g.nu) << " |\n";
  if (a.ensemble) {
    const EnsembleInfo& e = *a.ensemble;
    md << "| L_x, h₀, H over realisations | " << pm(e.lx.mean, e.lx.std_dev) << " l, " << pm(e.force_height.mean, e.force_height.std_dev)
       << " l, " << pm(e.strip_height.mean, e.strip_height.std_dev) << " l (mean ± standard deviation) |\n";
  }

  if (a.waves) {
    const WaveAnalysis& w = *a.waves;
    md << "\n## Waves (σ_yy at the probes)\n\n";
    md << "Sampling interval " << num(w.dt * 1e9) << " ns over " << us(w.duration) << " µs after the force"
       << (w.resampled ? " (resampled onto a uniform step)" : "")
       << ". Arrivals: envelope of the analytic signal of dσ_yy/dt (first time at "
       << num(100 * a.options.envelope_fraction) << " % of its maximum); cross-correlation of dσ_yy/dt with probe "
       << w.reference_probe << " (nearest the force) over the direct passage, the first " << us(w.correlation_window)
       << " µs; front of the event rules (probes/events.h rule 3).\n\n";
    md << "| probe | x, y [l] | distance [mm] | arrival: envelope [µs] | correlation [µs] (coef.) | front [µs] | dominant frequencies [kHz] (amplitude [N/m]) |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (std::size_t p = 0; p < w.probes.size(); ++p) {
      const ProbeWaves& pw = w.probes[p];
      std::string fr;
      for (const SpectralPeak& pk : pw.dominant) fr += (fr.empty() ? "" : ", ") + num(pk.frequency * 1e-3) + " (" + num(pk.amplitude, 3) + ")";
      md << "| " << p << " | " << num(pw.x) << ", " << num(pw.y) << " | " << num(pw.distance * 1e3) << " | "
         << us(pw.arrival_envelope) << " | " << us(pw.arrival_correlation) << " (" << num(pw.correlation_coefficient, 3)
         << ") | " << us(pw.arrival_front) << " | " << (fr.empty() ? "n/a" : fr) << " |\n";
    }
    md << "\nWave speed, c = 1/slope of arrival time against distance (standard errors from the fit residuals):\n\n";
    md << "| arrivals | c [m/s] | delay t₀ [µs] | probes |\n| --- | --- | --- | --- |\n";
    for (auto [name, sp] : {std::pair{"envelope", &w.envelope}, {"cross-correlation", &w.correlation}, {"event front", &w.front}})
      md << "| " << name << " | " << pm(sp->speed, sp->speed_error) << " | " << pm(sp->delay * 1e6, sp->delay_error * 1e6)
         << " | " << sp->fit.points << " |\n";
    md << "\n" << wave_speed_guidance() << "\n";

    md << "\n### Events A, B, A', B' (offline rules vs the run's /events)\n\n";
    if (!w.has_stored_events) {
      md << "The run stored no A/B/A'/B' events; offline times only.\n\n";
    } else {
      md << (w.events_match ? "**The offline events match the stored ones**" : "**The offline events do NOT match the stored ones**")
         << " (tolerance " << num(a.options.event_tolerance) << " samples = " << us(a.options.event_tolerance * w.dt) << " µs).\n\n";
    }
    md << "| probe | event | offline t [µs] | stored t [µs] | Δt [µs] | offline σ [N/m] | stored σ [N/m] | match |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (std::size_t p = 0; p < w.probes.size(); ++p)
      for (const EventCheck& c : w.probes[p].checks)
        md << "| " << p << " | " << c.kind << " | " << us(c.offline_time) << " | " << us(c.stored_time) << " | " << us(c.delta)
           << " | " << num(c.offline_value) << " | " << num(c.stored_value) << " | "
           << (w.has_stored_events ? (c.match ? "yes" : "**no**") : "–") << " |\n";
    for (const auto& n : w.notes) md << "\n- note: " << n;
    md << "\n";
  }

  md << "\n## Static response\n\n";
  md << "Stresses per unit force, σ·l/f in 1/l (multiply by f/l = " << num(in.force() / in.cell) << " N/m"
     << (a.ensemble ? " for the first realisation" : "") << " for N/m), compression positive";
  if (!s.rows.empty() && !s.rows.front().yy_error.empty()) md << "; ensemble mean with standard errors used as fit weights";
  md << ". Rows whose cells lie fully inside the packing, y ≠ 0; W = FWHM of σ_yy (of −σ_yy above the force).\n\n";
  md << "| y [l] | σ_yy(peak) [1/l] | ∫σ_yy dx / f | σ_xx(0) [1/l] | max \\|σ_xy\\| [1/l] | W [l] | W/\\|y\\| | peaks |\n";
  md << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::size_t i0 = 0;
  for (std::size_t j = 0; j < s.x.size(); ++j)
    if (std::abs(s.x[j]) < std::abs(s.x[i0])) i0 = j;
  for (const RowProfile& r : s.rows) {
    double area = 0, mxy = 0;
    for (std::size_t j = 0; j + 1 < s.x.size(); ++j) area += 0.5 * (r.yy[j] + r.yy[j + 1]) * (s.x[j + 1] - s.x[j]);
    for (double v : r.xy) mxy = std::max(mxy, std::abs(v));
    md << "| " << num(r.y) << " | " << num(r.fwhm.peak_value * (r.y > 0 ? -1 : 1)) << " | " << num(area, 3) << " | "
       << num(r.xx[i0]) << " | " << num(mxy) << " | " << num(r.fwhm.width) << " | " << num(r.fwhm.width / std::abs(r.y), 3)
       << " | " << r.peaks << " |\n";
  }
  md << "\nWidth slope (least squares, W = k|y|): below the force **W/|y| = " << pm(s.slope_below.slope_origin, s.slope_below.slope_origin_error)
     << "** (" << s.slope_below.n << " rows; with intercept k = " << pm(s.slope_below.slope, s.slope_below.slope_error)
     << ", a = " << pm(s.slope_below.intercept, s.slope_below.intercept_error) << " l); above W/|y| = "
     << pm(s.slope_above.slope_origin, s.slope_above.slope_origin_error) << " (" << s.slope_above.n
     << " rows). Paper: 1.15 (simulation), 1.30 (elastic), 1.20 across pressures.\n\n";
  md << "Peaks of σ_yy: " << (s.single_peak ? "**one at every depth** (elastic or parabolic, not hyperbolic)"
                                             : "not a single peak at every depth (see the table)") << ".\n\n";
  if (!s.symmetry.empty()) {
    md << "Up–down symmetry ‖σ(x,−|y|) ± σ(x,|y|)‖/‖σ(x,−|y|)‖ (+ for σ_xx, σ_yy, odd in y; − for σ_xy, even; 0 = the dilatation above mirrors the compression below): mean over "
       << s.symmetry.size() << " distances σ_xx " << num(s.symmetry_xx.mean, 3) << ", σ_yy " << num(s.symmetry_yy.mean, 3)
       << ", σ_xy " << num(s.symmetry_xy.mean, 3) << ".\n\n| \\|y\\| [l] | σ_xx | σ_yy | σ_xy |\n| --- | --- | --- | --- |\n";
    for (const SymmetryAt& m : s.symmetry)
      md << "| " << num(m.distance) << " | " << num(m.xx, 3) << " | " << num(m.yy, 3) << " | " << num(m.xy, 3) << " |\n";
  }

  md << "\n## Elastic references (ν = " << num(g.nu) << ", Gaussian load of s = " << num(a.options.load_width) << " l)\n\n";
  md << "(a) layer: from the force to the bottom wall, h₀ = " << num(g.force_height) << " l, the whole force below it; "
     << "(b) strip: wall to wall, H = " << num(g.strip_height) << " l, force at h₀. RMS = ‖σ_sim − σ_ref‖/‖σ_ref‖ over the rows below the force.\n\n";
  md << "| | W/\\|y\\| below | W/\\|y\\| above | RMS σ_xx | RMS σ_yy | RMS σ_xy | modes |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  md << "| **simulation** | " << pm(s.slope_below.slope_origin, s.slope_below.slope_origin_error) << " | "
     << pm(s.slope_above.slope_origin, s.slope_above.slope_origin_error) << " | | | | |\n";
  for (const ReferenceComparison& r : s.references) {
    const bool strip = r.problem.kind == elastic::ElasticProblem::Kind::Strip;
    md << "| " << r.name << " | " << num(r.slope_below.slope_origin) << " | " << (strip ? num(r.slope_above.slope_origin) : "–")
       << " | " << num(r.rms_xx, 3) << " | " << num(r.rms_yy, 3) << " | " << num(r.rms_xy, 3) << " | " << r.modes << " |\n";
  }
  if (!s.follows.empty()) {
    const std::string walls = walls_name(g.rough);
    md << "\nWith the run's " << walls << " walls the simulation **follows the " << s.follows << "** ("
       << (s.follows == "strip" ? "b" : "a") << "): ";
    for (const ReferenceComparison& r : s.references)
      if (r.name == "layer_" + walls || r.name == "strip_" + walls)
        md << r.name << " RMS σ_yy " << num(r.rms_yy, 3) << ", W/|y| " << num(r.slope_below.slope_origin) << "; ";
    md << "simulation W/|y| " << pm(s.slope_below.slope_origin, s.slope_below.slope_origin_error)
       << ". Closest of the four: " << s.closest << ".\n";
  }

  const bool weighted = !s.rows.empty() && !s.rows.front().yy_error.empty();
  md << "\n## Theory fits of σ_yy (least squares; elastic = strip with " << walls_name(g.rough)
     << " walls, amplitude fitted; best = lowest reduced χ²)\n\n"
     << (weighted ? "Weighted by the ensemble's standard errors: reduced χ² is dimensionless (≈ 1 for a model within the errors)."
                  : "Unweighted (one realisation, no per-point errors): reduced χ² is the residual variance per degree of freedom in (1/l)².")
     << " Parameters: amplitude [f, fraction of the force], parabolic D [l] (s² = 2D|y|), hyperbolic c [–] and w [l] (peaks at x = ±c|y|).\n";
  if (s.has_fits_below) fits_section(md, s.fits_below, "below");
  if (s.has_fits_above) fits_section(md, s.fits_above, "above");
  for (const auto& n : s.notes) md << "\n- note: " << n;

  if (a.ensemble) {
    const EnsembleInfo& e = *a.ensemble;
    md << "\n## Ensemble\n\n" << e.seeds.size() << " realisations (seeds";
    for (long sd : e.seeds) md << " " << sd;
    md << "). Per-realisation results (mean ± standard error):\n\n| quantity | mean ± s.e. | std. dev. | n |\n| --- | --- | --- | --- |\n";
    for (auto [name, st] : {std::pair{"wave speed, envelope [m/s]", &e.speed_envelope}, {"wave speed, correlation [m/s]", &e.speed_correlation},
                            {"wave speed, event front [m/s]", &e.speed_front}, {"W/\\|y\\| below, own field [–]", &e.width_slope_below}})
      md << "| " << name << " | " << pm(st->mean, st->std_error) << " | " << num(st->std_dev) << " | " << st->n << " |\n";
  }

  // The figures `granwave figures <analysis.h5> --out <this folder>/figures` draws (the README's
  // first command does): a person reads one page. Missing ones show as broken links, no harm.
  md << "\n## Figures\n\n(drawn by `granwave figures` into `figures/` beside this report)\n\n"
        "![Fig. 3a: sigma_yy(t) at the probes with A, B, A', B'](figures/fig3a_probes.png)\n\n"
        "![Fig. 4a: static profiles with the elastic references](figures/fig4a_profiles.png)\n\n"
        "![Fig. 4b: width W against depth](figures/fig4b_width.png)\n\n"
        "![Spectra and arrival times](figures/spectra.png)\n\n"
        "![Force chains of the reference packing](pictures/force_chains.png)\n\n"
        "![Contact force changes](pictures/force_changes.png)\n\n"
        "![Static sigma_yy response](pictures/static_sigma_yy.png)\n";
  md << "\n## Files\n\n- `analysis.h5`: /waves (per-probe spectra, arrivals, events), /statics (profiles, widths, peaks, "
        "symmetry), /elastic/<reference> (profiles, widths), /fits/{below,above}; every dataset has `units` and `description`.\n"
        "- `summary.json`: the numbers a script wants, documented below.\n- `report.md`: this report.\n\n";
  md << summary_docs();
  return md.str();
}

// ---------------------------------------------------------------------------------------------
// analysis.h5 and the three files

namespace {

std::vector<double> flatten(const std::vector<std::vector<double>>& rows) {
  std::vector<double> out;
  for (const auto& r : rows) out.insert(out.end(), r.begin(), r.end());
  return out;
}

void write_h5(const Analysis& a, const std::string& path) {
  h5::File f = h5::File::create(path);
  f.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  f.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  f.attr("/", "kind", a.kind);
  f.attr("/", "source", a.info.path);
  f.attr("/", "scene_name", a.info.scene_name);
  f.attr("/", "scene", a.info.scene_text);
  f.attr("/", "seed", a.info.seed);
  f.attr("/", "description", std::string("granwave analyze/green: waves, static response, elastic references, theory fits; "
                                         "x, y in units of the cell l from the force, y upward; stresses per unit force in 1/l"));
  f.ensure_group("/geometry");
  f.attr("/geometry", "cell", a.info.cell);
  f.attr("/geometry", "lx_l", a.geometry.lx);
  f.attr("/geometry", "force_height_l", a.geometry.force_height);
  f.attr("/geometry", "strip_height_l", a.geometry.strip_height);
  f.attr("/geometry", "nu", a.geometry.nu);
  f.attr("/geometry", "walls", std::string(walls_name(a.geometry.rough)));
  f.attr("/geometry", "force", a.info.force());

  if (a.waves && !a.waves->probes.empty()) {
    const WaveAnalysis& w = *a.waves;
    const std::size_t P = w.probes.size();
    std::vector<double> pos, dist, te, tc, cc, tf, dom_f, dom_a, ev_off, ev_st, ev_off_v, ev_st_v;
    std::vector<std::uint8_t> match;
    const std::size_t D = a.options.dominant_count;
    std::size_t K = 0;
    for (const ProbeWaves& p : w.probes) K = std::max(K, p.spectrum.frequency.size());
    std::vector<double> freq, amp(P * K, kNan);
    for (std::size_t i = 0; i < P; ++i) {
      const ProbeWaves& p = w.probes[i];
      pos.push_back(p.x), pos.push_back(p.y);
      dist.push_back(p.distance);
      te.push_back(p.arrival_envelope);
      tc.push_back(p.arrival_correlation);
      cc.push_back(p.correlation_coefficient);
      tf.push_back(p.arrival_front);
      for (std::size_t k = 0; k < D; ++k) {
        dom_f.push_back(k < p.dominant.size() ? p.dominant[k].frequency : kNan);
        dom_a.push_back(k < p.dominant.size() ? p.dominant[k].amplitude : kNan);
      }
      if (p.spectrum.frequency.size() == K && freq.empty()) freq = p.spectrum.frequency;
      std::copy(p.spectrum.amplitude.begin(), p.spectrum.amplitude.end(), amp.begin() + long(i * K));
      for (const EventCheck& c : p.checks) {
        ev_off.push_back(c.offline_time);
        ev_st.push_back(c.stored_time);
        ev_off_v.push_back(c.offline_value);
        ev_st_v.push_back(c.stored_value);
        match.push_back(c.match ? 1 : 0);
      }
    }
    f.write_matrix("/waves/probe_position", pos, P, 2, "l", "probe cells (x, y) relative to the force, y upward");
    f.write("/waves/distance", dist, "m", "distance of each probe from the force");
    f.write("/waves/arrival_envelope", te, "s", "first time the envelope of the analytic signal of d(sigma_yy)/dt reaches the fraction (attribute) of its maximum");
    f.attr("/waves/arrival_envelope", "fraction", a.options.envelope_fraction);
    f.write("/waves/arrival_correlation", tc, "s", "arrival at the reference probe + lag of the cross-correlation of d(sigma_yy)/dt");
    f.attr("/waves/arrival_correlation", "reference_probe", static_cast<long>(w.reference_probe));
    f.write("/waves/correlation_coefficient", cc, "1", "normalised cross-correlation at the lag");
    f.write("/waves/arrival_front", tf, "s", "front arrival of the event rules (probes/events.h rule 3)");
    f.write_matrix("/waves/dominant_frequency", dom_f, P, D, "Hz", "largest spectral peaks of d(sigma_yy)/dt per probe, largest first (NaN: fewer)");
    f.write_matrix("/waves/dominant_amplitude", dom_a, P, D, "N/m", "amplitude of the sigma_yy spectrum at those peaks");
    f.write("/waves/spectrum/frequency", freq, "Hz", "frequency axis of the one-sided amplitude spectra");
    f.write_matrix("/waves/spectrum/amplitude", amp, P, K, "N/m",
                   "amplitude spectrum of sigma_yy(t) - sigma_yy(end) for t >= 0, window (attribute), per probe");
    f.attr("/waves/spectrum/amplitude", "window", std::string(a.options.window == SpectralWindow::hann ? "hann" : "other"));
    for (auto [name, sp] : {std::pair{"envelope", &w.envelope}, {"correlation", &w.correlation}, {"front", &w.front}}) {
      const std::string g = std::string("/waves/speed/") + name;
      f.write_scalar(g + "/speed", sp->speed, "m/s", "wave speed, 1/slope of arrival time against distance");
      f.write_scalar(g + "/speed_error", sp->speed_error, "m/s", "standard error of the speed");
      f.write_scalar(g + "/delay", sp->delay, "s", "intercept of arrival time against distance");
    }
    f.write_matrix("/waves/events/offline_time", ev_off, P, 4, "s", "offline event times per probe, columns A, B, A', B' (NaN: not found)");
    f.write_matrix("/waves/events/stored_time", ev_st, P, 4, "s", "the run's /events times per probe, columns A, B, A', B' (NaN: none)");
    f.write_matrix("/waves/events/offline_value", ev_off_v, P, 4, "N/m", "offline event values (B, B': smoothed level)");
    f.write_matrix("/waves/events/stored_value", ev_st_v, P, 4, "N/m", "the run's event values");
    f.write("/waves/events/match", match, "1", "1 where offline and stored agree (both absent, or within the tolerance), per probe x {A, B, A', B'}");
    write_strings(f, "/waves/events/kinds", kEventKinds, "1", "column order of the event tables");
    f.attr("/waves/events/match", "tolerance", a.options.event_tolerance * w.dt);
  }

  const StaticAnalysis& s = a.statics;
  const std::size_t R = s.rows.size(), N = s.x.size();
  std::vector<double> ry, w, pk;
  std::vector<std::vector<double>> xx, yy, xy, exx, eyy, exy;
  for (const RowProfile& r : s.rows) {
    ry.push_back(r.y);
    w.push_back(r.fwhm.width);
    pk.push_back(r.peaks);
    xx.push_back(r.xx), yy.push_back(r.yy), xy.push_back(r.xy);
    if (!r.yy_error.empty()) exx.push_back(r.xx_error), eyy.push_back(r.yy_error), exy.push_back(r.xy_error);
  }
  f.write("/statics/x", s.x, "l", "column centroids relative to the force");
  f.write("/statics/y", ry, "l", "heights of the analysed rows relative to the force (y < 0 below)");
  f.write_matrix("/statics/sigma_xx", flatten(xx), R, N, "1/l", "sigma_xx * l / f per row, compression positive");
  f.write_matrix("/statics/sigma_yy", flatten(yy), R, N, "1/l", "sigma_yy * l / f per row, compression positive");
  f.write_matrix("/statics/sigma_xy", flatten(xy), R, N, "1/l", "sigma_xy * l / f per row");
  if (!eyy.empty()) {
    f.write_matrix("/statics/sigma_xx_error", flatten(exx), R, N, "1/l", "standard error of the ensemble mean");
    f.write_matrix("/statics/sigma_yy_error", flatten(eyy), R, N, "1/l", "standard error of the ensemble mean");
    f.write_matrix("/statics/sigma_xy_error", flatten(exy), R, N, "1/l", "standard error of the ensemble mean");
  }
  f.write("/statics/fwhm", w, "l", "full width at half maximum of sigma_yy (of -sigma_yy above the force); NaN if unbounded");
  f.write("/statics/peaks", pk, "1", "number of significant peaks of +-sigma_yy");
  f.write_scalar("/statics/width_slope_below", s.slope_below.slope_origin, "1", "W/|y| below the force, fit W = k|y|");
  f.write_scalar("/statics/width_slope_below_error", s.slope_below.slope_origin_error, "1", "its standard error");
  f.write_scalar("/statics/width_slope_above", s.slope_above.slope_origin, "1", "W/|y| above the force, fit W = k|y|");
  f.write_scalar("/statics/width_slope_above_error", s.slope_above.slope_origin_error, "1", "its standard error");
  std::vector<double> sd, sx, sy, sxy;
  for (const SymmetryAt& m : s.symmetry) sd.push_back(m.distance), sx.push_back(m.xx), sy.push_back(m.yy), sxy.push_back(m.xy);
  f.write("/statics/symmetry/distance", sd, "l", "|y| of the compared rows");
  f.write("/statics/symmetry/xx", sx, "1", "||s(x,-|y|) + s(x,|y|)|| / ||s(x,-|y|)|| for sigma_xx (odd)");
  f.write("/statics/symmetry/yy", sy, "1", "the same for sigma_yy (odd)");
  f.write("/statics/symmetry/xy", sxy, "1", "||s(x,-|y|) - s(x,|y|)|| / ||s(x,-|y|)|| for sigma_xy (even)");

  for (const ReferenceComparison& r : s.references) {
    const std::string g = "/elastic/" + r.name;
    f.write(g + "/y", r.y, "l", "rows where the reference was evaluated (heights relative to the force)");
    f.write_matrix(g + "/sigma_xx", flatten(r.xx), r.y.size(), N, "1/l", "elastic sigma_xx per unit force on /statics/x");
    f.write_matrix(g + "/sigma_yy", flatten(r.yy), r.y.size(), N, "1/l", "elastic sigma_yy per unit force on /statics/x");
    f.write_matrix(g + "/sigma_xy", flatten(r.xy), r.y.size(), N, "1/l", "elastic sigma_xy per unit force on /statics/x");
    f.write(g + "/fwhm", r.fwhm, "l", "FWHM of +-sigma_yy per row");
    f.write_scalar(g + "/width_slope_below", r.slope_below.slope_origin, "1", "W/|y| below the force");
    f.write_scalar(g + "/rms_yy", r.rms_yy, "1", "||sim - ref|| / ||ref|| of sigma_yy below the force");
    f.attr(g, "height_l", r.problem.height);
    f.attr(g, "force_height_l", r.problem.resolved_force_height());
    f.attr(g, "nu", r.problem.nu);
    f.attr(g, "load_width_l", r.problem.load_width);
  }

  for (auto [side, has, c] : {std::tuple{"below", s.has_fits_below, &s.fits_below}, {"above", s.has_fits_above, &s.fits_above}}) {
    if (!has) continue;
    const std::string g = std::string("/fits/") + side;
    std::vector<double> y, ce, cp, ch, pa, pd, hc, hw, ea;
    std::vector<std::string> best;
    for (const auto& h : c->heights) {
      y.push_back(h.y);
      ce.push_back(h.elastic.reduced_chi2), cp.push_back(h.parabolic.reduced_chi2), ch.push_back(h.hyperbolic.reduced_chi2);
      pd.push_back(h.parabolic.param("D"));
      pa.push_back(h.parabolic.amplitude);
      hc.push_back(h.hyperbolic.param("c"));
      hw.push_back(h.hyperbolic.param("w"));
      ea.push_back(h.elastic.amplitude);
      best.push_back(to_string(h.best));
    }
    f.write(g + "/y", y, "l", "row heights");
    f.write(g + "/reduced_chi2_elastic", ce, "1", "reduced chi^2 of the elastic (strip) fit per row");
    f.write(g + "/reduced_chi2_parabolic", cp, "1", "reduced chi^2 of the parabolic fit per row");
    f.write(g + "/reduced_chi2_hyperbolic", ch, "1", "reduced chi^2 of the hyperbolic fit per row");
    f.write(g + "/parabolic_D", pd, "l", "parabolic diffusion length D (s^2 = 2 D |y|) per row");
    f.write(g + "/parabolic_amplitude", pa, "1", "parabolic amplitude (fraction of f) per row");
    f.write(g + "/hyperbolic_c", hc, "1", "hyperbolic slope c of the characteristics per row");
    f.write(g + "/hyperbolic_w", hw, "l", "hyperbolic peak width per row");
    f.write(g + "/elastic_amplitude", ea, "1", "elastic amplitude (fraction of f) per row");
    write_strings(f, g + "/best", best, "1", "model with the lowest reduced chi^2 per row");
    f.attr(g, "best_joint", std::string(to_string(c->best)));
    f.attr(g, "joint_reduced_chi2_elastic", c->elastic.reduced_chi2);
    f.attr(g, "joint_reduced_chi2_parabolic", c->parabolic.reduced_chi2);
    f.attr(g, "joint_reduced_chi2_hyperbolic", c->hyperbolic.reduced_chi2);
  }
  f.commit();
}

void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp + ": cannot create file: " + std::strerror(errno));
    out << text;
    out.close();
    if (!out) {
      const int err = errno;
      std::remove(tmp.c_str());
      throw IoError(tmp + ": write failed: " + std::strerror(err));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(tmp + ": cannot rename to " + path + ": " + ec.message());
}

}  // namespace

std::vector<std::string> write_analysis(const Analysis& a, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the folder: " + ec.message());
  const std::string h5 = dir + "/analysis.h5", js = dir + "/summary.json", md = dir + "/report.md";
  write_h5(a, h5);
  write_text(js, summary_json(a).dump(2) + "\n");
  write_text(md, report_markdown(a));
  return {h5, js, md};
}

// ---------------------------------------------------------------------------------------------
// Synthetic runs

probes::ResponseField write_synthetic_run(const std::string& path, const SyntheticRun& sp) {
  if (!(sp.force_height > 0 && sp.strip_height > sp.force_height)) throw InputError("synthetic run: need 0 < h0 < H");
  if (!(sp.lx >= 3)) throw InputError("synthetic run: need lx >= 3 l");
  const double l = sp.cell, f = sp.force;
  const double ox = 0.5 * sp.lx * l, oy = sp.force_height * l;
  const probes::CellGrid grid = probes::make_periodic_grid(ox, oy, l, sp.lx * l, 0.0, sp.strip_height * l);

  // The static field: the strip solution at the cell centres (column centroids).
  elastic::ElasticProblem pb;
  pb.kind = elastic::ElasticProblem::Kind::Strip;
  pb.walls = sp.rough ? elastic::ElasticProblem::Walls::Rough : elastic::ElasticProblem::Walls::Smooth;
  pb.height = sp.strip_height;
  pb.width = sp.lx;
  pb.nu = sp.nu;
  pb.load_width = sp.load_width;
  pb.force_height = sp.force_height;
  std::vector<double> x, depths;
  for (int i = grid.ix_min; i < grid.ix_min + grid.nx; ++i) x.push_back(grid.centre_x(i));
  for (int iy = grid.iy_min; iy < grid.iy_min + grid.ny; ++iy)
    depths.push_back(std::clamp(-double(iy), pb.min_depth(), pb.max_depth()));
  const elastic::StressProfile sol = elastic::solve(pb, x, depths);
  probes::ResponseField field;
  field.ix_min = grid.ix_min;
  field.iy_min = grid.iy_min;
  field.nx = grid.nx;
  field.ny = grid.ny;
  field.x = x;
  field.xx = sol.sigma_xx;
  field.yy = sol.sigma_yy;
  field.xy = sol.sigma_xy;
  const int ny = grid.ny;
  std::mt19937_64 rng(sp.noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> sxx(field.xx), syy(field.yy), sxy(field.xy);
  for (auto* v : {&sxx, &syy, &sxy})
    for (double& s : *v) s = (s + sp.noise * gauss(rng)) * f / l;  // [N/m]

  h5::File file = h5::File::create(path);
  file.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  file.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  file.attr("/", "scene_name", std::string("synthetic"));
  file.attr("/", "scene", sp.scene_text);
  file.attr("/", "seed", sp.seed);
  file.attr("/", "command", std::string("write_synthetic_run"));
  file.attr("/", "status", sp.status);
  file.attr("/", "force_grain", 0L);
  file.attr("/", "force_x_N", 0.0);
  file.attr("/", "force_y_N", -f);
  file.attr("/", "mean_force_N", f * 1e6);
  file.attr("/", "timestep_s", sp.dt / 10);
  file.attr("/", "friction", sp.rough ? 0.3 : 0.0);
  file.attr("/", "damping_per_s", 2e4);

  // Reference grains: the perturbed grain, a touching pair across the periodic seam, one row of
  // wall grains at each wall, and a mobile grain touching each wall grain.
  const double radius = 0.1e-3;
  std::vector<double> gx{ox, 0.25 * radius, sp.lx * l - 1.75 * radius}, gy{oy, 0.5 * oy, 0.5 * oy}, gr{radius, radius, radius};
  std::vector<std::uint8_t> wall{0, 0, 0};
  std::vector<int> ci{1}, cj{2};
  std::vector<double> fn{f * 1e6};
  const int columns = static_cast<int>(std::floor(sp.lx));
  for (int side = 0; side < 2; ++side) {
    const double yw = side == 0 ? 0.0 : sp.strip_height * l;
    const double ym = side == 0 ? yw + 2 * radius : yw - 2 * radius;
    for (int i = 0; i < columns; ++i) {
      const double xi = (i + 0.5) * l;
      gx.push_back(xi), gy.push_back(yw), gr.push_back(radius), wall.push_back(1);
      gx.push_back(xi), gy.push_back(ym), gr.push_back(radius), wall.push_back(0);
      ci.push_back(static_cast<int>(gx.size()) - 2);
      cj.push_back(static_cast<int>(gx.size()) - 1);
      fn.push_back(f * 1e6);
    }
  }
  file.write("/reference/x", gx, "m", "grain centre x");
  file.write("/reference/y", gy, "m", "grain centre y");
  file.write("/reference/radius", gr, "m", "grain radius");
  file.write("/reference/is_wall", wall, "1", "1 = frozen wall grain");
  file.write("/reference/contact_i", ci, "1", "first grain of each reference contact");
  file.write("/reference/contact_j", cj, "1", "second grain of each reference contact");
  file.write("/reference/fn", fn, "N", "normal force of each reference contact");

  file.ensure_group("/grid");
  file.attr("/grid", "cell", l);
  file.attr("/grid", "origin_x", ox);
  file.attr("/grid", "origin_y", oy);
  file.attr("/grid", "ix_min", static_cast<long>(grid.ix_min));
  file.attr("/grid", "iy_min", static_cast<long>(grid.iy_min));
  file.attr("/grid", "nx", static_cast<long>(grid.nx));
  file.attr("/grid", "ny", static_cast<long>(grid.ny));

  // Probe series.
  const std::size_t P = sp.probes.size(), T = static_cast<std::size_t>(std::max(sp.samples, 2));
  std::vector<double> pos, time(T), step(T), ke(T, 0.0), txx(T * P), tyy(T * P), txy(T * P);
  for (std::size_t i = 0; i < T; ++i) time[i] = double(i) * sp.dt, step[i] = double(i) * 10;
  constexpr double kPi = 3.14159265358979323846;
  auto smooth_step = [&](double u) { return 0.5 * (1 + std::tanh(u / sp.rise_time)); };
  std::vector<std::vector<double>> yy_series(P);
  std::vector<probes::ResponseContext> contexts(P);
  for (std::size_t p = 0; p < P; ++p) {
    const auto [px, py] = sp.probes[p];
    pos.push_back(px), pos.push_back(py);
    const int ix = static_cast<int>(std::lround(px)), iy = static_cast<int>(std::lround(py));
    if (!field.contains(ix, iy)) throw InputError("synthetic run: probe outside the grid");
    const std::size_t k = field.index(ix, iy);
    const double s_xx = field.xx[k] * f / l, s_yy = field.yy[k] * f / l, s_xy = field.xy[k] * f / l;
    const double d = std::hypot(px, py) * l;
    const double wd = (py < 0 ? py + sp.force_height : sp.strip_height - sp.force_height - py) * l;
    const double ta = sp.delay + d / sp.wave_speed, tr = sp.delay + (d + 2 * wd) / sp.wave_speed;
    for (std::size_t i = 0; i < T; ++i) {
      const double t = time[i];
      const double ua = std::max(t - ta, 0.0), ur = std::max(t - tr, 0.0);
      const double shape = smooth_step(t - ta) * (1 + std::exp(-ua / sp.relax_time) +
                                                  sp.oscillation_amplitude * std::sin(2 * kPi * sp.oscillation_frequency * ua) *
                                                      std::exp(-ua / sp.oscillation_decay)) +
                           0.5 * smooth_step(t - tr) * std::exp(-ur / sp.relax_time);
      txx[i * P + p] = s_xx * shape;
      tyy[i * P + p] = s_yy * shape;
      txy[i * P + p] = s_xy * shape;
    }
    yy_series[p].resize(T);
    for (std::size_t i = 0; i < T; ++i) yy_series[p][i] = tyy[i * P + p];
    probes::ResponseContext& c = contexts[p];
    c.t0 = 0.0;
    c.sigma_t0 = 0.0;
    c.distance = d;
    c.wall_distance = wd;
    c.sign = py < 0 ? 1 : -1;
  }
  file.write_matrix("/probes/position", pos, P, 2, "l", "probe cells (x, y) relative to the force, y upward");
  file.write("/probes/time", time, "s", "sample times, t = 0: force switched on");
  file.write("/probes/step", step, "1", "step of each sample");
  file.write_matrix("/probes/sigma_xx", txx, T, P, "N/m", "response sigma_xx at the probes");
  file.write_matrix("/probes/sigma_yy", tyy, T, P, "N/m", "response sigma_yy at the probes");
  file.write_matrix("/probes/sigma_xy", txy, T, P, "N/m", "response sigma_xy at the probes");
  file.write("/probes/kinetic_energy", ke, "J", "kinetic energy");

  const std::size_t rows = static_cast<std::size_t>(ny), cols = static_cast<std::size_t>(grid.nx);
  file.write_matrix("/static/sigma_xx", sxx, rows, cols, "N/m", "final response sigma_xx");
  file.write_matrix("/static/sigma_yy", syy, rows, cols, "N/m", "final response sigma_yy");
  file.write_matrix("/static/sigma_xy", sxy, rows, cols, "N/m", "final response sigma_xy");
  file.write("/static/ux", std::vector<double>(gx.size(), 0.0), "m", "final displacement x");
  file.write("/static/uy", std::vector<double>(gx.size(), 0.0), "m", "final displacement y");
  file.write("/static/dfn", std::vector<double>(fn.size(), 0.0), "N", "change of normal force per reference contact");
  file.write("/static/dft", std::vector<double>(fn.size(), 0.0), "N", "change of tangential force per reference contact");

  // Events: what the online detector reports, fed sample by sample.
  std::vector<std::string> kinds{"perturb"}, rules{"force switched on"};
  std::vector<double> ev_step{0}, ev_time{0}, ev_probe{-1}, ev_value{f};
  if (sp.store_events) {
    for (std::size_t p = 0; p < P; ++p) {
      probes::OnlineEventDetector det(contexts[p], sp.rules);
      std::vector<probes::ResponseEvent> found;
      for (std::size_t i = 0; i < T; ++i)
        for (auto& e : det.push(time[i], yy_series[p][i])) found.push_back(e);
      for (auto& e : det.finish()) found.push_back(e);
      for (const probes::ResponseEvent& e : found) {
        kinds.push_back(e.kind);
        rules.push_back(e.rule);
        ev_step.push_back(double(e.sample) * 10);
        ev_time.push_back(e.time + (e.kind == "A" ? sp.event_shift : 0.0));
        ev_probe.push_back(double(p));
        ev_value.push_back(e.value);
      }
    }
  }
  kinds.push_back("equilibrium");
  rules.push_back("synthetic end");
  ev_step.push_back(double(T - 1) * 10);
  ev_time.push_back(time.back());
  ev_probe.push_back(-1);
  ev_value.push_back(0.0);
  write_strings(file, "/events/kind", kinds, "1", "event kind");
  write_strings(file, "/events/rule", rules, "1", "the rule that fired");
  file.write("/events/step", ev_step, "1", "step of the event");
  file.write("/events/time", ev_time, "s", "time of the event");
  file.write("/events/probe", ev_probe, "1", "probe index, -1: none");
  file.write("/events/value", ev_value, "N/m", "stress at the event");
  file.commit();
  return field;
}

}  // namespace granwave::analysis

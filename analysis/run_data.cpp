#include "analysis/run_data.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "analysis/number_text.h"
#include "io/h5.h"
#include "probes/coarse_grain.h"
#include "sim/errors.h"

namespace granwave::analysis {

using detail::num;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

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
  if (!std::isfinite(v)) throw InputError(f.path() + ": attribute " + obj + "@" + name + " is not a finite number");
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
  } else if (std::isfinite(mb) && std::isfinite(mt)) {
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

}  // namespace granwave::analysis

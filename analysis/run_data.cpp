#include "analysis/run_data.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "analysis/number_text.h"
#include "probes/coarse_grain.h"
#include "core/errors.h"

namespace granwave::analysis {

using detail::num;

namespace {

/// Locates the walls from the reference packing; heights in l relative to the force.
void locate_walls(const io::RunReference& ref, double origin_y, RunInfo& in, int iy_min, int ny) {
  const double grid_lo = iy_min - 0.5, grid_hi = iy_min + ny - 0.5;
  in.wall_bottom = grid_lo;
  in.wall_top = grid_hi;
  in.wall_source = "grid edges (no wall grains in /reference)";
  const std::vector<double>& y = ref.y;
  const std::vector<std::uint8_t>& wall = ref.is_wall;
  if (y.empty()) return;
  const std::size_t n = y.size();
  std::vector<char> touching(n, 0);
  bool have_contacts = false;
  for (std::size_t k = 0; k < ref.contact_i.size(); ++k) {
    const std::size_t a = ref.contact_i[k], b = ref.contact_j[k];  // in range (io::RunFile::reference)
    if (wall[a] && !wall[b]) touching[a] = 1, have_contacts = true;
    if (wall[b] && !wall[a]) touching[b] = 1, have_contacts = true;
  }
  const double oy = in.cell > 0 ? 1.0 / in.cell : 0.0;
  double sb = 0, st = 0, mb = -std::numeric_limits<double>::infinity(), mt = std::numeric_limits<double>::infinity();
  long nb = 0, nt = 0;
  for (std::size_t a = 0; a < n; ++a) {
    if (!wall[a]) continue;
    const double h = (y[a] - origin_y) * oy;  // [l]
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

std::vector<std::vector<double>> split_columns(const std::vector<double>& flat, std::size_t rows, std::size_t cols) {
  std::vector<std::vector<double>> out(cols, std::vector<double>(rows));
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) out[c][r] = flat[r * cols + c];
  return out;
}

}  // namespace

double RunInfo::force() const { return std::hypot(force_x, force_y); }

RunData read_run(const std::string& path) {
  const io::RunFile file(path);
  const io::RunAttributes at = file.attributes();
  RunData run;
  RunInfo& in = run.info;
  in.path = path;
  in.scene_text = at.scene_text;
  in.scene_name = at.scene_name;
  in.status = at.status;
  in.granwave_version = at.granwave_version;
  in.git_hash = at.git_hash;
  in.seed = at.seed;
  in.force_x = at.force_x;
  in.force_y = at.force_y;
  in.source = at.source;
  in.source_pulse = at.source_pulse;
  in.mean_force = at.mean_force;
  in.timestep = at.timestep;
  in.friction = at.friction;
  in.damping = at.damping;
  if (!(in.force() > 0)) throw InputError(path + ": the point force (force_x_N, force_y_N) is zero");

  const io::RunGrid& grid = file.grid();
  in.cell = grid.cell;
  const int ix_min = grid.ix_min, iy_min = grid.iy_min, nx = grid.nx, ny = grid.ny;
  in.lx = grid.lx;
  in.lx_source = "/box";
  // The grid spans the period: nx = 2M + 1 cells with M = ⌈lx/2l − 1/2⌉ (probes::make_periodic_grid).
  if (!(in.lx <= (nx + 2.0) * in.cell))
    throw InputError(path + ": the period in x, " + num(in.lx) + " m (/box), is wider than the " + std::to_string(nx) +
                     " cells of /grid");

  // Static field, per unit force.
  ResponseField& fld = run.field;
  fld.ix_min = ix_min;
  fld.iy_min = iy_min;
  fld.nx = nx;
  fld.ny = ny;
  const double scale = in.cell / in.force();
  for (auto [name, dst] : {std::pair{"sigma_xx", &fld.xx}, {"sigma_yy", &fld.yy}, {"sigma_xy", &fld.xy}}) {
    *dst = file.static_field(name);
    for (double& v : *dst) v *= scale;
  }

  // Column centroids: a periodic grid's seam columns may be clipped.
  std::vector<double> cx(static_cast<std::size_t>(nx));
  for (int i = 0; i < nx; ++i) cx[static_cast<std::size_t>(i)] = ix_min + i;
  {
    const probes::CellGrid g = probes::make_periodic_grid(grid.origin_x, grid.origin_y, in.cell, in.lx, grid.origin_y, grid.origin_y);
    if (g.nx == nx && g.ix_min == ix_min)
      for (int i = 0; i < nx; ++i) cx[static_cast<std::size_t>(i)] = g.centre_x(ix_min + i);
  }
  fld.x = cx;

  locate_walls(file.reference(), grid.origin_y, in, iy_min, ny);
  if (!(in.wall_bottom < 0 && in.wall_top > 0))
    throw InputError(path + ": the force is not between the walls (bottom " + num(in.wall_bottom) + " l, top " +
                     num(in.wall_top) + " l relative to it)");

  // Probes.
  if (file.has_probes()) {
    io::ProbeSeries ps = file.probes();
    const std::size_t P = ps.probes(), T = ps.time.size();
    for (std::size_t p = 0; p < P; ++p) {
      run.probe_x.push_back(ps.position[2 * p]);
      run.probe_y.push_back(ps.position[2 * p + 1]);
    }
    if (P > 0) {
      run.time = std::move(ps.time);
      run.sigma_xx = split_columns(ps.sigma_xx, T, P);
      run.sigma_yy = split_columns(ps.sigma_yy, T, P);
      run.sigma_xy = split_columns(ps.sigma_xy, T, P);
    }
  }

  if (file.has_events()) run.events = file.events();

  // The wave field: band centres in metres from the source, the bins in their stored order (bin i
  // centred at x − x_source = i·w modulo L_x, the analysis's).
  if (file.has_wavefield()) {
    io::WaveFieldSeries ws = file.read_wavefield();
    const io::WaveFieldLayout& lay = ws.layout;
    WaveField& w = run.wavefield.emplace();
    w.time = std::move(ws.time);
    for (double yl : lay.y) w.y.push_back(yl * lay.band);
    w.lx = lay.lx;
    w.nx = lay.nx;
    w.values = std::move(ws.values);
    w.count = lay.count;
    w.damping = lay.damping;
    run.moduli = {lay.bulk, lay.shear, lay.density, lay.c_l, lay.c_t};
  }
  return run;
}

}  // namespace granwave::analysis

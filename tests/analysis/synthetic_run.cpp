#include "tests/analysis/synthetic_run.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/elastic.h"
#include "granwave_version.h"
#include "io/h5.h"
#include "probes/coarse_grain.h"
#include "io/run_file.h"
#include "core/errors.h"

namespace granwave::test {

analysis::ResponseField write_synthetic_run(const std::string& path, const SyntheticRun& sp) {
  if (!(sp.force_height > 0 && sp.strip_height > sp.force_height)) throw InputError("synthetic run: need 0 < h0 < H");
  if (!(sp.lx >= 3)) throw InputError("synthetic run: need lx >= 3 l");
  const double l = sp.cell, f = sp.force;
  const double ox = 0.5 * sp.lx * l, oy = sp.force_height * l;
  const probes::CellGrid grid = probes::make_periodic_grid(ox, oy, l, sp.lx * l, 0.0, sp.strip_height * l);

  // The static field: the strip solution at the cell centres (column centroids).
  analysis::elastic::ElasticProblem pb;
  pb.kind = analysis::elastic::ElasticProblem::Kind::Strip;
  pb.walls = sp.rough ? analysis::elastic::ElasticProblem::Walls::Rough : analysis::elastic::ElasticProblem::Walls::Smooth;
  pb.height = sp.strip_height;
  pb.width = sp.lx;
  pb.nu = sp.nu;
  pb.load_width = sp.load_width;
  pb.force_height = sp.force_height;
  std::vector<double> x, depths;
  for (int i = grid.ix_min; i < grid.ix_min + grid.nx; ++i) x.push_back(grid.centre_x(i));
  for (int iy = grid.iy_min; iy < grid.iy_min + grid.ny; ++iy)
    depths.push_back(std::clamp(-double(iy), pb.min_depth(), pb.max_depth()));
  const analysis::elastic::StressProfile sol = analysis::elastic::solve(pb, x, depths);
  analysis::ResponseField field;
  field.ix_min = grid.ix_min;
  field.iy_min = grid.iy_min;
  field.nx = grid.nx;
  field.ny = grid.ny;
  field.x = x;
  field.xx = sol.sigma_xx;
  field.yy = sol.sigma_yy;
  field.xy = sol.sigma_xy;
  std::mt19937_64 rng(sp.noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> sxx(field.xx), syy(field.yy), sxy(field.xy);
  for (auto* v : {&sxx, &syy, &sxy})
    for (double& s : *v) s = (s + sp.noise * gauss(rng)) * f / l;  // [N/m]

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
  const io::RunGrid rgrid{l, ox, oy, grid.ix_min, grid.iy_min, grid.nx, grid.ny, sp.lx * l, sp.strip_height * l};
  io::RunWriter w(path, {gx, gy, gr, wall, ci, cj, fn}, rgrid, pos, nullptr, io::RunSeries{P, false, false});
  h5::File& file = w.file();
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

  for (std::size_t i = 0; i < T; ++i) {
    const auto row = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + i * P, v.begin() + (i + 1) * P); };
    w.sample(time[i], static_cast<long>(step[i]), ke[i], row(txx), row(tyy), row(txy));
  }
  w.write_static({sxx, syy, sxy}, std::vector<double>(gx.size(), 0.0), std::vector<double>(gx.size(), 0.0),
                 std::vector<double>(fn.size(), 0.0), std::vector<double>(fn.size(), 0.0));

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
  std::vector<io::RunEvent> events;
  for (std::size_t k = 0; k < kinds.size(); ++k)
    events.push_back({kinds[k], static_cast<long>(ev_step[k]), ev_time[k], static_cast<int>(ev_probe[k]), ev_value[k],
                      rules[k], k == 0 ? "N" : "N/m"});
  io::RunWriter::write_events(file, "/events", events);
  w.commit(path);
  return field;
}

}  // namespace granwave::test

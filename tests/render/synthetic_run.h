#pragma once
// A tiny synthetic run.h5 and packing.h5, written exactly as probes/run_file.h and
// io/packing_io.cpp lay them out, for the render reader and CLI tests.
//
// 30 grains on a square lattice, 6 columns × 5 rows of radius R (spacing 2R, overlap 0.1 %),
// periodic in x with Lx = 12R, the top and bottom rows frozen as walls; contacts between lattice
// neighbours, including the 5 that cross the periodic seam. The grid has cells of side l = 2R
// centred on grain 15 (row 2, column 3), 6 × 5 cells. Two probes below the force, 3 snapshots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/scene.h"
#include "io/h5.h"
#include "io/packing_io.h"
#include "render_test_util.h"

namespace granwave::render::test {

/// test::temp_dir() for the current test, removed at the end of a test that passed.
struct TempFolder {
  std::filesystem::path path = temp_dir();
  ~TempFolder() {
    std::error_code ec;
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(path, ec);
  }
};

struct SyntheticLattice {
  static constexpr int columns = 6, rows = 5;
  static constexpr double radius = 0.1e-3;                 // [m]
  static constexpr double spacing = 2.0 * radius / 1.001;  // [m] slight overlap: real contacts
  static constexpr std::size_t forced = 2 * columns + 3;
  static constexpr int snapshots = 3, samples = 60, probes = 2;
  static constexpr int ix_min = -3, nx = 6, iy_min = -2, ny = 5;
  static double lx() { return columns * spacing; }
  static double ly() { return rows * spacing; }

  std::vector<double> x, y, radii;
  std::vector<std::uint8_t> wall;
  std::vector<int> ci, cj;
  std::vector<double> fn;

  SyntheticLattice() {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) {
        x.push_back((c + 0.5) * spacing);
        y.push_back((r + 0.5) * spacing);
        radii.push_back(radius);
        wall.push_back(r == 0 || r == rows - 1 ? 1 : 0);
      }
    auto add = [&](int a, int b) {
      ci.push_back(std::min(a, b));
      cj.push_back(std::max(a, b));
      fn.push_back(0.2 + 0.1 * ((a * 7 + b * 3) % 5));  // [N] a little disorder
    };
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) {
        const int a = r * columns + c;
        add(a, r * columns + (c + 1) % columns);  // horizontal; c = 5 crosses the seam
        if (r + 1 < rows) add(a, (r + 1) * columns + c);
      }
  }
};

/// σ_yy-like response of cell (ix, iy) scaled by s: compression below the force, relief above.
inline double synthetic_sigma(int ix, int iy, double s) {
  const double depth = std::abs(iy) + 1.0;
  return s * (iy <= 0 ? 1.0 : -0.5) * std::exp(-ix * ix / (2.0 * depth)) / depth;
}

inline void write_synthetic_packing(const std::string& path) {
  const SyntheticLattice g;
  auto f = h5::File::create(path);
  write_provenance(f, Provenance{"synthetic", "name = \"synthetic\"\n", 7, "test"});
  f.write("/grains/x", g.x, "m", "grain centre x");
  f.write("/grains/y", g.y, "m", "grain centre y");
  f.write("/grains/radius", g.radii, "m", "grain radius");
  f.write("/grains/mass", std::vector<double>(g.x.size(), 1e-8), "kg", "grain mass");
  f.write("/grains/is_wall", g.wall, "1", "1 = frozen wall grain");
  f.write("/box", std::vector<double>{SyntheticLattice::lx(), SyntheticLattice::ly()}, "m", "box [Lx, Ly]");
  f.attr("/box", "periodic_y", 0L);
  f.write("/contacts/i", g.ci, "1", "first grain");
  f.write("/contacts/j", g.cj, "1", "second grain");
  f.write("/contacts/fn", g.fn, "N", "normal force");
  f.write("/contacts/ft", std::vector<double>(g.fn.size(), 0.0), "N", "tangential force");
  f.write_scalar("/stats/pressure", 2e3, "N/m", "pressure");
  f.write_scalar("/stats/z", 4.2, "1", "coordination");
  f.write_scalar("/stats/phi", 0.85, "1", "packing fraction");
  f.commit();
}

/// Writes a complete run.h5. The stored scene asks for 200 × 160 pictures. Without `box` the file
/// lacks /box and /grid@lx, ly, as run.h5 files written before they were added do.
inline void write_synthetic_run(const std::string& path, bool box = true) {
  using L = SyntheticLattice;
  const L g;
  const Scene scene = cli::parse_scene("name = \"synthetic\"\n[render]\nwidth = 200\nheight = 160\n", "synthetic");
  auto f = h5::File::create(path);
  write_provenance(f, Provenance{scene.name, cli::resolved_scene_toml(scene), 7, "test"});
  f.attr("/", "status", std::string("complete"));
  f.attr("/", "force_grain", static_cast<long>(L::forced));
  f.attr("/", "force_x_N", 0.0);
  f.attr("/", "force_y_N", -1e-7);
  f.attr("/", "mean_force_N", 0.3);
  f.attr("/", "timestep_s", 1e-8);
  f.attr("/", "friction", 0.3);
  f.attr("/", "damping_per_s", 2e4);

  f.write("/reference/x", g.x, "m", "reference grain centre x");
  f.write("/reference/y", g.y, "m", "reference grain centre y");
  f.write("/reference/radius", g.radii, "m", "grain radius");
  f.write("/reference/is_wall", g.wall, "1", "1 = frozen wall grain");
  f.write("/reference/contact_i", g.ci, "1", "first grain of each reference contact");
  f.write("/reference/contact_j", g.cj, "1", "second grain of each reference contact");
  f.write("/reference/fn", g.fn, "N", "normal force of each reference contact");

  f.ensure_group("/grid");
  f.attr("/grid", "cell", 2.0 * L::radius);
  f.attr("/grid", "origin_x", g.x[L::forced]);
  f.attr("/grid", "origin_y", g.y[L::forced]);
  f.attr("/grid", "ix_min", static_cast<long>(L::ix_min));
  f.attr("/grid", "iy_min", static_cast<long>(L::iy_min));
  f.attr("/grid", "nx", static_cast<long>(L::nx));
  f.attr("/grid", "ny", static_cast<long>(L::ny));
  if (box) {
    f.attr("/grid", "lx", L::lx());
    f.attr("/grid", "ly", L::ly());
    f.write("/box", std::vector<double>{L::lx(), L::ly()}, "m", "box size [Lx, Ly]");
  }

  const std::vector<double> position{0, -1, 0, -2};
  f.write_matrix("/probes/position", position, L::probes, 2, "l", "probe cells (x, y) in l");
  std::vector<double> time, step, sxx, syy, sxy, ke;
  for (int k = 0; k < L::samples; ++k) {
    const double t = k * 0.5e-6;
    time.push_back(t);
    step.push_back(k * 50.0);
    ke.push_back(1e-15 * std::exp(-t / 1e-5));
    for (int p = 0; p < L::probes; ++p) {
      const double arrival = (p + 1) * 2e-6;
      const double v =
          t < arrival ? 0.0 : (1.0 - std::exp(-(t - arrival) / 2e-6) * std::cos((t - arrival) / 2e-6)) * 1e-4;
      syy.push_back(v);
      sxx.push_back(0.3 * v);
      sxy.push_back(0.0);
    }
  }
  f.write_matrix("/probes/time", time, time.size(), 1, "s", "sample times");
  f.write_matrix("/probes/step", step, step.size(), 1, "1", "step");
  f.write_matrix("/probes/sigma_xx", sxx, time.size(), L::probes, "N/m", "response xx");
  f.write_matrix("/probes/sigma_yy", syy, time.size(), L::probes, "N/m", "response yy");
  f.write_matrix("/probes/sigma_xy", sxy, time.size(), L::probes, "N/m", "response xy");
  f.write_matrix("/probes/kinetic_energy", ke, time.size(), 1, "J", "kinetic energy");

  auto field = [&](double s, double factor) {
    std::vector<double> v;
    for (int iy = L::iy_min; iy < L::iy_min + L::ny; ++iy)
      for (int ix = L::ix_min; ix < L::ix_min + L::nx; ++ix) v.push_back(factor * synthetic_sigma(ix, iy, s));
    return v;
  };
  std::vector<double> stime, fxx, fyy, fxy;
  for (int k = 0; k < L::snapshots; ++k) {
    stime.push_back((k + 1) * 5e-6);
    for (auto [out, factor] : {std::pair{&fxx, 0.3}, std::pair{&fyy, 1.0}, std::pair{&fxy, 0.1}}) {
      const auto v = field(1e-4 * (k + 1), factor);
      out->insert(out->end(), v.begin(), v.end());
    }
  }
  const std::size_t cells = static_cast<std::size_t>(L::nx) * L::ny;
  f.write_matrix("/snapshots/time", stime, stime.size(), 1, "s", "snapshot time");
  f.write_matrix("/snapshots/sigma_xx", fxx, stime.size(), cells, "N/m", "field xx");
  f.write_matrix("/snapshots/sigma_yy", fyy, stime.size(), cells, "N/m", "field yy");
  f.write_matrix("/snapshots/sigma_xy", fxy, stime.size(), cells, "N/m", "field xy");

  f.write_matrix("/static/sigma_xx", field(2e-4, 0.3), L::ny, L::nx, "N/m", "final response xx");
  f.write_matrix("/static/sigma_yy", field(2e-4, 1.0), L::ny, L::nx, "N/m", "final response yy");
  f.write_matrix("/static/sigma_xy", field(2e-4, 0.1), L::ny, L::nx, "N/m", "final response xy");
  f.write("/static/ux", std::vector<double>(g.x.size(), 0.0), "m", "final displacement x");
  f.write("/static/uy", std::vector<double>(g.x.size(), -1e-12), "m", "final displacement y");
  std::vector<double> dfn;
  for (std::size_t k = 0; k < g.ci.size(); ++k) {
    // Compression below the forced grain, relief above it.
    const double ym = 0.5 * (g.y[g.ci[k]] + g.y[g.cj[k]]) - g.y[L::forced];
    dfn.push_back((ym < 0 ? 1e-8 : -0.6e-8) * (1.0 + 0.2 * static_cast<double>(k % 3)));
  }
  f.write("/static/dfn", dfn, "N", "final change of normal force");
  f.write("/static/dft", std::vector<double>(dfn.size(), 0.0), "N", "final tangential force");

  f.write_strings("/events/kind", {"perturb", "A", "B", "A", "A'", "B'", "equilibrium"}, "event kind");
  f.write_strings("/events/rule", {"force on", "r2", "r4", "r2", "r5", "r6", "tolerance"}, "rule");
  f.write("/events/step", std::vector<int>{0, 80, 200, 120, 300, 400, 1000}, "1", "step");
  f.write("/events/time", std::vector<double>{0, 4e-6, 1e-5, 6e-6, 1.5e-5, 2e-5, 2.9e-5}, "s", "time");
  f.write("/events/probe", std::vector<int>{-1, 0, 0, 1, 0, 0, -1}, "1", "probe");
  f.write("/events/value", std::vector<double>{1e-7, 1.2e-4, 0.9e-4, 1.1e-4, 1.05e-4, 1e-4, 0}, "N/m", "value");
  f.commit();
}

}  // namespace granwave::render::test

#pragma once
// A tiny synthetic run.h5 (through io/run_file.h's writer) and packing.h5 (as
// io/packing_io.cpp lays it out), for the render reader and CLI tests.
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

#include "run/scene.h"
#include "io/h5.h"
#include "io/packing_io.h"
#include "io/run_file.h"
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

/// Writes a complete run.h5 through the run file's writer (io/run_file.h). The stored scene
/// asks for 200 × 160 pictures.
inline void write_synthetic_run(const std::string& path) {
  using L = SyntheticLattice;
  const L g;
  const Scene scene = granwave::parse_scene("name = \"synthetic\"\n[render]\nwidth = 200\nheight = 160\n", "synthetic");
  const io::RunGrid grid{2.0 * L::radius, g.x[L::forced], g.y[L::forced], L::ix_min, L::iy_min, L::nx, L::ny, L::lx(), L::ly()};
  const std::vector<double> position{0, -1, 0, -2};
  io::RunWriter w(path, {g.x, g.y, g.radii, g.wall, g.ci, g.cj, g.fn}, grid, position, nullptr,
                  io::RunSeries{L::probes, true, false});
  h5::File& f = w.file();
  write_provenance(f, Provenance{scene.name, granwave::resolved_scene_toml(scene), 7, "test"});
  f.attr("/", "status", std::string("complete"));
  f.attr("/", "force_grain", static_cast<long>(L::forced));
  f.attr("/", "force_x_N", 0.0);
  f.attr("/", "force_y_N", -1e-7);
  f.attr("/", "mean_force_N", 0.3);
  f.attr("/", "timestep_s", 1e-8);
  f.attr("/", "friction", 0.3);
  f.attr("/", "damping_per_s", 2e4);

  for (int k = 0; k < L::samples; ++k) {
    const double t = k * 0.5e-6;
    std::vector<double> sxx, syy, sxy;
    for (int p = 0; p < L::probes; ++p) {
      const double arrival = (p + 1) * 2e-6;
      const double v =
          t < arrival ? 0.0 : (1.0 - std::exp(-(t - arrival) / 2e-6) * std::cos((t - arrival) / 2e-6)) * 1e-4;
      syy.push_back(v);
      sxx.push_back(0.3 * v);
      sxy.push_back(0.0);
    }
    w.sample(t, k * 50L, 1e-15 * std::exp(-t / 1e-5), sxx, syy, sxy);
  }

  auto field = [&](double s, double factor) {
    std::vector<double> v;
    for (int iy = L::iy_min; iy < L::iy_min + L::ny; ++iy)
      for (int ix = L::ix_min; ix < L::ix_min + L::nx; ++ix) v.push_back(factor * synthetic_sigma(ix, iy, s));
    return v;
  };
  for (int k = 0; k < L::snapshots; ++k) {
    const double s = 1e-4 * (k + 1);
    w.snapshot((k + 1) * 5e-6, (k + 1) * 500L, {field(s, 0.3), field(s, 1.0), field(s, 0.1)});
  }
  std::vector<double> dfn;
  for (std::size_t k = 0; k < g.ci.size(); ++k) {
    // Compression below the forced grain, relief above it.
    const double ym = 0.5 * (g.y[g.ci[k]] + g.y[g.cj[k]]) - g.y[L::forced];
    dfn.push_back((ym < 0 ? 1e-8 : -0.6e-8) * (1.0 + 0.2 * static_cast<double>(k % 3)));
  }
  w.write_static({field(2e-4, 0.3), field(2e-4, 1.0), field(2e-4, 0.1)}, std::vector<double>(g.x.size(), 0.0),
                 std::vector<double>(g.x.size(), -1e-12), dfn, std::vector<double>(dfn.size(), 0.0));
  const std::vector<std::string> kind{"perturb", "A", "B", "A", "A'", "B'", "equilibrium"};
  const std::vector<std::string> rule{"force on", "r2", "r4", "r2", "r5", "r6", "tolerance"};
  const std::vector<long> step{0, 80, 200, 120, 300, 400, 1000};
  const std::vector<double> time{0, 4e-6, 1e-5, 6e-6, 1.5e-5, 2e-5, 2.9e-5};
  const std::vector<int> probe{-1, 0, 0, 1, 0, 0, -1};
  const std::vector<double> value{1e-7, 1.2e-4, 0.9e-4, 1.1e-4, 1.05e-4, 1e-4, 0};
  std::vector<io::RunEvent> events;
  for (std::size_t k = 0; k < kind.size(); ++k)
    events.push_back({kind[k], step[k], time[k], probe[k], value[k], rule[k], k == 0 ? "N" : "N/m"});
  io::RunWriter::write_events(f, "/events", events);
  w.commit(path);
}

}  // namespace granwave::render::test

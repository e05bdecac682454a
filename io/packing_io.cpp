#include "io/packing_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "granwave_version.h"
#include "io/granwave_file.h"
#include "io/h5.h"
#include "io/text_file.h"
#include "sim/contact_network.h"
#include "core/errors.h"

namespace granwave {

void write_provenance(h5::File& f, const Provenance& p) {
  f.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  f.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  f.attr("/", "scene_name", p.scene_name);
  f.attr("/", "scene", p.scene_text);
  f.attr("/", "seed", static_cast<long>(p.seed));
  f.attr("/", "command", p.command);
  f.attr("/", "units", std::string("SI: lengths m, forces N, 2D stress and pressure N/m, time s, mass kg"));
}

void write_packing_h5(const std::string& path, const Packing& pk, const Material& material,
                      const Provenance& provenance) {
  auto f = h5::File::create(path);
  write_provenance(f, provenance);
  const Grains& g = pk.grains;
  f.write("/grains/x", g.x, "m", "grain centre x, periodic in [0, Lx)");
  f.write("/grains/y", g.y, "m", "grain centre y, in [0, Ly)");
  f.write("/grains/radius", g.radius, "m", "grain radius");
  f.write("/grains/mass", g.mass, "kg", "grain mass, 4/3 pi R^3 rho (spheres constrained to the plane)");
  f.write("/grains/is_wall", g.is_wall, "1", "1 = frozen wall grain (rough wall), 0 = mobile");
  std::vector<std::uint8_t> ratt = pk.rattler;
  ratt.resize(g.size(), 0);
  f.write("/grains/is_rattler", ratt, "1", "1 = rattler (fewer force-bearing contacts than the threshold)");
  f.write("/box", std::vector<double>{pk.box.lx, pk.box.ly}, "m", "box size [Lx, Ly]; x periodic");
  f.attr("/box", "periodic_y", static_cast<long>(pk.box.periodic_y ? 1 : 0));
  f.attr("/", "position_frame", io::box_frame);

  // Contacts of the reference state: the normal forces from the Hertz law, the tangential ones the
  // prepared springs (zero after a frictionless preparation).
  Material m = material;
  m.friction = 0.0;
  const ContactNetwork net = contact_network(g, pk.box, HertzMindlin(m), default_skin(g));
  const std::vector<double> spring = springs_on(net.pairs, pk.springs);
  std::vector<int> ci, cj;
  std::vector<double> fn, ft;
  for (std::size_t p = 0; p < net.size(); ++p) {
    if (!net.touching(p)) continue;
    ci.push_back(net.pairs.i[p]);
    cj.push_back(net.pairs.j[p]);
    fn.push_back(net.fn[p]);
    ft.push_back(spring[p]);
  }
  f.write("/contacts/i", ci, "1", "index of the first grain of the contact");
  f.write("/contacts/j", cj, "1", "index of the second grain (j > i)");
  f.write("/contacts/fn", fn, "N", "normal contact force (Hertz), repulsive positive");
  f.write("/contacts/ft", ft, "N",
          "tangential contact force on j along z x n: the prepared Mindlin spring (zero after a frictionless "
          "preparation), taken up by run");
  const PackingStats& s = pk.stats;
  f.write_scalar("/stats/phi", s.phi, "1", "packing fraction: disc area / box area");
  f.write_scalar("/stats/z", s.z, "1", "mean coordination number excluding rattlers");
  f.write_scalar("/stats/z_all", s.z_all, "1", "mean coordination number over all mobile grains");
  f.write_scalar("/stats/rattlers", s.rattlers, "1", "number of rattlers excluded from z");
  f.write_scalar("/stats/contacts", s.contacts, "1", "number of force-bearing contacts, the rows of /contacts");
  f.write_scalar("/stats/pressure", s.pressure, "N/m",
                 "2D pressure (sigma_xx + sigma_yy)/2 of the periodic cell, before the walls were frozen");
  f.write_scalar("/stats/mean_force", s.mean_force, "N",
                 "<f>: mean normal force of the /contacts (the point force of run is scaled by it)");
  f.write_scalar("/stats/max_residual_force", s.max_residual, "N", "largest net force on a mobile grain");
  f.write_scalar("/stats/max_residual_relative", s.max_residual_rel, "1",
                 "max residual force / <f> (with the tangential springs when /stats/preparation_friction > 0)");
  f.write_scalar("/stats/max_torque_residual_relative", s.max_torque_residual_rel, "1",
                 "max |net torque| / R on a mobile grain, over <f> (zero without springs)");
  f.write_scalar("/stats/preparation_friction", s.friction, "1",
                 "mu_prep of the compression (0: frictionless; 1e6: no sliding)");
  f.write_scalar("/stats/sliding_fraction", s.sliding_fraction, "1",
                 "fraction of the /contacts at the Coulomb cap |ft| = mu_prep fn");
  f.write_scalar("/stats/wall_seconds", s.wall_seconds, "s", "wall-clock time of the preparation");
  f.write_scalar("/stats/gas_seconds", s.gas_seconds, "s", "of which placing the random gas");
  f.write_scalar("/stats/compress_seconds", s.compress_seconds, "s", "of which FIRE up to the first jammed state");
  f.write_scalar("/stats/servo_seconds", s.servo_seconds, "s", "of which steps in phi with FIRE far from the pressure");
  f.write_scalar("/stats/newton_seconds", s.newton_seconds, "s", "of which Newton on the enthalpy (pressure, forces)");
  f.write_scalar("/stats/servo_iterations", s.outer_iterations, "1", "pressure-servo iterations");
  f.write_scalar("/stats/compress_fire_steps", s.compress_fire_steps, "1", "FIRE steps of the compression");
  f.write_scalar("/stats/servo_fire_steps", s.servo_fire_steps, "1", "FIRE steps of the servo");
  f.write_scalar("/stats/newton_iterations", s.newton_iterations, "1", "iterations of the enthalpy Newton");
  f.attr("/", "shear_modulus_Pa", material.shear_modulus);
  f.attr("/", "poisson_ratio", material.poisson_ratio);
  f.attr("/", "density_kg_m3", material.density);
  f.commit();
}

namespace {

/// Refuses grains that sit inside one another (an overlap deeper than the smaller radius:
/// duplicated or coincident lines), which no contact law can resolve (forces and p become NaN).
/// Grid of cells of side 2 R_max, each pair tested once; `name_of(a)` says where grain a came from.
void check_overlaps(const Packing& pk, const std::function<std::string(std::size_t)>& name_of) {
  const Grains& g = pk.grains;
  const Box& box = pk.box;
  const std::size_t n = g.size();
  double rmax = 0.0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  // At most ~4 cells per grain, so a sparse packing in a large box costs no memory.
  double side = 2.0 * rmax;
  while ((box.lx / side) * (box.ly / side) > 4.0 * static_cast<double>(n) + 16.0) side *= 2.0;
  const int ncx = std::max(1, static_cast<int>(box.lx / side));
  const int ncy = std::max(1, static_cast<int>(box.ly / side));
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(ncx) * ncy);
  auto cell_of = [&](double v, double l, int nc) { return std::clamp(static_cast<int>(v / l * nc), 0, nc - 1); };
  for (std::size_t a = 0; a < n; ++a) {
    const int cx = cell_of(g.x[a], box.lx, ncx), cy = cell_of(g.y[a], box.ly, ncy);
    std::vector<int> near;
    for (int dy = -1; dy <= 1; ++dy) {
      const int yy = cy + dy;
      if (!box.periodic_y && (yy < 0 || yy >= ncy)) continue;
      for (int dx = -1; dx <= 1; ++dx) near.push_back(((yy + ncy) % ncy) * ncx + (cx + dx + ncx) % ncx);
    }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (int c : near)
      for (std::size_t b : cells[c]) {
        const double d = std::hypot(box.dx(g.x[a], g.x[b]), box.dy(g.y[a], g.y[b]));
        const double depth = g.radius[a] + g.radius[b] - d;  // [m]
        const double rmin = std::min(g.radius[a], g.radius[b]);
        if (depth > rmin) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "overlaps %s by %.3g m, more than the smaller radius %.3g m (centres %.3g m apart)",
                        name_of(b).c_str(), depth, rmin, d);
          throw InputError(name_of(a) + ": " + buf + "; a duplicated or misplaced grain?");
        }
      }
    cells[static_cast<std::size_t>(cy) * ncx + cx].push_back(a);
  }
}

}  // namespace

Packing read_packing_h5(const std::string& path, PackingContacts* contacts) {
  auto f = h5::File::open(path);
  if (!f.exists("/grains/x") && f.exists("/probes"))
    throw InputError(path + ": this is a run file (run.h5), not a packing; pass the packing.h5 it was run on");
  if (!f.exists("/grains/x") && (f.exists("/moduli") || f.exists("/statics")))
    throw InputError(path + ": this is " + (f.exists("/moduli") ? "a modes.h5" : "an analysis.h5") +
                     ", not a packing; pass the packing.h5 (of 'granwave prepare') it was made from");
  Packing pk;
  Grains& g = pk.grains;
  g.x = f.read_doubles("/grains/x");
  const std::size_t n = g.x.size();
  g.y = f.read_doubles("/grains/y");
  g.radius = f.read_doubles("/grains/radius");
  g.mass = f.read_doubles("/grains/mass");
  g.is_wall = f.read_bytes("/grains/is_wall");
  if (g.y.size() != n || g.radius.size() != n || g.mass.size() != n || g.is_wall.size() != n)
    throw InputError(path + ": /grains datasets have different lengths");
  // A chunk zeroed with its checksum reads back without error: refused here, as values these
  // cannot all be (grains on one point, or of no size or mass).
  f.require_no_zero_chunk("/grains/x", g.x);
  f.require_no_zero_chunk("/grains/y", g.y);
  f.require_no_zero_chunk("/grains/radius", g.radius);
  f.require_no_zero_chunk("/grains/mass", g.mass);
  if (f.exists("/grains/is_rattler")) pk.rattler = f.read_bytes("/grains/is_rattler");
  g.inertia.resize(n);
  for (std::size_t a = 0; a < n; ++a) g.inertia[a] = 0.4 * g.mass[a] * g.radius[a] * g.radius[a];
  for (auto* v : {&g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque}) v->assign(n, 0.0);
  auto box = f.read_doubles("/box");
  if (box.size() != 2) throw InputError(path + ": /box must hold [Lx, Ly]");
  pk.box.lx = box[0];
  pk.box.ly = box[1];
  pk.box.periodic_y = f.read_attr_double("/box", "periodic_y") != 0.0;
  auto scalar = [&](const char* name) { return f.exists(name) ? f.read_scalar(name) : 0.0; };
  pk.stats.phi = scalar("/stats/phi");
  pk.stats.z = scalar("/stats/z");
  pk.stats.z_all = scalar("/stats/z_all");
  auto count = [&](const char* name) {
    const double v = scalar(name);
    if (!(v >= 0 && v <= std::numeric_limits<int>::max())) throw InputError(path + ": " + name + " is not a count");
    return static_cast<int>(v);
  };
  pk.stats.rattlers = count("/stats/rattlers");
  pk.stats.contacts = count("/stats/contacts");
  pk.stats.pressure = scalar("/stats/pressure");
  pk.stats.mean_force = scalar("/stats/mean_force");
  pk.stats.max_residual = scalar("/stats/max_residual_force");
  pk.stats.max_residual_rel = scalar("/stats/max_residual_relative");
  pk.stats.max_torque_residual_rel = scalar("/stats/max_torque_residual_relative");
  pk.stats.friction = scalar("/stats/preparation_friction");
  pk.stats.sliding_fraction = scalar("/stats/sliding_fraction");
  pk.stats.wall_seconds = scalar("/stats/wall_seconds");
  if (f.exists("/contacts/ft")) {
    const std::vector<double> ft = f.read_doubles("/contacts/ft");
    if (std::any_of(ft.begin(), ft.end(), [](double v) { return v != 0.0; })) {
      const std::vector<int> ci = f.read_ints("/contacts/i"), cj = f.read_ints("/contacts/j");
      if (ci.size() != ft.size() || cj.size() != ft.size())
        throw InputError(path + ": /contacts/i, j and ft have different lengths");
      for (std::size_t c = 0; c < ft.size(); ++c) {
        if (ci[c] < 0 || cj[c] <= ci[c] || static_cast<std::size_t>(cj[c]) >= n || !std::isfinite(ft[c]))
          throw InputError(path + ": /contacts row " + std::to_string(c) +
                           " is not a pair i < j of grains with a finite ft [N]");
        if (ft[c] != 0.0) pk.springs.push_back({ci[c], cj[c], ft[c]});
      }
      std::sort(pk.springs.begin(), pk.springs.end(),
                [](const TangentialSpring& a, const TangentialSpring& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    }
  }
  if (f.has_attr("/", "shear_modulus_Pa") && f.has_attr("/", "poisson_ratio") && f.has_attr("/", "density_kg_m3")) {
    Material m;
    m.shear_modulus = f.read_attr_double("/", "shear_modulus_Pa");
    m.poisson_ratio = f.read_attr_double("/", "poisson_ratio");
    m.density = f.read_attr_double("/", "density_kg_m3");
    pk.material = m;
  }
  if (!(pk.box.lx > 0) || !(pk.box.ly > 0) || !std::isfinite(pk.box.lx) || !std::isfinite(pk.box.ly))
    throw InputError(path + ": /box must hold a finite positive [Lx, Ly] [m]");
  for (std::size_t a = 0; a < n; ++a)
    if (!std::isfinite(g.x[a]) || !std::isfinite(g.y[a]) || !(g.radius[a] > 0) || !std::isfinite(g.radius[a]) ||
        !(g.mass[a] > 0) || !std::isfinite(g.mass[a]))
      throw InputError(path + ": grain " + std::to_string(a) +
                       " has a non-finite position or a radius [m] or mass [kg] that is not finite and > 0");
  check_overlaps(pk, [&](std::size_t a) { return path + ": grain " + std::to_string(a); });
  if (contacts) {
    PackingContacts& c = *contacts;
    c.i = f.read_ints("/contacts/i");
    c.j = f.read_ints("/contacts/j");
    c.fn = f.read_doubles("/contacts/fn");
    if (c.j.size() != c.i.size() || c.fn.size() != c.i.size())
      throw InputError(path + ": /contacts/i, j, fn differ in length (" + std::to_string(c.i.size()) + ", " +
                       std::to_string(c.j.size()) + ", " + std::to_string(c.fn.size()) + ")");
    for (std::size_t k = 0; k < c.i.size(); ++k)
      if (c.i[k] < 0 || c.j[k] < 0 || static_cast<std::size_t>(std::max(c.i[k], c.j[k])) >= n)
        throw InputError(path + ": /contacts row " + std::to_string(k) + " joins grains " + std::to_string(c.i[k]) +
                         " and " + std::to_string(c.j[k]) + ", but there are " + std::to_string(n));
  }
  return pk;
}

Packing read_packing_csv(const std::string& path, double density) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::string line;
  Packing pk;
  int lineno = 1;
  if (!std::getline(in, line) || line.rfind("# box", 0) != 0)
    throw InputError(path + ":1: the first line must be '# box Lx=<m> Ly=<m>'");
  if (std::sscanf(line.c_str(), "# box Lx=%lf Ly=%lf", &pk.box.lx, &pk.box.ly) != 2 || !(pk.box.lx > 0) ||
      !(pk.box.ly > 0) || !std::isfinite(pk.box.lx) || !std::isfinite(pk.box.ly))
    throw InputError(path + ":1: cannot read finite positive Lx=<m> Ly=<m> from '" + line + "'");
  ++lineno;
  if (!std::getline(in, line)) throw InputError(path + ":2: missing header x,y,radius[,is_wall]");
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  bool has_wall;
  if (line == "x,y,radius")
    has_wall = false;
  else if (line == "x,y,radius,is_wall")
    has_wall = true;
  else
    throw InputError(path + ":2: header must be 'x,y,radius' or 'x,y,radius,is_wall', got '" + line + "'");
  bool any_wall = false;
  std::vector<int> line_of;  // the line of each grain, for the messages
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    double x, y, r;
    int w = 0;
    char extra;
    const int got = has_wall ? std::sscanf(line.c_str(), "%lf,%lf,%lf,%d %c", &x, &y, &r, &w, &extra)
                             : std::sscanf(line.c_str(), "%lf,%lf,%lf %c", &x, &y, &r, &extra);
    if (got != (has_wall ? 4 : 3))
      throw InputError(path + ":" + std::to_string(lineno) + ": expected " +
                       (has_wall ? "x,y,radius,is_wall" : "x,y,radius") + ", got '" + line + "'");
    if (!(r > 0) || !std::isfinite(r) || !std::isfinite(x) || !std::isfinite(y))
      throw InputError(path + ":" + std::to_string(lineno) + ": radius must be finite and > 0, coordinates finite");
    if (x < 0 || x >= pk.box.lx || y < 0 || y >= pk.box.ly) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ": grain at (%.6g, %.6g) m is outside the box [0, %.6g) x [0, %.6g) m", x, y,
                    pk.box.lx, pk.box.ly);
      throw InputError(path + ":" + std::to_string(lineno) + buf);
    }
    if (w != 0 && w != 1) throw InputError(path + ":" + std::to_string(lineno) + ": is_wall must be 0 or 1");
    any_wall |= w == 1;
    pk.grains.add(x, y, r, density, w == 1);
    line_of.push_back(lineno);
  }
  if (pk.grains.size() == 0) throw InputError(path + ": no grains");
  pk.box.periodic_y = !any_wall;
  check_imported_grains(pk, [&](std::size_t a) { return path + ":" + std::to_string(line_of[a]); });
  return pk;
}

void check_imported_grains(const Packing& pk, const std::function<std::string(std::size_t)>& at) {
  // Radii: a cut or mistyped line gives a radius far from the others (9 m among 0.1 mm), and a
  // grain must fit the periodic box (the minimum image needs L > 2 x the contact range).
  std::vector<double> sorted = pk.grains.radius;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double lmin = std::min(pk.box.lx, pk.box.ly);
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    const double r = pk.grains.radius[a];
    char buf[240];
    if (r > 10.0 * median || r < 0.1 * median) {
      std::snprintf(buf, sizeof buf, ": radius %.4g m is %.3g x the median radius %.4g m (allowed 0.1 to 10 x)", r,
                    r / median, median);
      throw InputError(at(a) + buf);
    }
    if (4.0 * r >= lmin) {
      std::snprintf(buf, sizeof buf, ": radius %.4g m does not fit the box %.4g m x %.4g m (4 R must be < min(Lx, Ly))",
                    r, pk.box.lx, pk.box.ly);
      throw InputError(at(a) + buf);
    }
  }
  check_overlaps(pk, at);
}

void write_packing_csv(const std::string& path, const Packing& pk) {
  io::TextFile out(path);
  out.printf("# box Lx=%.17g Ly=%.17g (granwave %s; metres)\nx,y,radius,is_wall\n", pk.box.lx, pk.box.ly,
             GRANWAVE_VERSION);
  const Grains& g = pk.grains;
  for (std::size_t a = 0; a < g.size(); ++a)
    out.printf("%.17g,%.17g,%.17g,%d\n", g.x[a], g.y[a], g.radius[a], g.is_wall[a] ? 1 : 0);
  out.commit();
}

void check_packing_material(Packing& pk, const Material& m, const std::string& path, bool allow) {
  if (!pk.material) return;  // files written before the material was stored, and CSV imports
  const Material& f = *pk.material;
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); };
  if (same(f.shear_modulus, m.shear_modulus) && same(f.poisson_ratio, m.poisson_ratio) && same(f.density, m.density))
    return;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                ": prepared with G = %.6g Pa, nu = %.6g, rho = %.6g kg/m^3; the scene's material is G = %.6g Pa, "
                "nu = %.6g, rho = %.6g kg/m^3",
                f.shear_modulus, f.poisson_ratio, f.density, m.shear_modulus, m.poisson_ratio, m.density);
  if (!allow)
    throw InputError(path + buf +
                     " (keys material.*): the contact forces and <f> would not be those of the prepared packing; use "
                     "the scene it was prepared with, or pass --allow-material-change");
  // Asked for: the grains keep their geometry, their masses follow the scene's density.
  const double s = m.density / f.density;
  for (std::size_t a = 0; a < pk.grains.size(); ++a) {
    pk.grains.mass[a] *= s;
    pk.grains.inertia[a] *= s;
  }
  pk.material = m;
}

Packing read_packing(const std::string& path, double density) {
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".csv") return read_packing_csv(path, density);
  if (ext == ".h5" || ext == ".hdf5") return read_packing_h5(path);
  throw InputError(path + ": unknown packing format (expected .h5 or .csv)");
}

}  // namespace granwave

#include "io/lammps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "granwave_version.h"
#include "io/packing_io.h"
#include "io/text_file.h"
#include "sim/engine.h"
#include "sim/stiffness.h"
#include "core/errors.h"

namespace granwave::io {

namespace {

double sphere_density(const Grains& g, std::size_t a) {
  return g.mass[a] / (4.0 / 3.0 * M_PI * g.radius[a] * g.radius[a] * g.radius[a]);  // [kg/m³]
}

/// The z slab of a 2D box: LAMMPS wants z = 0 inside it; its size matters to nothing.
double z_half(const Box& box) { return 0.5 * std::max(box.lx, box.ly); }

void box_bounds(TextFile& f, const ExportSource& s) {
  f.printf("ITEM: BOX BOUNDS pp %s pp\n", s.box.periodic_y ? "pp" : "ff");
  f.printf("0 %.17g\n0 %.17g\n%.17g %.17g\n", s.box.lx, s.box.ly, -z_half(s.box), z_half(s.box));
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

double lammps_radius_split(const Grains& g) {
  if (g.size() == 0) return 0.0;
  const auto [lo, hi] = std::minmax_element(g.radius.begin(), g.radius.end());
  return 0.5 * (*lo + *hi);
}

int lammps_type(const Grains& g, std::size_t a, double r_split) {
  const int large = g.radius[a] > r_split ? 1 : 0;
  return (g.is_wall[a] ? 3 : 1) + large;
}

void write_lammps_data(const std::string& path, const Grains& g, const Box& box, const std::string& title,
                       bool velocities) {
  const double split = lammps_radius_split(g);
  std::string line = title;
  std::replace(line.begin(), line.end(), '\n', ' ');
  TextFile f(path);
  f.printf("%s\n\n", line.c_str());
  f.printf("%zu atoms\n4 atom types\n\n", g.size());
  f.printf("0 %.17g xlo xhi\n0 %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", box.lx, box.ly, -z_half(box), z_half(box));
  f.printf("Atoms # sphere\n\n");
  for (std::size_t a = 0; a < g.size(); ++a)
    f.printf("%zu %d %.17g %.17g %.17g %.17g 0\n", a + 1, lammps_type(g, a, split), 2.0 * g.radius[a],
             sphere_density(g, a), g.x[a], g.y[a]);
  if (velocities) {
    f.printf("\nVelocities\n\n");
    for (std::size_t a = 0; a < g.size(); ++a)
      f.printf("%zu %.17g %.17g 0 0 0 %.17g\n", a + 1, g.vx[a], g.vy[a], g.omega[a]);
  }
  f.commit();
}

void write_lammps_data(const std::string& path, const ExportSource& s) {
  write_lammps_data(path, s.grains, s.box,
                    std::string("LAMMPS data file (atom_style sphere, SI units) from granwave ") + GRANWAVE_VERSION +
                        " export of " + s.path + "; types 1/2 small/large mobile, 3/4 small/large wall grains (frozen)");
}

std::string read_lammps_title(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw InputError(path + ": cannot read its first line");
  return line;
}

namespace {
/// What granwave takes from the header of a LAMMPS data file.
struct DataHeader {
  long natoms = -1;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;  ///< [m]
  bool have_x = false, have_y = false;
};

/// Reads the atom count or a box line `t` (stripped) into `h`; other header lines (atom types,
/// zlo zhi, bonds, ...) say nothing granwave needs. `where` is "path:line" for the errors.
void read_header_line(const std::string& t, const std::string& where, DataHeader& h) {
  std::istringstream ls(t);
  double a = 0, b = 0;
  if (t.find("atoms") != std::string::npos && t.find("types") == std::string::npos) {
    if (!(ls >> h.natoms) || h.natoms <= 0)
      throw InputError(where + ": cannot read a positive atom count from '" + t + "'");
  } else if (t.find("xlo xhi") != std::string::npos) {
    if (!(ls >> a >> b) || !(b > a)) throw InputError(where + ": cannot read xlo < xhi [m] from '" + t + "'");
    h.xlo = a, h.xhi = b, h.have_x = true;
  } else if (t.find("ylo yhi") != std::string::npos) {
    if (!(ls >> a >> b) || !(b > a)) throw InputError(where + ": cannot read ylo < yhi [m] from '" + t + "'");
    h.ylo = a, h.yhi = b, h.have_y = true;
  } else if (t.find("xy xz yz") != std::string::npos) {
    double c = 0;
    if (!(ls >> a >> b >> c) || a != 0 || b != 0 || c != 0)
      throw InputError(where + ": a triclinic box (tilt factors '" + t + "'); granwave's box is rectangular");
  }
}
}  // namespace

Packing read_lammps_data(const std::string& path, const Material& m, bool velocities) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::string line;
  int lineno = 1;
  std::getline(in, line);  // the title line, as LAMMPS skips it
  auto at = [&](int l) { return path + ":" + std::to_string(l); };
  auto strip = [](std::string t) {
    const auto h = t.find('#');
    if (h != std::string::npos) t.erase(h);
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
    const auto b = t.find_first_not_of(" \t");
    return b == std::string::npos ? std::string() : t.substr(b);
  };
  DataHeader head;
  struct Row {
    long id;
    int type;
    double d, rho, x, y;
    int line;
  };
  std::vector<Row> rows;
  struct Motion {
    long id;
    double vx, vy, omega;
    int line;
  };
  std::vector<Motion> motions;
  bool in_atoms = false, in_velocities = false, seen_atoms = false, header = true;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string raw = line;
    const std::string t = strip(line);
    if (t.empty()) continue;
    const bool section = std::isalpha(static_cast<unsigned char>(t[0])) != 0;
    if (section) {
      header = false;
      in_atoms = t == "Atoms";
      in_velocities = velocities && t == "Velocities";
      if (in_atoms) {
        if (seen_atoms) throw InputError(at(lineno) + ": a second Atoms section");
        seen_atoms = true;
        const auto h = raw.find('#');
        if (h != std::string::npos && strip(raw.substr(h + 1)) != "sphere")
          throw InputError(at(lineno) + ": Atoms section of style '" + strip(raw.substr(h + 1)) +
                           "'; granwave reads atom_style sphere (id type diameter density x y z)");
        if (head.natoms < 0) throw InputError(at(lineno) + ": no 'N atoms' line before the Atoms section");
      }
      continue;
    }
    if (header) {
      read_header_line(t, at(lineno), head);
      continue;
    }
    if (in_velocities) {
      Motion v{};
      double vz = 0, wx = 0, wy = 0;
      if (std::sscanf(t.c_str(), "%ld %lf %lf %lf %lf %lf %lf", &v.id, &v.vx, &v.vy, &vz, &wx, &wy, &v.omega) != 7)
        throw InputError(at(lineno) + ": expected 'id vx vy vz wx wy wz' (atom_style sphere velocities), got '" + t + "'");
      v.line = lineno;
      motions.push_back(v);
      continue;
    }
    if (!in_atoms) continue;  // Masses, ...: masses come from the density (and a packing is at rest)
    Row r{};
    r.line = lineno;
    double z = 0;
    char extra[2];
    int ix, iy, iz;
    const int got = std::sscanf(t.c_str(), "%ld %d %lf %lf %lf %lf %lf %d %d %d %1s", &r.id, &r.type, &r.d, &r.rho, &r.x,
                                &r.y, &z, &ix, &iy, &iz, extra);
    if (got != 7 && got != 10)
      throw InputError(at(lineno) + ": expected 'id type diameter density x y z' (atom_style sphere), got '" + t + "'");
    if (r.type < 1 || r.type > 4)
      throw InputError(at(lineno) + ": atom type " + std::to_string(r.type) +
                       " is none of 1, 2 (small, large mobile), 3, 4 (small, large wall grains)");
    if (!(r.d > 0) || !std::isfinite(r.d) || !(r.rho > 0) || !std::isfinite(r.rho))
      throw InputError(at(lineno) + ": diameter [m] and density [kg/m^3] must be finite and > 0");
    if (z != 0) throw InputError(at(lineno) + ": z = " + std::to_string(z) + " m; a 2D packing has z = 0");
    rows.push_back(r);
  }
  if (!seen_atoms) throw InputError(path + ": no Atoms section");
  if (!head.have_x || !head.have_y) throw InputError(path + ": no 'xlo xhi' or 'ylo yhi' line");
  if (static_cast<long>(rows.size()) != head.natoms)
    throw InputError(path + ": the header says " + std::to_string(head.natoms) + " atoms, the Atoms section holds " +
                     std::to_string(rows.size()));
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (rows[k].id == rows[k - 1].id)
      throw InputError(at(rows[k].line) + ": atom id " + std::to_string(rows[k].id) + " also on line " +
                       std::to_string(rows[k - 1].line));
  Packing pk;
  const double xlo = head.xlo, xhi = head.xhi, ylo = head.ylo, yhi = head.yhi;
  pk.box.lx = xhi - xlo;
  pk.box.ly = yhi - ylo;
  bool any_wall = false;
  std::vector<int> line_of;
  for (const Row& r : rows) {
    // One material: a second density would be a second material the scene cannot describe.
    if (r.rho != rows.front().rho) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ": density %.17g kg/m^3 differs from %.17g kg/m^3 on line %d; granwave grains are "
                    "of one material", r.rho, rows.front().rho, rows.front().line);
      throw InputError(at(r.line) + buf);
    }
    const double x = r.x - xlo, y = r.y - ylo;  // exact when xlo = ylo = 0, as granwave writes them
    if (!(x >= 0 && x < pk.box.lx && y >= 0 && y < pk.box.ly)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ": atom %ld at (%.6g, %.6g) m is outside the box [%.6g, %.6g) x [%.6g, %.6g) m", r.id,
                    r.x, r.y, xlo, xhi, ylo, yhi);
      throw InputError(at(r.line) + buf);
    }
    const bool wall = r.type >= 3;
    any_wall |= wall;
    pk.grains.add(x, y, 0.5 * r.d, r.rho, wall);
    line_of.push_back(r.line);
  }
  pk.box.periodic_y = !any_wall;
  if (velocities) {
    if (motions.size() != rows.size())
      throw InputError(path + ": the Velocities section lists " + std::to_string(motions.size()) + " atoms, the Atoms section " +
                       std::to_string(rows.size()));
    std::sort(motions.begin(), motions.end(), [](const Motion& a, const Motion& b) { return a.id < b.id; });
    for (std::size_t k = 0; k < motions.size(); ++k) {
      if (motions[k].id != rows[k].id)
        throw InputError(at(motions[k].line) + ": velocity of atom id " + std::to_string(motions[k].id) +
                         ", which the Atoms section does not list once");
      pk.grains.vx[k] = motions[k].vx;
      pk.grains.vy[k] = motions[k].vy;
      pk.grains.omega[k] = motions[k].omega;
    }
  }
  Material mat = m;
  mat.density = rows.front().rho;
  pk.material = mat;
  check_imported_grains(pk, [&](std::size_t a) { return at(line_of[a]); });
  return pk;
}

std::size_t LammpsDump::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  throw InputError(path + ": the dump has no column " + name);
}

namespace {
/// The number on the line after `item`; InputError naming the dump otherwise.
double number_after(std::istream& in, const std::string& path, const char* item) {
  std::string line;
  char* end = nullptr;
  const double v = std::getline(in, line) ? std::strtod(line.c_str(), &end) : 0.0;
  if (end == nullptr || end == line.c_str() || line.find_first_not_of(" \t\r", end - line.c_str()) != std::string::npos)
    throw InputError(path + ": " + item + " is not followed by a number: '" + line + "'");
  return v;
}
}  // namespace

LammpsDump read_lammps_dump(const std::string& path, long frame) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  LammpsDump d;
  std::string line;
  std::size_t frames = 0;
  double time = std::nan("");  // ITEM: TIME comes before the TIMESTEP of its frame
  bool rows_follow = false;    // after ITEM: ATOMS / ENTRIES of the frame kept, until the next ITEM
  bool keep = false;           // the frame being read is the one asked for (or, for the last, the newest)
  while (std::getline(in, line)) {
    if (line.rfind("ITEM:", 0) == 0) {
      rows_follow = false;
      if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
        keep = frame < 0 || static_cast<long>(frames) == frame;
        ++frames;
        const double step = number_after(in, path, "ITEM: TIMESTEP");
        if (keep) {
          d = LammpsDump{};
          d.timestep = static_cast<long>(step);
          d.time = time;
        }
        time = std::nan("");
      } else if (line.rfind("ITEM: TIME", 0) == 0) {
        time = number_after(in, path, "ITEM: TIME");
      } else if (keep && (line.rfind("ITEM: ATOMS", 0) == 0 || line.rfind("ITEM: ENTRIES", 0) == 0)) {
        std::istringstream hs(line.substr(line.find(' ', 6) + 1));
        for (std::string c; hs >> c;) d.columns.push_back(c);
        rows_follow = true;
      }
      continue;  // NUMBER OF ATOMS, BOX BOUNDS: their values are not rows
    }
    if (!rows_follow) continue;
    std::istringstream ls(line);
    std::vector<double> row;
    for (double v; ls >> v;) row.push_back(v);
    if (row.size() != d.columns.size())
      throw InputError(path + ": a row of " + std::to_string(row.size()) + " numbers under " +
                       std::to_string(d.columns.size()) + " columns: '" + line + "'");
    d.rows.push_back(std::move(row));
  }
  if (frames == 0) throw InputError(path + ": no snapshot (ITEM: TIMESTEP)");
  if (frame >= static_cast<long>(frames))
    throw InputError(path + ": snapshot " + std::to_string(frame) + " asked for, the dump holds " + std::to_string(frames));
  d.frames = frames;
  d.path = path;
  return d;
}

namespace {

/// The head of frame k: its time [s] as `dump_modify time yes` writes it (before the step, OVITO's
/// Time attribute), the run's step, the count of `rows` ("ATOMS" or "ENTRIES") and the box.
void frame_head(TextFile& f, const ExportSource& s, const GrainFrames& fr, std::size_t k, const char* rows,
                std::size_t n) {
  f.printf("ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%lld\nITEM: NUMBER OF %s\n%zu\n", fr.time[k],
           static_cast<long long>(fr.step[k]), rows, n);
  box_bounds(f, s);
}

}  // namespace

void write_lammps_dump(const std::string& path, const ExportSource& s, const FrameProgress& progress) {
  const Grains& g = s.grains;
  const double split = lammps_radius_split(g);
  TextFile f(path);
  const GrainFrames* fr = grain_frames(s);
  if (!fr) {
    f.printf("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%zu\n", g.size());
    box_bounds(f, s);
    f.printf("ITEM: ATOMS id type x y z radius mass%s\n", s.run ? " ux uy" : "");
    for (std::size_t a = 0; a < g.size(); ++a) {
      f.printf("%zu %d %.17g %.17g 0 %.17g %.17g", a + 1, lammps_type(g, a, split), g.x[a], g.y[a], g.radius[a], g.mass[a]);
      if (s.run) f.printf(" %.17g %.17g", s.run->ux[a], s.run->uy[a]);
      f.printf("\n");
    }
    f.commit();
    return;
  }
  for (std::size_t k = 0; k < fr->size(); ++k) {
    const GrainState st = fr->read(k);
    frame_head(f, s, *fr, k, "ATOMS", g.size());
    f.printf("ITEM: ATOMS id type x y z radius mass ux uy vx vy vz dfx dfy\n");
    for (std::size_t a = 0; a < g.size(); ++a)
      f.printf("%zu %d %.17g %.17g 0 %.17g %.17g %.17g %.17g %.17g %.17g 0 %.17g %.17g\n", a + 1,
               lammps_type(g, a, split), st.position[2 * a], st.position[2 * a + 1], g.radius[a], g.mass[a],
               st.displacement[2 * a], st.displacement[2 * a + 1], st.velocity[2 * a], st.velocity[2 * a + 1],
               st.force_change[2 * a], st.force_change[2 * a + 1]);
    if (progress) progress(k + 1, fr->size());
  }
  f.commit();
}

void write_lammps_local(const std::string& path, const ExportSource& s, const FrameProgress& progress) {
  TextFile f(path);
  const GrainFrames* fr = grain_frames(s);
  // run.h5 holds the contact forces of the reference and their final change only: every frame
  // lists the reference contacts, so that the bonds follow the grains, with those values.
  const std::size_t frames = fr ? fr->size() : 1;
  for (std::size_t k = 0; k < frames; ++k) {
    if (fr) {
      frame_head(f, s, *fr, k, "ENTRIES", s.ci.size());
    } else {
      f.printf("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n%zu\n", s.ci.size());
      box_bounds(f, s);
    }
    f.printf("ITEM: ENTRIES index atom1 atom2 fn%s\n", !s.run ? "" : fr ? " dfn_final dft_final" : " dfn dft");
    for (std::size_t c = 0; c < s.ci.size(); ++c) {
      f.printf("%zu %d %d %.17g", c + 1, s.ci[c] + 1, s.cj[c] + 1, s.fn[c]);
      if (s.run) f.printf(" %.17g %.17g", s.run->dfn[c], s.run->dft[c]);
      f.printf("\n");
    }
    if (progress && fr) progress(k + 1, frames);
  }
  f.commit();
}

std::string lammps_setup(const LammpsSetup& s) {
  const Material& m = s.material;
  const double cn = 4.0 * m.shear_modulus / (1.0 - m.poisson_ratio);  // C_n [Pa]
  const double ct = 4.0 * m.shear_modulus / (2.0 - m.poisson_ratio);  // C_t [Pa]
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "units           si\ndimension       2\nboundary        p %s p\natom_style      sphere\n"
                "atom_modify     map array\ncomm_modify     vel yes\nnewton          on\n"
                "read_data       %s\n"
                "group           mobile type 1 2\ngroup           wall type 3 4\n"
                "neighbor        %.17g bin      # granwave's skin [m]\n"
                "neigh_modify    delay 0 every 1 check yes exclude group wall wall\n"
                "# k_n = C_n/3 = 4G/(3(1-nu)) [Pa], k_t = C_t = 4G/(2-nu) [Pa], no damping, xmu = mu_f\n"
                "pair_style      gran/hertz/history %.17g %.17g 0.0 0.0 %s 0\npair_coeff      * *\n"
                "timestep        %.17g    # [s]\n"
                "fix             integrate mobile nve/sphere\nfix             plane all enforce2d\n",
                s.periodic_y ? "p" : "f", s.data.c_str(), s.skin, cn / 3.0, ct, s.mu.c_str(), s.timestep);
  return buf;
}

void write_lammps_input(const std::string& path, const std::string& data_file, const ExportSource& s) {
  const Material& m = s.material;
  const Grains& g = s.grains;
  double r_min = g.size() ? *std::min_element(g.radius.begin(), g.radius.end()) : 0.0;
  // The timestep: the run's, or the one granwave's engine derives for this packing.
  double dt = 0.0;
  if (s.run) {
    dt = s.run->timestep;
  } else {
    Material m0 = m;
    m0.friction = 0.0;
    const HertzMindlin law(m0);
    dt = safe_timestep(contact_network(g, s.box, law, default_skin(g)), g, law, false, EngineOptions{}.dt_safety);
  }
  const std::string prefix = stem(path).rfind("in.", 0) == 0 ? stem(path).substr(3) : stem(path);
  TextFile f(path);
  f.printf("# LAMMPS input from granwave %s export of %s (SI units).\n", GRANWAVE_VERSION, s.path.c_str());
  f.printf("#   lmp -in %s                 (1 MPI rank; -var out NAME renames the dumps)\n",
           std::filesystem::path(path).filename().c_str());
  f.printf(
      "# Contact law (granwave's Hertz-Mindlin with the half overlap w = delta/2, DESIGN §3, bench/README.md\n"
      "# \"The mapping\"): f_n = (2/3) C_n sqrt(R) w^3/2 = (C_n/3) sqrt(R_eff) delta^3/2, so for\n"
      "# pair_style gran/hertz/history  k_n = C_n/3 = 4G/(3(1-nu)),  k_t = C_t = 4G/(2-nu), no contact damping.\n"
      "# LAMMPS keeps the total tangential slip times the current stiffness, granwave sums increments: with\n"
      "# friction the two agree only while the history starts from zero.\n");
  f.printf("# Material: G = %.17g Pa, nu = %.17g, density %.17g kg/m^3 (per grain in the data file).\n", m.shear_modulus,
           m.poisson_ratio, m.density);
  f.printf("variable        data index %s\nvariable        out index %s\n", data_file.c_str(), prefix.c_str());
  const double mu = s.run ? s.run->spec.friction : 0.0;
  f.printf("variable        mu index %.17g        # Coulomb coefficient [1]%s\n", mu,
           s.run ? " (run.friction)" : " (the packing was prepared frictionless)");
  f.printf("# timestep: %s; skin 0.3 R_min as granwave's\n",
           s.run ? "the run's (run.timestep / run.dt_safety)" : "granwave's derived dt (dt_safety 0.1)");
  f.write(lammps_setup({"${data}", m, "${mu}", s.box.periodic_y, 0.3 * r_min, dt}));
  f.printf("compute         du all displace/atom\n");
  f.printf(
      "# The reference state: per-grain forces and torques, and per contact the distance, the normal force and\n"
      "# the tangential force on atom1 (compare with granwave's /contacts or /reference/fn).\n"
      "compute         pl all pair/local dist force p1 p2 cutoff radius\n"
      "compute         pi all property/local patom1 patom2 cutoff radius\n"
      "dump            fa all custom 1 ${out}.forces.dump id type radius mass x y fx fy tqz\n"
      "dump_modify     fa sort id format float %%.17g\n"
      "dump            fl all local 1 ${out}.pairs.dump c_pi[1] c_pi[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]\n"
      "dump_modify     fl format float %%.17g\n"
      "thermo_style    custom step ke pe\nthermo_modify   norm no\n"
      "run             0\nundump          fa\nundump          fl\n");
  if (s.run) {
    const RunState& r = *s.run;
    const double gam = r.spec.damping, gam_r = r.spec.damping_rot;  // [1/s]
    f.printf("\n# The run: the point force on grain %d (LAMMPS id %d), damping -gamma m v and -gamma_r I omega.\n",
             r.force_grain, r.force_grain + 1);
    f.printf("variable        nsteps index %ld   # the steps granwave took (its last event; with run.method = "
             "\"static\" or \"hybrid\" the final state is granwave's linear solve, not these steps)\n",
             r.steps);
    f.printf("group           pert id %d\n", r.force_grain + 1);
    f.printf("fix             point pert addforce %.17g %.17g 0.0   # [N]\n", r.force_x, r.force_y);
    // fix langevin at T = 0 with omega: torque -(10/3) I omega / t_period (so t_period = 10/(3 gamma_r)) and a
    // drag -m v / t_period = -(3 gamma_r/10) m v; the rest of -gamma m v per grain by an atom-style addforce.
    f.printf("variable        gam equal %.17g    # run.damping [1/s]\nvariable        gamr equal %.17g   # run.damping_rot [1/s]\n",
             gam, gam_r);
    if (gam_r > 0) {
      f.printf("fix             rotdamp mobile langevin 0.0 0.0 $(10.0/3.0/v_gamr) 12345 omega yes\n");
      f.printf("variable        gt equal v_gam-0.3*v_gamr\n");
    } else {
      f.printf("variable        gt equal v_gam\n");
    }
    f.printf("variable        dampx atom -v_gt*mass*vx\nvariable        dampy atom -v_gt*mass*vy\n");
    f.printf("fix             transdamp mobile addforce v_dampx v_dampy 0.0\n");
    if (r.spec.normal_dashpot != 0.0)
      f.printf("# NOTE: run.normal_dashpot = %.17g (fraction of critical) has no counterpart here.\n", r.spec.normal_dashpot);
    f.printf(
        "# granwave integrates the damping exactly over each half step, LAMMPS as a force: they differ by\n"
        "# O(gamma dt) per step; the final displacement compares with granwave's /static/ux, uy.\n");
    // The largest displacement in the thermo output, which also keeps compute du current for write_dump.
    f.printf("compute         umax mobile reduce max c_du[4]\nthermo_style    custom step time ke c_umax\n");
    f.printf("thermo          1000\nrun             ${nsteps}\n");
    f.printf("write_dump      all custom ${out}.final.dump id type x y c_du[1] c_du[2] fx fy modify sort id format "
             "float %%.17g\n");
  }
  f.commit();
}

}  // namespace granwave::io

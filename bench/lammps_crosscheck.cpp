/// Cross-check of granwave's Hertz–Mindlin forces and throughput against LAMMPS
/// (pair_style gran/hertz/history, LAMMPS 20220106). run_lammps_crosscheck.sh drives the modes:
///
///   export  --packing FILE --out DIR   writes DIR/<case>.data (LAMMPS data files, atom_style
///                                      sphere, 2D) and DIR/in.<case>.lmp for the cases below
///   compare --dir DIR                  our forces on DIR/<case>.data against LAMMPS's dumps
///   time    --dir DIR --steps N        times N steps of Engine::step on DIR/run.data (--mu overrides
///                                      μ_f, --sort 1 reorders grains spatially first, as LAMMPS does)
///
/// Both codes read the same data file (io/lammps.h): positions, diameters, densities, velocities.
///
/// Cases:
///   static  the packing as prepared, at rest: net and per-contact normal forces (LAMMPS run 0)
///   jitter  mobile grains displaced at random by jitter·⟨w⟩: net forces are O(⟨f⟩), not residuals
///   step1   at rest positions, prescribed random v and ω; one step (LAMMPS run 1): both start
///           the tangential history from zero, so the first Mindlin increment is compared
///   step2   the same, two steps: where the history conventions part (see compare_step2)
///   run     random v (kinetic energy = ke_ratio × elastic energy), friction on, N steps of NVE
///
/// Constants. Ours (sim/contact_law.h): w = δ/2, R = 2R_eff, R_eff = R₁R₂/(R₁+R₂):
///   f_n = (2/3) C_n √R w^{3/2} = (2/3) C_n √2 √R_eff δ^{3/2} / 2^{3/2} = (C_n/3) √R_eff δ^{3/2}
///   Δf_t = C_t √(R w) Δs = C_t √(R_eff δ) Δs
/// LAMMPS gran/hertz/history (pair_gran_hertz_history.cpp, γ = 0, SI so nktv2p = 1):
///   F_n = k_n δ √(R_eff δ),  F_t = −k_t √(R_eff δ) s_t (s_t the accumulated tangential slip)
/// Hence k_n = C_n/3 = 4G/(3(1−ν)) and k_t = C_t = 4G/(2−ν); Coulomb xmu = μ_f, both cap |F_t|.
/// LAMMPS's history is the total slip times the current stiffness, ours the sum of increments
/// times the stiffness at the time: they agree only from zero history (case step1).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/lammps.h"
#include "io/packing_io.h"
#include "io/text_file.h"
#include "sim/engine.h"

using namespace granwave;

namespace {

// ---------------------------------------------------------------------------------------------
// The shared state: a LAMMPS data file (io/lammps.h) whose title line holds what it does not.

/// One case as both codes see it.
struct CaseState {
  Grains grains;
  Box box;
  Material material;   // G, ν, μ_f; the density [kg/m³] (one for every grain, as in the data file)
  double dt = 0.0;     // [s]
  double skin = 0.0;   // [m]
};

void write_data(const std::string& path, const CaseState& s, const std::string& name) {
  char title[400];
  std::snprintf(title, sizeof title,
                "granwave-crosscheck case=%s dt=%.17g skin=%.17g mu=%.17g G=%.17g nu=%.17g (SI units; types 1/2 "
                "small/large mobile, 3/4 small/large wall)",
                name.c_str(), s.dt, s.skin, s.material.friction, s.material.shear_modulus, s.material.poisson_ratio);
  io::write_lammps_data(path, s.grains, s.box, title, true);
}

double header_value(const std::string& header, const std::string& key, const std::string& path) {
  const auto p = header.find(" " + key + "=");
  if (p == std::string::npos) throw std::runtime_error(path + ": header lacks " + key);
  return std::stod(header.substr(p + key.size() + 2));
}

/// Reads a data file written by write_data (io::read_lammps_data with its velocities).
CaseState read_data(const std::string& path) {
  const std::string header = io::read_lammps_title(path);
  if (header.rfind("granwave-crosscheck", 0) != 0) throw std::runtime_error(path + ": not a crosscheck data file");
  Material m;
  m.friction = header_value(header, "mu", path);
  m.shear_modulus = header_value(header, "G", path);
  m.poisson_ratio = header_value(header, "nu", path);
  Packing pk = io::read_lammps_data(path, m, true);
  CaseState s;
  s.grains = std::move(pk.grains);
  s.box = pk.box;
  s.material = *pk.material;  // read_lammps_data always sets it (G, ν from m, ρ from the file)
  s.dt = header_value(header, "dt", path);
  s.skin = header_value(header, "skin", path);
  return s;
}

/// The engine as the run uses it: friction on (μ from the file), no damping, dt from the file.
/// It is built on grains at rest and the velocities are restored afterwards, because the
/// constructor's force evaluation already adds a tangential increment v_t·dt (LAMMPS's setup
/// does not), so both codes enter the first step with zero tangential history.
struct RunEngine {
  explicit RunEngine(CaseState& s) : g(s.grains) {
    const std::vector<double> vx = g.vx, vy = g.vy, om = g.omega;
    std::fill(g.vx.begin(), g.vx.end(), 0.0);
    std::fill(g.vy.begin(), g.vy.end(), 0.0);
    std::fill(g.omega.begin(), g.omega.end(), 0.0);
    EngineOptions opt;
    opt.dt = s.dt;
    opt.skin = s.skin;
    opt.friction = s.material.friction > 0.0;
    engine = std::make_unique<Engine>(g, s.box, s.material, opt);
    g.vx = vx;
    g.vy = vy;
    g.omega = om;
  }
  Grains& g;
  std::unique_ptr<Engine> engine;
};

// ---------------------------------------------------------------------------------------------
// Statistics.

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}
double vmax(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }

struct ContactTotals {
  double mean_fn = 0.0;  // ⟨f_n⟩ [N]
  double mean_w = 0.0;   // ⟨w⟩ [m]
  double mean_kt = 0.0;  // ⟨C_t √(R w)⟩ [N/m]
  long count = 0;
};

ContactTotals contact_totals(const Engine& e) {
  ContactTotals c;
  const auto& pf = e.pair_forces();
  const auto& nl = e.neighbors();
  const Grains& g = e.grains();
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    const double ra = g.radius[nl.i[p]], rb = g.radius[nl.j[p]];
    const double w = 0.5 * (ra + rb - pf.r[p]);
    c.mean_fn += pf.fn[p];
    c.mean_w += w;
    c.mean_kt += e.law().tangential_stiffness(w, 2.0 * ra * rb / (ra + rb));
    ++c.count;
  }
  if (c.count) {
    c.mean_fn /= c.count;
    c.mean_w /= c.count;
    c.mean_kt /= c.count;
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// export

struct ExportOptions {
  std::string packing, out;
  double density = 2500.0;      // [kg/m³], CSV packings only (h5 stores masses)
  double mu = 0.3;              // [-]
  double jitter = 0.2;          // displacement σ / ⟨w⟩ [-]
  double slip = 0.05;           // σ_v such that C_t√(Rw)·σ_v·dt ≈ slip·⟨f_n⟩ [-]
  double ke_ratio = 1e-2;       // kinetic / elastic energy of the run case [-]
  double shear_modulus = Material{}.shear_modulus;  // [Pa]
  double poisson = Material{}.poisson_ratio;        // [-]
  std::uint64_t seed = 12345;
};

std::string fmt17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

void write_input(const std::string& dir, const std::string& name, const CaseState& s, const std::string& body,
                 bool mu_variable = false) {
  io::TextFile f(dir + "/in." + name + ".lmp");
  f.printf("# granwave_lammps_crosscheck, case %s (generated)\n", name.c_str());
  if (mu_variable) f.printf("variable mu index %s\n", fmt17(s.material.friction).c_str());
  f.write(io::lammps_setup({name + ".data", s.material, mu_variable ? "${mu}" : fmt17(s.material.friction),
                            s.box.periodic_y, s.skin, s.dt}));
  f.write(body);
  f.commit();
}

std::string force_dumps(const std::string& name) {
  return "compute pl all pair/local dist force p1 p2 cutoff radius\n"
         "compute pi all property/local patom1 patom2 cutoff radius\n"
         "dump fa all custom 1 " + name + ".forces.dump id type mass x y fx fy tqz\n"
         "dump_modify fa sort id format float %.17g\n"
         "dump fl all local 1 " + name + ".pairs.dump c_pi[1] c_pi[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]\n"
         "dump_modify fl format float %.17g\n"
         "thermo_style custom step ke\n";
}

int run_export(const ExportOptions& o) {
  Packing pk = read_packing(o.packing, o.density);
  CaseState base;
  base.grains = pk.grains;
  base.box = pk.box;
  base.material.shear_modulus = o.shear_modulus;
  base.material.poisson_ratio = o.poisson;
  base.material.friction = o.mu;
  Grains& g = base.grains;
  const std::size_t n = g.size();
  for (auto* v : {&g.vx, &g.vy, &g.omega}) std::fill(v->begin(), v->end(), 0.0);

  // Engine's own dt (derived from the stiffest contact, at rest, frictionless as prepared).
  Grains gr = g;
  Material m0 = base.material;
  m0.friction = 0.0;
  EngineOptions opt;
  opt.friction = false;
  Engine e0(gr, base.box, m0, opt);
  base.dt = e0.timestep();
  base.skin = e0.options().skin;
  const ContactTotals ct = contact_totals(e0);
  const double elastic = e0.potential_energy();

  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::string& dir = o.out;

  write_data(dir + "/static.data", base, "static");
  write_input(dir, "static", base, force_dumps("static") + "run 0\n");

  CaseState jit = base;
  for (std::size_t a = 0; a < n; ++a) {
    if (jit.grains.is_wall[a]) continue;
    jit.grains.x[a] = jit.box.wrap_x(jit.grains.x[a] + o.jitter * ct.mean_w * normal(rng));
    jit.grains.y[a] = jit.box.wrap_y(jit.grains.y[a] + o.jitter * ct.mean_w * normal(rng));
  }
  write_data(dir + "/jitter.data", jit, "jitter");
  write_input(dir, "jitter", jit, force_dumps("jitter") + "run 0\n");

  CaseState st = base;
  const double sv = o.slip * ct.mean_fn / (ct.mean_kt * base.dt);  // [m/s]
  double rmean = 0.0;
  for (double r : g.radius) rmean += r / n;
  for (std::size_t a = 0; a < n; ++a) {
    if (st.grains.is_wall[a]) continue;
    st.grains.vx[a] = sv * normal(rng);
    st.grains.vy[a] = sv * normal(rng);
    st.grains.omega[a] = sv / rmean * normal(rng);
  }
  write_data(dir + "/step1.data", st, "step1");
  write_input(dir, "step1", st, force_dumps("step1") + "run 1\n");
  write_data(dir + "/step2.data", st, "step2");
  write_input(dir, "step2", st, force_dumps("step2") + "run 2\n");

  CaseState run = base;
  double ke = 0.0;
  for (std::size_t a = 0; a < n; ++a) {
    if (run.grains.is_wall[a]) continue;
    run.grains.vx[a] = normal(rng);
    run.grains.vy[a] = normal(rng);
    ke += 0.5 * g.mass[a] * (run.grains.vx[a] * run.grains.vx[a] + run.grains.vy[a] * run.grains.vy[a]);
  }
  const double scale = ke > 0 ? std::sqrt(o.ke_ratio * elastic / ke) : 0.0;
  for (std::size_t a = 0; a < n; ++a) {
    run.grains.vx[a] *= scale;
    run.grains.vy[a] *= scale;
  }
  write_data(dir + "/run.data", run, "run");
  // The run case reads xmu from ${mu} (default the exported μ_f) so a frictionless twin can run
  // from the same file: `lmp -var mu 0`.
  write_input(dir, "run", run,
              "thermo_style custom step ke\nthermo ${steps}\nrun ${steps}\n"
              "write_dump all custom run.final.${tag}.dump id x y vx vy fx fy tqz modify sort id format float %.17g\n",
              true);

  int walls = 0;
  for (auto w : g.is_wall) walls += w;
  std::printf("exported %zu grains (%d wall), box %.6g x %.6g m, %s in y, to %s\n", n, walls, base.box.lx,
              base.box.ly, base.box.periodic_y ? "periodic" : "walls", dir.c_str());
  std::printf("  dt = %.6g s (Engine, dt_safety 0.1), skin = %.6g m, contacts %ld, <f_n> = %.6g N, <w> = %.6g m\n",
              base.dt, base.skin, ct.count, ct.mean_fn, ct.mean_w);
  std::printf("  k_n = C_n/3 = %.17g Pa, k_t = C_t = %.17g Pa, mu = %g\n",
              4.0 * o.shear_modulus / (1.0 - o.poisson) / 3.0, 4.0 * o.shear_modulus / (2.0 - o.poisson), o.mu);
  std::printf("  step1: sigma_v = %.4g m/s; run: v_rms = %.4g m/s (KE = %g x elastic energy %.4g J)\n", sv,
              scale, o.ke_ratio, elastic);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// compare

using PairKey = std::pair<int, int>;  // zero-based grain indices, first < second

struct PairRow {
  double fn = 0.0;        // normal force magnitude [N]
  double tx = 0.0, ty = 0.0;  // tangential force on the lower-index grain [N]
};

void compare_case(const std::string& dir, const std::string& name, bool tangential) {
  CaseState s = read_data(dir + "/" + name + ".data");
  const std::size_t n = s.grains.size();
  RunEngine re(s);
  Engine& e = *re.engine;
  if (tangential) e.step();
  const Grains& g = e.grains();
  const ContactTotals ct = contact_totals(e);

  const io::LammpsDump ta = io::read_lammps_dump(dir + "/" + name + ".forces.dump");
  const io::LammpsDump tl = io::read_lammps_dump(dir + "/" + name + ".pairs.dump");
  if (ta.rows.size() != n) throw std::runtime_error(name + ": LAMMPS dumped " + std::to_string(ta.rows.size()) + " atoms");
  const int cid = ta.column("id"), cm = ta.column("mass"), cx = ta.column("x"), cy = ta.column("y"),
            cfx = ta.column("fx"), cfy = ta.column("fy"), ctq = ta.column("tqz");

  // Our per-pair forces, keyed by grain pair, and the per-grain sum of contact force magnitudes.
  std::map<PairKey, PairRow> ours, theirs;
  std::vector<double> scale(n, 0.0);  // Σ |f_c| over the grain's contacts [N]
  const auto& nl = e.neighbors();
  const auto& pf = e.pair_forces();
  long at_cap_ours = 0;
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    const int a = nl.i[p], b = nl.j[p];
    PairRow r;
    r.fn = pf.fn[p];
    // Force on b along t = ẑ × n is ft; on a it is −ft t.
    r.tx = -pf.ft[p] * (-pf.ny[p]);
    r.ty = -pf.ft[p] * pf.nx[p];
    ours[{a, b}] = r;
    const double mag = std::hypot(pf.fn[p], pf.ft[p]);
    scale[a] += mag;
    scale[b] += mag;
    if (tangential && std::fabs(pf.ft[p]) >= s.material.friction * pf.fn[p] * (1 - 1e-12)) ++at_cap_ours;
  }
  const int l1 = tl.column("c_pi[1]"), l2 = tl.column("c_pi[2]"), lf = tl.column("c_pl[2]"),
            lp1 = tl.column("c_pl[3]"), lp2 = tl.column("c_pl[4]");
  long duplicates = 0, at_cap_lmp = 0;
  for (const auto& row : tl.rows) {
    const double fn = row[lf];
    if (fn <= 0.0) continue;
    int a = static_cast<int>(row[l1]) - 1, b = static_cast<int>(row[l2]) - 1;
    double tx = row[lp1], ty = row[lp2];  // force on LAMMPS's atom i = patom1
    if (a > b) {
      std::swap(a, b);
      tx = -tx;
      ty = -ty;
    }
    if (theirs.count({a, b})) ++duplicates;
    theirs[{a, b}] = PairRow{fn, tx, ty};
    if (tangential && std::hypot(tx, ty) >= s.material.friction * fn * (1 - 1e-12)) ++at_cap_lmp;
  }
  long both = 0, only_ours = 0;
  std::vector<double> dfn, dft, dft_mu, dfn_inner, dfn_cross;
  double dfn_abs = 0.0;
  for (const auto& [k, r] : ours) {
    auto it = theirs.find(k);
    if (it == theirs.end()) {
      ++only_ours;
      continue;
    }
    ++both;
    dfn.push_back(std::fabs(r.fn - it->second.fn) / it->second.fn);
    dfn_abs = std::max(dfn_abs, std::fabs(r.fn - it->second.fn));
    // LAMMPS builds a periodic image as x + L (one rounding at the scale of L); granwave's
    // minimum image of x_b − x_a is exact for such pairs. Their overlaps differ by ~ulp(L).
    const bool crossing = std::fabs(g.x[k.second] - g.x[k.first]) > 0.5 * s.box.lx ||
                          (s.box.periodic_y && std::fabs(g.y[k.second] - g.y[k.first]) > 0.5 * s.box.ly);
    (crossing ? dfn_cross : dfn_inner).push_back(dfn.back());
    if (tangential) {
      const double d = std::hypot(r.tx - it->second.tx, r.ty - it->second.ty);
      const double m = std::hypot(it->second.tx, it->second.ty);
      if (m > 0) dft.push_back(d / m);
      dft_mu.push_back(d / (s.material.friction * it->second.fn));
    }
  }
  const long only_lmp = static_cast<long>(theirs.size()) - both;

  // Per grain.
  std::vector<double> dF_all, F_all, rel_all, rel_scale, dF_mob, F_mob, rel_mob, dm, dx, dtq, tq, rel_tq;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& row = ta.rows[k];
    const std::size_t a = static_cast<std::size_t>(row[cid]) - 1;
    dm.push_back(std::fabs(row[cm] - g.mass[a]) / g.mass[a]);
    dx.push_back(std::hypot(s.box.dx(g.x[a], row[cx]), s.box.dy(g.y[a], row[cy])));
    const double d = std::hypot(g.fx[a] - row[cfx], g.fy[a] - row[cfy]);
    const double F = std::hypot(row[cfx], row[cfy]);
    dF_all.push_back(d);
    F_all.push_back(F);
    if (F > 0) rel_all.push_back(d / F);
    if (scale[a] > 0) rel_scale.push_back(d / scale[a]);
    if (!g.is_wall[a]) {
      dF_mob.push_back(d);
      F_mob.push_back(F);
      if (F > 0) rel_mob.push_back(d / F);
    }
    if (tangential) {
      const double dt_ = std::fabs(g.torque[a] - row[ctq]);
      dtq.push_back(dt_);
      tq.push_back(std::fabs(row[ctq]));
      if (row[ctq] != 0) rel_tq.push_back(dt_ / std::fabs(row[ctq]));
    }
  }

  std::printf("\n== case %s (LAMMPS step %ld) ==\n", name.c_str(), ta.timestep);
  std::printf("  grains %zu, contacts: ours %zu, LAMMPS %zu, in both %ld, only ours %ld, only LAMMPS %ld, "
              "duplicates in LAMMPS %ld\n",
              n, ours.size(), theirs.size(), both, only_ours, only_lmp, duplicates);
  std::printf("  masses: max |m_ours - m_lmp|/m = %.3g; positions: max |x_ours - x_lmp| = %.3g m (<w> = %.3g m)\n",
              vmax(dm), vmax(dx), ct.mean_w);
  std::printf("  per-contact normal force  |dfn|/fn:         max %.3g   median %.3g   (max |dfn|/<f> = %.3g)\n",
              vmax(dfn), median(dfn), dfn_abs / ct.mean_fn);
  std::printf("      inside the cell %zu contacts: max %.3g   median %.3g; across the periodic boundary %zu: "
              "max %.3g   median %.3g\n",
              dfn_inner.size(), vmax(dfn_inner), median(dfn_inner), dfn_cross.size(), vmax(dfn_cross),
              median(dfn_cross));
  if (tangential) {
    std::printf("  per-contact tangential    |dft|/|ft|:       max %.3g   median %.3g   (%zu contacts, ft != 0)\n",
                vmax(dft), median(dft), dft.size());
    std::printf("                            |dft|/(mu fn):    max %.3g   median %.3g\n", vmax(dft_mu), median(dft_mu));
    std::printf("  contacts at the Coulomb limit: ours %ld, LAMMPS %ld\n", at_cap_ours, at_cap_lmp);
  }
  const double Fmax = vmax(F_all), Fmob = vmax(F_mob);
  std::printf("  per-grain net force, all grains:  max_i|dF|/max_i|F| = %.3g   median_i |dF_i|/|F_i| = %.3g   "
              "(max|F| = %.3g <f>)\n",
              vmax(dF_all) / Fmax, median(rel_all), Fmax / ct.mean_fn);
  std::printf("  per-grain net force, mobile only: max_i|dF|/max_i|F| = %.3g   median_i |dF_i|/|F_i| = %.3g   "
              "(max|F| = %.3g <f>)\n",
              vmax(dF_mob) / Fmob, median(rel_mob), Fmob / ct.mean_fn);
  std::printf("  per-grain |dF_i| / sum_c |f_c| on i:                  max %.3g   median %.3g\n", vmax(rel_scale),
              median(rel_scale));
  if (tangential)
    std::printf("  per-grain torque: max_i|dtau|/max_i|tau| = %.3g   median_i |dtau_i|/|tau_i| = %.3g\n",
                vmax(dtq) / vmax(tq), median(rel_tq));
}

/// Two steps from step1's state. At the second step LAMMPS's force is k_t(δ₂)·(s₁ projected on
/// the new tangent + Δs₂), i.e. (k₂/k₁)(n₁·n₂) F₁ + k₂Δs₂, where ours is F₁ + k₂Δs₂ (the scalar
/// along t turns with the normal exactly). For contacts that do not slide at step 2 in our run,
/// ft₂ − ft₁ is our increment k₂Δs₂, so LAMMPS's value can be predicted from our own numbers:
/// agreement of that prediction shows the convention is the whole difference.
void compare_step2(const std::string& dir) {
  CaseState s = read_data(dir + "/step2.data");
  RunEngine re(s);
  Engine& e = *re.engine;
  const double mu = s.material.friction;
  struct Hist {
    double ft, w, nx, ny, fn;
  };
  auto snapshot = [&](std::map<PairKey, Hist>& out) {
    const auto& nl = e.neighbors();
    const auto& pf = e.pair_forces();
    const Grains& g = e.grains();
    out.clear();
    for (std::size_t p = 0; p < nl.size(); ++p) {
      if (pf.fn[p] <= 0.0) continue;
      const int a = nl.i[p], b = nl.j[p];
      out[{a, b}] = Hist{pf.ft[p], 0.5 * (g.radius[a] + g.radius[b] - pf.r[p]), pf.nx[p], pf.ny[p], pf.fn[p]};
    }
  };
  std::map<PairKey, Hist> h1, h2;
  e.step();
  snapshot(h1);
  e.step();
  snapshot(h2);

  const io::LammpsDump tl = io::read_lammps_dump(dir + "/step2.pairs.dump");
  const int l1 = tl.column("c_pi[1]"), l2 = tl.column("c_pi[2]"), lf = tl.column("c_pl[2]"),
            lp1 = tl.column("c_pl[3]"), lp2 = tl.column("c_pl[4]");
  std::map<PairKey, std::pair<double, double>> theirs;  // tangential force on the lower index
  for (const auto& row : tl.rows) {
    if (row[lf] <= 0.0) continue;
    int a = static_cast<int>(row[l1]) - 1, b = static_cast<int>(row[l2]) - 1;
    double tx = row[lp1], ty = row[lp2];
    if (a > b) {
      std::swap(a, b);
      tx = -tx;
      ty = -ty;
    }
    theirs[{a, b}] = {tx, ty};
  }
  std::vector<double> ours_held, pred_held, ours_slide, ours_new;
  long missing = 0;
  for (const auto& [k, c2] : h2) {
    auto it = theirs.find(k);
    if (it == theirs.end()) {
      ++missing;
      continue;
    }
    const double tx2 = -c2.ny, ty2 = c2.nx;  // t = ẑ × n
    const double lx = it->second.first, ly = it->second.second, lm = std::hypot(lx, ly);
    if (lm == 0.0) continue;
    // Force on a is −ft t.
    const double d_ours = std::hypot(-c2.ft * tx2 - lx, -c2.ft * ty2 - ly) / lm;
    auto h = h1.find(k);
    if (h == h1.end()) {
      ours_new.push_back(d_ours);
      continue;
    }
    const Hist& c1 = h->second;
    if (std::fabs(c2.ft) >= mu * c2.fn * (1 - 1e-12)) {
      ours_slide.push_back(d_ours);
      continue;
    }
    const double turn = c1.nx * c2.nx + c1.ny * c2.ny;
    double f = std::sqrt(c2.w / c1.w) * turn * c1.ft + (c2.ft - c1.ft);
    f = std::clamp(f, -mu * c2.fn, mu * c2.fn);
    ours_held.push_back(d_ours);
    pred_held.push_back(std::hypot(-f * tx2 - lx, -f * ty2 - ly) / lm);
  }
  std::printf("\n== case step2 (two steps; LAMMPS total-slip history vs granwave incremental) ==\n");
  std::printf("  contacts at step 2: %zu (%ld not in LAMMPS's list)\n", h2.size(), missing);
  std::printf("  with history, not sliding (%zu): |dft|/|ft| granwave vs LAMMPS: max %.3g median %.3g\n",
              ours_held.size(), vmax(ours_held), median(ours_held));
  std::printf("      LAMMPS's convention applied to granwave's numbers vs LAMMPS:   max %.3g median %.3g\n",
              vmax(pred_held), median(pred_held));
  std::printf("  sliding at step 2 (%zu): granwave vs LAMMPS max %.3g median %.3g; new at step 2 (%zu): max %.3g\n",
              ours_slide.size(), vmax(ours_slide), median(ours_slide), ours_new.size(), vmax(ours_new));
}

int run_compare(const std::string& dir) {
  std::printf("granwave vs LAMMPS gran/hertz/history forces, %s (threads %d)\n", dir.c_str(), omp_get_max_threads());
  compare_case(dir, "static", false);
  compare_case(dir, "jitter", false);
  compare_case(dir, "step1", true);
  compare_step2(dir);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// time

/// Reorders the grains along rows of cells of side 2 R_max (ids kept in `order`): what LAMMPS's
/// atom sorting does for cache locality; granwave keeps the preparation's random order.
void sort_spatially(CaseState& s, std::vector<std::size_t>& order) {
  Grains& g = s.grains;
  const std::size_t n = g.size();
  double rmax = 0.0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  const double c = 2.0 * rmax;
  const long ncx = std::max(1L, static_cast<long>(s.box.lx / c));
  std::vector<long> key(n);
  for (std::size_t a = 0; a < n; ++a)
    key[a] = static_cast<long>(std::floor(g.y[a] / c)) * ncx +
             std::min(ncx - 1, static_cast<long>(std::floor(g.x[a] / c)));
  order.resize(n);
  for (std::size_t a = 0; a < n; ++a) order[a] = a;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return key[p] < key[q]; });
  Grains out;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = order[k];
    out.add(g.x[a], g.y[a], g.radius[a], s.material.density, g.is_wall[a] != 0);
    out.vx[k] = g.vx[a];
    out.vy[k] = g.vy[a];
    out.omega[k] = g.omega[a];
  }
  g = std::move(out);
}

int run_time(const std::string& dir, long steps, int threads, const std::string& lammps_final, double mu, bool sort) {
  if (threads > 0) omp_set_num_threads(threads);
  CaseState s = read_data(dir + "/run.data");
  if (mu >= 0.0) s.material.friction = mu;
  std::vector<std::size_t> order;  // order[k] = grain (id − 1) at index k
  if (sort) sort_spatially(s, order);
  RunEngine re(s);
  Engine& e = *re.engine;
  const double ke0 = e.kinetic_energy();
  const long builds0 = e.neighbors().builds;
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) e.step();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const std::size_t n = e.grains().size();
  const int nt = omp_get_max_threads();
  std::printf("granwave loop time of %.6g on %d threads for %ld steps with %zu grains: %.4g particle-steps/s "
              "(mu %g%s; %.0f%% CPU use of %d threads)\n",
              secs, nt, steps, n, static_cast<double>(n) * steps / secs, s.material.friction,
              sort ? ", spatially sorted" : "", 100.0 * cpu / (secs * nt), nt);
  std::printf("  KE start %.9g J, end %.9g J; neighbour rebuilds during the run %ld; dt %.6g s\n", ke0,
              e.kinetic_energy(), e.neighbors().builds - builds0, e.timestep());
  if (!lammps_final.empty()) {
    const io::LammpsDump t = io::read_lammps_dump(lammps_final);
    const Grains& g = e.grains();
    const ContactTotals ct = contact_totals(e);
    std::vector<std::size_t> index_of(n);  // grain (id − 1) → our index
    for (std::size_t k = 0; k < n; ++k) index_of[sort ? order[k] : k] = k;
    const int cid = t.column("id"), cx = t.column("x"), cy = t.column("y"), cvx = t.column("vx"),
              cvy = t.column("vy"), cfx = t.column("fx"), cfy = t.column("fy");
    double dxm = 0, dvm = 0, vm = 0, dfm = 0, fm = 0, ke_l = 0;
    for (const auto& row : t.rows) {
      const std::size_t a = index_of[static_cast<std::size_t>(row[cid]) - 1];
      dxm = std::max(dxm, std::hypot(s.box.dx(g.x[a], row[cx]), s.box.dy(g.y[a], row[cy])));
      dvm = std::max(dvm, std::hypot(g.vx[a] - row[cvx], g.vy[a] - row[cvy]));
      vm = std::max(vm, std::hypot(row[cvx], row[cvy]));
      dfm = std::max(dfm, std::hypot(g.fx[a] - row[cfx], g.fy[a] - row[cfy]));
      fm = std::max(fm, std::hypot(row[cfx], row[cfy]));
      if (!g.is_wall[a]) ke_l += 0.5 * g.mass[a] * (row[cvx] * row[cvx] + row[cvy] * row[cvy]);
    }
    std::printf("  final state vs %s: max|dx| = %.3g <w>, max|dv|/max|v| = %.3g, max|dF|/max|F| = %.3g, "
                "KE(LAMMPS v, translation) %.9g J\n",
                lammps_final.c_str(), dxm / ct.mean_w, dvm / vm, dfm / fm, ke_l);
  }
  return 0;
}

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: granwave_lammps_crosscheck export --packing FILE.csv|.h5 --out DIR [--density RHO] [--mu MU]\n"
               "           [--jitter F] [--slip F] [--ke-ratio F] [--shear-modulus G] [--poisson NU] [--seed S]\n"
               "       granwave_lammps_crosscheck compare --dir DIR\n"
               "       granwave_lammps_crosscheck time --dir DIR --steps N [--threads T] [--mu MU] [--sort 0|1]\n"
               "           [--lammps-final FILE]\n");
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage();
  const std::string mode = argv[1];
  std::map<std::string, std::string> kv;
  for (int k = 2; k < argc; ++k) {
    std::string a = argv[k];
    if (a.rfind("--", 0) != 0 || k + 1 >= argc) usage();
    kv[a.substr(2)] = argv[++k];
  }
  auto get = [&](const char* key, const std::string& def = "") {
    auto it = kv.find(key);
    return it == kv.end() ? def : it->second;
  };
  try {
    if (mode == "export") {
      ExportOptions o;
      o.packing = get("packing");
      o.out = get("out");
      if (o.packing.empty() || o.out.empty()) usage();
      o.density = std::stod(get("density", "2500"));
      o.mu = std::stod(get("mu", "0.3"));
      o.jitter = std::stod(get("jitter", "0.2"));
      o.slip = std::stod(get("slip", "0.05"));
      o.ke_ratio = std::stod(get("ke-ratio", "1e-2"));
      if (kv.count("shear-modulus")) o.shear_modulus = std::stod(kv["shear-modulus"]);
      if (kv.count("poisson")) o.poisson = std::stod(kv["poisson"]);
      o.seed = std::stoull(get("seed", "12345"));
      return run_export(o);
    }
    if (mode == "compare") {
      if (get("dir").empty()) usage();
      return run_compare(get("dir"));
    }
    if (mode == "time") {
      if (get("dir").empty()) usage();
      return run_time(get("dir"), std::stol(get("steps", "2000")), std::stoi(get("threads", "0")),
                      get("lammps-final"), std::stod(get("mu", "-1")), get("sort", "0") == "1");
    }
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "granwave_lammps_crosscheck: %s\n", ex.what());
    return 3;
  }
  usage();
}

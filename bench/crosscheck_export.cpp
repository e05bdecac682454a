// granwave_lammps_crosscheck export: the cases as LAMMPS data files and inputs (lammps_crosscheck.cpp says which).
#include "bench/lammps_crosscheck.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "io/lammps.h"
#include "io/packing_io.h"
#include "io/text_file.h"

namespace granwave::crosscheck {

namespace {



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

}  // namespace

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

}  // namespace granwave::crosscheck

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
#include "bench/lammps_crosscheck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/lammps.h"

namespace granwave::crosscheck {

namespace {

double header_value(const std::string& header, const std::string& key, const std::string& path) {
  const auto p = header.find(" " + key + "=");
  if (p == std::string::npos) throw std::runtime_error(path + ": header lacks " + key);
  return std::stod(header.substr(p + key.size() + 2));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The shared state: a LAMMPS data file (io/lammps.h) whose title line holds what it does not.

void write_data(const std::string& path, const CaseState& s, const std::string& name) {
  char title[400];
  std::snprintf(title, sizeof title,
                "granwave-crosscheck case=%s dt=%.17g skin=%.17g mu=%.17g G=%.17g nu=%.17g (SI units; types 1/2 "
                "small/large mobile, 3/4 small/large wall)",
                name.c_str(), s.dt, s.skin, s.material.friction, s.material.shear_modulus, s.material.poisson_ratio);
  io::write_lammps_data(path, s.grains, s.box, title, true);
}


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

// ---------------------------------------------------------------------------------------------
// Statistics.

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}
double vmax(const std::vector<double>& v) { return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()); }



ContactTotals contact_totals(const Engine& e) {
  ContactTotals c;
  const auto& pf = e.network();
  const auto& nl = e.neighbors();
  for (std::size_t p = 0; p < nl.size(); ++p) {
    if (pf.fn[p] <= 0.0) continue;
    const double w = pf.w[p];
    c.mean_fn += pf.fn[p];
    c.mean_w += w;
    c.mean_kt += e.law().tangential_stiffness(w, pf.reff[p]);
    ++c.count;
  }
  if (c.count) {
    c.mean_fn /= c.count;
    c.mean_w /= c.count;
    c.mean_kt /= c.count;
  }
  return c;
}

}  // namespace granwave::crosscheck

namespace {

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

using namespace granwave::crosscheck;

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

#pragma once
/// The pieces bench/lammps_crosscheck's modes share (its file comment says what the cross-check
/// does): one case as both codes see it, read and written as a LAMMPS data file through io/lammps,
/// the engine the cases run on, the statistics of the report; and the three modes.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/engine.h"

namespace granwave::crosscheck {

/// One case as both codes see it.
struct CaseState {
  Grains grains;
  Box box;
  Material material;   // G, ν, μ_f; the density [kg/m³] (one for every grain, as in the data file)
  double dt = 0.0;     // [s]
  double skin = 0.0;   // [m]
};

/// DIR/<name>.data of a case: io::write_lammps_data with velocities, dt, skin, μ, G, ν in its title.
void write_data(const std::string& path, const CaseState& s, const std::string& name);
/// Reads a data file written by write_data (io::read_lammps_data with its velocities).
CaseState read_data(const std::string& path);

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

/// Median and maximum of a list (NaN if empty).
double median(std::vector<double> v);
double vmax(const std::vector<double>& v);

/// Means over the force-bearing contacts of an engine.
struct ContactTotals {
  double mean_fn = 0.0;  // ⟨f_n⟩ [N]
  double mean_w = 0.0;   // ⟨w⟩ [m]
  double mean_kt = 0.0;  // ⟨C_t √(R w)⟩ [N/m]
  long count = 0;
};
/// The totals of `e`.
ContactTotals contact_totals(const Engine& e);

/// What export takes (its command-line options).
struct ExportOptions {
  std::string packing, out;
  double density = 2500.0;      // [kg/m³], CSV packings only (h5 stores masses)
  double mu = 0.3;              // [1]
  double jitter = 0.2;          // displacement σ / ⟨w⟩ [1]
  double slip = 0.05;           // σ_v such that C_t√(Rw)·σ_v·dt ≈ slip·⟨f_n⟩ [1]
  double ke_ratio = 1e-2;       // kinetic / elastic energy of the run case [1]
  double shear_modulus = Material{}.shear_modulus;  // [Pa]
  double poisson = Material{}.poisson_ratio;        // [1]
  std::uint64_t seed = 12345;
};

/// The modes (return the exit status).
int run_export(const ExportOptions& o);
int run_compare(const std::string& dir);
int run_time(const std::string& dir, long steps, int threads, const std::string& lammps_final, double mu, bool sort);

}  // namespace granwave::crosscheck

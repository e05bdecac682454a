#pragma once
/// Preparation of jammed frictionless bidisperse packings at a target pressure (DESIGN §3).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/contact_network.h"
#include "sim/grains.h"
#include "sim/packing.h"

namespace granwave {

/// What to prepare. Every quantity SI.
struct PackingSpec {
  int n_grains = 2000;               ///< N, half small and half large (before tiling)
  double radius_small = 0.09e-3;     ///< [m]
  double radius_large = 0.11e-3;     ///< [m]
  double aspect = 1.0;               ///< L_y / L_x of the periodic cell [1]
  double pressure = 2e3;             ///< target 2D pressure p [N/m]
  double pressure_tolerance = 1e-3;  ///< |p − p_target| / p_target to reach [1]
  double force_tolerance = 1e-10;    ///< largest residual force / ⟨f⟩ to reach [1]
  double gas_fraction = 0.35;        ///< packing fraction φ of the initial random gas [1]
  double start_fraction = 0.86;      ///< φ the gas is first compressed to, above jamming: relaxing a
                                     ///< well-jammed state is fast, near jamming FIRE crawls [1]
  double fraction_step = 0.01;       ///< compression step while unjammed [1]
  int tile_x = 1, tile_y = 1;        ///< copies of the equilibrated periodic cell
  double wall_thickness = 0.0;       ///< frozen layer at top and bottom [m]; 0 = 2 R_large
  bool walls = true;                 ///< freeze the top and bottom layers into rough walls
  int rattler_min_contacts = 2;      ///< grains with fewer force-bearing contacts are rattlers
  std::uint64_t seed = 1;            ///< random seed
  int max_outer_iterations = 60;     ///< servo iterations before giving up
  double friction = 0.0;             ///< μ_prep during the compression [1]; 0 = frictionless (the
                                     ///< paper), > 0: sim/frictional_prepare.h
  std::string protocol = "quench";   ///< "quench": compressed at once to start_fraction and relaxed;
                                     ///< "shake": then kicked at random, sim/shake_prepare.h
                                     ///< (granwave's own design, not the paper's)
  double shake_amplitude = 1.0;      ///< largest kick of a grain over radius_small [1] ("shake")
  int shake_cycles = 20;             ///< random kicks, each relaxed [1] ("shake")
};

/// The order of the grains in rows of height 2 R_max from the bottom, each row from left to right:
/// neighbours then have nearby indices, so the pair loop's gathers stay in cache and each thread
/// of a static split works on its own band of the box (granwave prepare writes its packings so).
std::vector<std::size_t> spatial_order(const Grains& g, const Box& box);

/// Progress callback: stage name, fraction done in [0, 1], a status line.
using ProgressFn = std::function<void(const std::string& stage, double fraction, const std::string& status)>;

/// Half overlap over radius w/R of a Hertz contact between two grains of radius R [m] that carries
/// the normal force f [N] (inverts f = (2/3) C_n √R w^{3/2}).
double overlap_ratio(double force, double radius, const Material& material);
/// Hertz's law assumes a contact radius √(wR) ≪ R: past w/R = 0.05 (√(wR) = 0.22 R) it no longer
/// holds, so prepare and run warn; past 0.2 the run's stability check trips, so prepare refuses.
constexpr double hertz_warn_overlap = 0.05;
constexpr double hertz_max_overlap = 0.2;

/// Estimated peak memory [bytes] of preparing `n` grains (after tiling) and of running them, from
/// the sizes of the grain, pair and sparse-factor data structures.
double prepare_memory_bytes(double n);
double run_memory_bytes(double n);
/// Memory the process can still take [bytes]: MemAvailable of /proc/meminfo, else sysconf's.
double available_memory_bytes();
/// InputError "<what> needs ~X GiB, the machine has Y GiB available" when `bytes` exceed it.
void check_memory(double bytes, const std::string& what);

/// Refuses, before any work, a spec that cannot give a packing: a periodic cell too small for
/// the minimum image, more memory than the machine has, overlaps past hertz_max_overlap (each
/// InputError names the key and the figure). Overlaps past hertz_warn_overlap are for the caller
/// to report from the prepared packing's ⟨f⟩.
void check_packing_spec(const PackingSpec& spec, const Material& material);

/// Gas → compression with FIRE minimisation to a loose tolerance → pressure servo (one step in φ
/// per relaxed state, from its relaxed bulk modulus and p ∝ (φ − φ_J)^{3/2}, the Hertz scaling,
/// while |p − p_t| > p_t / 2) → Newton on the enthalpy (grains and box size together) to
/// pressure_tolerance and force_tolerance → optional tiling → walls; with spec.friction > 0 the
/// frictional preparation instead (sim/frictional_prepare.h); with spec.protocol "shake" the
/// first jammed state shaken (sim/shake_prepare.h, granwave's own design, not the paper's), the
/// servo on from there. Each phase's time is in the stats.
Packing prepare_packing(const PackingSpec& spec, const Material& material, const ProgressFn& progress = {});

/// Copies what the preparation recorded of its own phases (the seconds and the work counters of
/// gas, compress, servo and newton) from `from` into `to`, after `to` was measured anew.
void keep_phase_record(PackingStats& to, const PackingStats& from);

/// Statistics of a packing at its current state from its contact network `net` (the pressure,
/// ⟨f⟩ and residual of the network's forces).
PackingStats measure_packing(const Grains& g, const Box& box, const ContactNetwork& net, int rattler_min_contacts,
                             std::vector<std::uint8_t>* rattler = nullptr);
/// The same with the network evaluated frictionless under `material` (contact_network, default skin).
PackingStats measure_packing(const Grains& g, const Box& box, const Material& material,
                             int rattler_min_contacts, std::vector<std::uint8_t>* rattler = nullptr);

/// The mobile grain nearest the centre of the box that is not `excluded` (rattlers, grains with no
/// force-bearing contact): where the point force goes by default. −1 if there is none.
int central_grain(const Grains& g, const Box& box, const std::vector<std::uint8_t>& excluded);

/// Repeats a periodic cell tx × ty times (the paper's way to build larger samples).
void tile_packing(Grains& g, Box& box, int tx, int ty);

/// Freezes the grains within `thickness` of the bottom and top of the box into rough walls and
/// makes y non-periodic. Interior grains keep exactly the forces they had.
int freeze_walls(Grains& g, Box& box, double thickness);

}  // namespace granwave

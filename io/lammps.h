#pragma once
/// LAMMPS files (SI units, `dimension 2`, `atom_style sphere`): the data file both codes read,
/// the atom and `dump local` forms OVITO opens, and an input that reruns a granwave packing or
/// run with LAMMPS's `pair_style gran/hertz/history` (the mapping of bench/README.md).
///
/// Atom types (../shared/lammps/README.md): 1 small mobile, 2 large mobile, 3 small wall,
/// 4 large wall grain; small and large split at the mean of the smallest and largest radius.
/// Atom ids are the grain index + 1. Numbers are printed with 17 significant digits, so a
/// double read back is the same double.
#include <limits>
#include <string>
#include <vector>

#include "io/export_source.h"
#include "sim/prepare.h"

namespace granwave::io {

/// The atom type of grain `a` (1..4, above).
int lammps_type(const Grains& g, std::size_t a, double r_split);
/// The radius that splits small from large grains [m].
double lammps_radius_split(const Grains& g);

/// `atom_style sphere` data file of `grains` in `box`: `id type diameter density x y z` (density
/// m / (4/3 π r³)), box [0, Lx) × [0, Ly), thin z slab; with `velocities` also a Velocities
/// section `id vx vy vz wx wy wz` [m/s, rad/s] (vz = wx = wy = 0). `title` is the first line,
/// which LAMMPS skips (one line: newlines are replaced by spaces).
void write_lammps_data(const std::string& path, const Grains& grains, const Box& box, const std::string& title,
                       bool velocities = false);
/// The grains of a packing or run at rest, titled with the source file.
void write_lammps_data(const std::string& path, const ExportSource& s);
/// Reads a data file of `atom_style sphere` (atoms sorted by id; masses and other sections
/// ignored; positions relative to xlo, ylo). Types 3 and 4 are frozen walls (then y is bounded),
/// 1 and 2 mobile. Every grain must have the same density, the material's G and ν are `m`'s (the
/// data file holds none). The Velocities section (v_x, v_y, ω_z) is read with `velocities` (then it
/// must list every atom), else ignored: a packing is at rest. InputError naming the file and line
/// for anything else.
Packing read_lammps_data(const std::string& path, const Material& m, bool velocities = false);
/// The first line of a data file (its title), for a writer that keeps its own notes there.
std::string read_lammps_title(const std::string& path);

/// One snapshot of a LAMMPS dump (`dump custom` ITEM: ATOMS or `dump local` ITEM: ENTRIES): its
/// step, its time, its columns by name and its rows of numbers.
struct LammpsDump {
  long timestep = -1;
  double time = std::numeric_limits<double>::quiet_NaN();  ///< [s, units si] ITEM: TIME; NaN without
  std::size_t frames = 0; ///< snapshots in the whole file
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  ///< one per atom or entry, values in the order of columns
  /// Index of the column `name`; InputError naming the dump if it has none.
  std::size_t column(const std::string& name) const;
  std::string path;
};
/// Reads snapshot `frame` (0 the first, −1 the last) of `path`, holding only its rows; InputError
/// naming the file if it cannot be opened, holds none or fewer than frame + 1.
LammpsDump read_lammps_dump(const std::string& path, long frame = -1);

/// A `dump custom` of the grains. A packing, or a run without grain snapshots: one snapshot (step
/// 0) of id type x y z radius mass at the reference positions [m, kg], a run adding ux uy [m] (the
/// final displacement). A run with grain snapshots: one snapshot per grain snapshot (ITEM: TIME
/// [s], the run's step) of id type x y z radius mass ux uy vx vy vz dfx dfy: the position then,
/// reference + u [m], the displacement u [m], the velocity [m/s] and the force change [N] on the
/// grain. Reads and writes one frame at a time; `progress` after each.
void write_lammps_dump(const std::string& path, const ExportSource& s, const FrameProgress& progress = {});
/// A `dump local` of the reference contacts: index atom1 atom2 (ids) fn [N], a run adding the final
/// change of the contact force (dfn dft [N]). With grain snapshots one snapshot per grain snapshot,
/// at its time and step, each with the same entries (run.h5 records no contact force per
/// snapshot), the final change named dfn_final dft_final.
void write_lammps_local(const std::string& path, const ExportSource& s, const FrameProgress& progress = {});

/// The setup every LAMMPS input of granwave begins with (write_lammps_input's and
/// bench/lammps_crosscheck's): SI units in 2D, atom_style sphere, read_data, the groups mobile
/// (types 1, 2) and wall (3, 4), a neighbour list without wall–wall pairs (granwave's has none),
/// the contact mapping k_n = C_n/3 = 4G/(3(1−ν)), k_t = C_t = 4G/(2−ν) of pair_style
/// gran/hertz/history with no damping, the timestep, nve/sphere on the mobile grains, enforce2d.
struct LammpsSetup {
  std::string data;          ///< read_data's file (or a LAMMPS variable, "${data}")
  Material material;         ///< G [Pa], ν
  std::string mu;            ///< Coulomb coefficient: a number or a LAMMPS variable ("${mu}")
  bool periodic_y = false;   ///< else the box is bounded in y (walls)
  double skin = 0.0;         ///< [m] neighbour skin
  double timestep = 0.0;     ///< [s]
};
/// The setup's lines (a block of input text ending in a newline).
std::string lammps_setup(const LammpsSetup& setup);

/// A LAMMPS input reading `data_file` (a path relative to the input's folder): the contact law
/// k_n = C_n/3, k_t = C_t, walls frozen, a `run 0` that dumps per-grain and per-contact forces
/// (<prefix>.forces.dump, <prefix>.pairs.dump); for a run, then the damped transient with the
/// point force for the run's steps and the final displacement (<prefix>.final.dump).
void write_lammps_input(const std::string& path, const std::string& data_file, const ExportSource& s);

}  // namespace granwave::io

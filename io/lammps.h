#pragma once
/// LAMMPS files (SI units, `dimension 2`, `atom_style sphere`): the data file both codes read,
/// the atom and `dump local` forms OVITO opens, and an input that reruns a granwave packing or
/// run with LAMMPS's `pair_style gran/hertz/history` (the mapping of bench/README.md).
///
/// Atom types (../shared/lammps/README.md): 1 small mobile, 2 large mobile, 3 small wall,
/// 4 large wall grain; small and large split at the mean of the smallest and largest radius.
/// Atom ids are the grain index + 1. Numbers are printed with 17 significant digits, so a
/// double read back is the same double.
#include <string>

#include "io/export_source.h"
#include "sim/prepare.h"

namespace granwave::io {

/// The atom type of grain `a` (1..4, above).
int lammps_type(const Grains& g, std::size_t a, double r_split);
/// The radius that splits small from large grains [m].
double lammps_radius_split(const Grains& g);

/// `atom_style sphere` data file: `id type diameter density x y z` (density m / (4/3 π r³)),
/// box [0, Lx) × [0, Ly), thin z slab.
void write_lammps_data(const std::string& path, const ExportSource& s);
/// Reads a data file of `atom_style sphere` (atoms sorted by id; velocities, masses and other
/// sections ignored; positions relative to xlo, ylo). Types 3 and 4 are frozen walls (then y is
/// bounded), 1 and 2 mobile. Every grain must have the same density, the material's G and ν are
/// `m`'s (the data file holds none). InputError naming the file and line for anything else.
Packing read_lammps_data(const std::string& path, const Material& m);

/// A `dump custom` snapshot: id type x y z radius mass (reference positions), with ux uy [m]
/// (the final displacement) for a run.
void write_lammps_dump(const std::string& path, const ExportSource& s);
/// A `dump local` of the reference contacts: atom1 atom2 (ids) fn [N], with dfn dft [N] (the
/// final change of the contact force) for a run.
void write_lammps_local(const std::string& path, const ExportSource& s);

/// A LAMMPS input reading `data_file` (a path relative to the input's folder): the contact law
/// k_n = C_n/3, k_t = C_t, walls frozen, a `run 0` that dumps per-grain and per-contact forces
/// (<prefix>.forces.dump, <prefix>.pairs.dump); for a run, then the damped transient with the
/// point force for the run's steps and the final displacement (<prefix>.final.dump).
void write_lammps_input(const std::string& path, const std::string& data_file, const ExportSource& s);

}  // namespace granwave::io

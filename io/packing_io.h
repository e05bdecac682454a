#pragma once
/// Packing files: `packing.h5` (DESIGN §5) and the CSV exchange form of the engine issue.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/contact_law.h"
#include "sim/prepare.h"

namespace granwave {

/// What every output file records about how it was made (DESIGN §5).
struct Provenance {
  std::string scene_name;   ///< the scene's `name`
  std::string scene_text;   ///< the fully resolved scene, as TOML
  std::uint64_t seed = 0;   ///< random seed
  std::string command;      ///< the command line that made the file
};

namespace h5 {
class File;
}
/// Writes scene, seed, granwave version and git hash as root attributes.
void write_provenance(h5::File& f, const Provenance& p);

/// Writes `path` (atomically): grains, box, contacts (i, j, f_n, f_t of the frictionless
/// reference state), stats. The material's density sets nothing here: masses are stored.
void write_packing_h5(const std::string& path, const Packing& packing, const Material& material,
                      const Provenance& provenance);
/// The contacts of a packing.h5's reference state (/contacts): grain indices i < j, normal force.
struct PackingContacts {
  std::vector<int> i, j;
  std::vector<double> fn;  ///< [N]
};
/// Reads a packing written by write_packing_h5; throws InputError naming what is missing. With
/// `contacts`, also /contacts/{i, j, fn}: InputError naming the file if their lengths differ or a
/// row names a grain that does not exist.
Packing read_packing_h5(const std::string& path, PackingContacts* contacts = nullptr);

/// CSV: first line `# box Lx=<m> Ly=<m>` (free text may follow), header `x,y,radius[,is_wall]`,
/// one grain per line in metres in [0,Lx)×[0,Ly). `is_wall=1` marks frozen wall grains (y then
/// bounded). Masses from the density [kg/m³].
Packing read_packing_csv(const std::string& path, double density);
/// The checks of an imported packing (CSV, LAMMPS data): radii within 0.1-10 x the median and
/// fitting the box, no grain inside another. InputError prefixed by `where(a)` (file and line).
void check_imported_grains(const Packing& packing, const std::function<std::string(std::size_t)>& where);
void write_packing_csv(const std::string& path, const Packing& packing);

/// A packing.h5 prepared with another material than `m` (G, ν or ρ) would be run with forces and
/// ⟨f⟩ that are not those it was prepared with: InputError naming both materials and `path`,
/// unless `allow`; then the masses are rescaled to m's density (forces follow G and ν; the
/// packing stays in equilibrium, its pressure scales with C_n). No check when the file stores no
/// material (CSV).
void check_packing_material(Packing& packing, const Material& m, const std::string& path, bool allow);

/// Reads either form by its extension (.h5 or .csv).
Packing read_packing(const std::string& path, double density);

}  // namespace granwave

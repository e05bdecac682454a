#include "run/modes_stage.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/lap.h"
#include "core/process.h"
#include "io/folder_lock.h"
#include "io/modes_file.h"
#include "io/packing_io.h"
#include "run/shown.h"
#include "sim/modes.h"
#include "sim/prepare.h"

namespace granwave {

PackingStiffness packing_stiffness(const Scene &scene, Packing &pk) {
  Material mat = scene.material;
  mat.friction = scene.run.friction;
  const HertzMindlin law(mat);
  PackingStiffness out{
      contact_network(pk.grains, pk.box, law, default_skin(pk.grains)), {}, {}};
  if (pk.rattler.size() != pk.grains.size())
    measure_packing(pk.grains, pk.box, out.network,
                    scene.packing.rattler_min_contacts, &pk.rattler);
  out.stiffness = network_stiffness(out.network, pk.grains, law,
                                    scene.run.friction > 0.0, pk.rattler);
  out.moduli =
      stiffness_moduli(out.stiffness, out.network, pk.grains, pk.box, law);
  return out;
}

std::string stage_modes(const Scene &scene, const std::string &packing_path,
                        const std::string &dir, bool quiet,
                        const ModesFlags &flags, const StageOutput &output) {
  const io::FolderLock lock(dir, "modes");
  Packing pk = read_packing(packing_path, scene.material.density);
  check_packing_material(pk, scene.material, packing_path,
                         flags.allow_material_change);
  check_memory(run_memory_bytes(static_cast<double>(pk.grains.size())),
               "the modes of " + std::to_string(pk.grains.size()) +
                   " grains of " + packing_path);
  const bool friction = scene.run.friction > 0.0;
  const Shown show(output, quiet);
  Lap lap;
  const PackingStiffness ps = packing_stiffness(scene, pk);
  const NetworkStiffness &s = ps.stiffness;
  if (flags.count >= s.map.size())
    throw InputError("--count " + std::to_string(flags.count) +
                     ": the network of " + packing_path + " has " +
                     std::to_string(s.map.size()) + " unknowns, so at most " +
                     std::to_string(s.map.size() - 1) + " modes");

  io::ModesContent m;
  m.friction = friction;
  m.packing = packing_path;
  m.moduli = ps.moduli;
  const double moduli_s = lap();
  const int k = s.map.per_grain;
  m.grain.resize(s.map.size());
  m.component.resize(s.map.size());
  for (std::size_t a = 0; a < pk.grains.size(); ++a)
    if (s.map.dof[a] >= 0)
      for (int c = 0; c < k; ++c) {
        m.grain[k * s.map.dof[a] + c] = static_cast<int>(a);
        m.component[k * s.map.dof[a] + c] = c;
      }
  m.modes = lowest_modes(s, flags.count);
  const double modes_s = lap();
  m.dos_seed = scene.seed;
  m.dos = kpm_density_of_states(s, flags.moments, flags.vectors, flags.points,
                                m.dos_seed);
  const double dos_s = lap();
  if (flags.stiffness) {
    m.with_stiffness = true;
    m.stiffness = s.K;
    m.mass = s.mass;
  }
  const std::string path = dir + "/modes.h5";
  write_modes(path, m,
              Provenance{scene.name, resolved_scene_toml(scene), scene.seed,
                         command_line()});

  const StiffnessModuli &q = m.moduli;
  show.print("network         %d unknowns (%s per grain)\n", s.map.size(),
             friction ? "x, y, rotation" : "x, y");
  show.print(
      "moduli          B = %.6g N/m, G = %.6g N/m (c11 %.6g, c22 %.6g N/m)\n",
      q.bulk, q.shear, q.c11, q.c22);
  show.print("                c12 %.6g, c66 %.6g, c16 %.3g, c26 %.3g N/m\n",
             q.c12, q.c66, q.c16, q.c26);
  show.print("                relaxed/affine: c11 %.3f, c66 %.3f; density %.6g "
             "kg/m^2\n",
             q.c11 / q.affine_c11, q.c66 / q.affine_c66, q.density);
  show.print("speeds          c_l = sqrt((B+G)/rho) = %.6g m/s, c_t = "
             "sqrt(G/rho) = %.6g m/s\n",
             q.c_l, q.c_t);
  const double w0 = m.modes.omega2.empty()
                        ? 0.0
                        : std::sqrt(std::max(0.0, m.modes.omega2.front()));
  const double w1 = m.modes.omega2.empty()
                        ? 0.0
                        : std::sqrt(std::max(0.0, m.modes.omega2.back()));
  show.print("modes           %zu lowest: omega = %.6g ... %.6g rad/s\n",
             m.modes.omega2.size(), w0, w1);
  show.print("density         D(omega) on %zu points to omega_max = %.6g rad/s "
             "(%d moments, %d vectors)\n",
             m.dos.omega.size(), m.dos.omega_max, m.dos.moments, m.dos.vectors);
  show.print("cpu time        moduli %.2f s, modes %.2f s, density of states "
             "%.2f s (this thread)\n",
             moduli_s, modes_s, dos_s);
  show.print("wrote           %s\n", path.c_str());
  return path;
}

} // namespace granwave

// granwave prepare: a jammed frictionless bidisperse packing at the target pressure → packing.h5.
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/common.h"
#include "core/process.h"
#include "core/progress.h"
#include "run/scene.h"
#include "cli/stages.h"
#include "io/folder_lock.h"
#include "io/lammps.h"
#include "io/result_set.h"
#include "io/packing_io.h"
#include "core/errors.h"
#include "sim/prepare.h"

namespace granwave::cli {

namespace {

struct PrepareOptions {
  CommonOptions common;
  std::string from;   // import a CSV / HDF5 / LAMMPS data packing instead of preparing one
  bool csv = false;   // also write packing.csv
  bool allow_material_change = false;  // --from a packing.h5 of another material
};

void print_stats(const PackingStats& s, std::size_t n, int walls, const Box& box) {
  std::printf("grains          %zu (%d frozen in walls)\n", n, walls);
  std::printf("box             %.6g m x %.6g m (%s in y)\n", box.lx, box.ly, box.periodic_y ? "periodic" : "walls");
  std::printf("pressure        %.6g N/m\n", s.pressure);
  std::printf("packing frac.   phi = %.4f\n", s.phi);
  std::printf("coordination    Z = %.3f excluding %d rattlers (all mobile grains: %.3f)\n", s.z, s.rattlers, s.z_all);
  std::printf("contacts        %d, mean normal force <f> = %.6g N\n", s.contacts, s.mean_force);
  std::printf("residual force  max %.3g N = %.3g <f>\n", s.max_residual, s.max_residual_rel);
  if (s.friction > 0.0)
    std::printf("friction        mu_prep = %.4g: torque residual max %.3g <f> R, %.1f %% of the contacts at the "
                "Coulomb cap\n", s.friction, s.max_torque_residual_rel, 100.0 * s.sliding_fraction);
  if (s.wall_seconds > 0) {
    std::printf("wall time       %.1f s (%d servo iterations)\n", s.wall_seconds, s.outer_iterations);
    std::printf("phases          gas %.2f s, compress %.2f s, servo %.2f s, newton %.2f s\n", s.gas_seconds,
                s.compress_seconds, s.servo_seconds, s.newton_seconds);
    std::printf("work            compress %d FIRE steps, servo %d FIRE steps, newton %d iterations\n",
                s.compress_fire_steps, s.servo_fire_steps, s.newton_iterations);
  }
}

Packing make_packing(const Scene& scene, const std::string& from, bool quiet, bool allow_material_change = false) {
  if (!from.empty()) {
    // A LAMMPS data file carries its own density; G and nu are the scene's (checked below).
    Packing pk = std::filesystem::path(from).extension() == ".data" ? io::read_lammps_data(from, scene.material)
                                                                     : read_packing(from, scene.material.density);
    check_packing_material(pk, scene.material, from, allow_material_change);
    check_memory(run_memory_bytes(static_cast<double>(pk.grains.size())), "importing " + from);
    pk.stats = measure_packing(pk.grains, pk.box, scene.material, scene.packing.rattler_min_contacts, &pk.rattler);
    // `run` needs <f> for its force and a mobile grain to apply it to: refused here, not there.
    if (!(pk.stats.mean_force > 0.0))
      throw InputError(from + ": " + std::to_string(pk.grains.size()) +
                       " grain(s) with no force-bearing contact (<f> = 0 N): not a jammed packing, no force scale");
    return pk;
  }
  PackingSpec spec = scene.packing;
  spec.seed = scene.seed;
  Progress bar("prepare", !quiet);
  Packing pk = prepare_packing(spec, scene.material, [&](const std::string& stage, double f, const std::string& status) {
    if (stage != "gas") bar.note(stage + ": " + status);
    bar.update(stage == "servo" ? f : 0.0, stage);
  });
  bar.finish();
  std::size_t mobile = 0;
  for (auto w : pk.grains.is_wall) mobile += !w;
  if (mobile == 0)
    throw InputError("key 'packing.wall_thickness': the walls froze all " + std::to_string(pk.grains.size()) +
                     " grains of the packing (box " + std::to_string(pk.box.ly) + " m high); thinner walls leave "
                     "mobile grains between them");
  return pk;
}

std::string write_prepared(const Scene& scene, const Packing& pk, const std::string& dir, bool csv, bool quiet) {
  Provenance prov{scene.name, resolved_scene_toml(scene), scene.seed, command_line()};
  const std::string path = dir + "/packing.h5";
  double r_mean = 0.0;  // [m]
  for (double r : pk.grains.radius) r_mean += r / static_cast<double>(pk.grains.size());
  const double w_r = overlap_ratio(pk.stats.mean_force, r_mean, scene.material);
  if (w_r > hertz_warn_overlap) {
    char line[300];
    std::snprintf(line, sizeof line,
                  "%s: <f> = %.4g N is a half overlap w/R = %.2g, past %.2g where Hertz's small-strain law holds "
                  "(phi = %.3f)",
                  path.c_str(), pk.stats.mean_force, w_r, hertz_warn_overlap, pk.stats.phi);
    warn(line);
  }
  // packing.h5 and its CSV are one result set: both replace earlier ones together, or neither does.
  io::ResultSet set(dir);
  write_packing_h5(set.stage(path), pk, scene.material, prov);
  if (csv) write_packing_csv(set.stage(dir + "/packing.csv"), pk);
  set.commit();
  if (!quiet) {
    int walls = 0;
    for (auto w : pk.grains.is_wall) walls += w;
    print_stats(pk.stats, pk.grains.size(), walls, pk.box);
    std::printf("wrote           %s%s\n", path.c_str(), csv ? (" and " + dir + "/packing.csv").c_str() : "");
  }
  return path;
}

void run_prepare(const PrepareOptions& o) {
  Scene scene = load_scene(o.common.input, o.common.sets);
  apply_threads(o.common, scene);
  const std::string dir = output_dir(o.common, scene, "prepare");
  write_prepared(scene, make_packing(scene, o.from, o.common.quiet, o.allow_material_change), dir, o.csv, false);
}

}  // namespace

std::string stage_prepare(const Scene& scene, const std::string& dir, bool quiet) {
  const io::FolderLock lock(dir, "prepare");  // the command's own, if it took it
  return write_prepared(scene, make_packing(scene, "", quiet), dir, false, quiet);
}

void register_prepare(CLI::App& app) {
  auto opts = std::make_shared<PrepareOptions>();
  auto* cmd = app.add_subcommand(
      "prepare",
      "Prepare a jammed bidisperse packing at the scene's target pressure (gas, compression, "
      "pressure servo, Newton equilibration to packing.force_tolerance x <f>; frictionless, or with the tangential "
      "springs in the equilibrium when packing.friction > 0), freeze the wall layers, and "
      "write <out>/packing.h5 with phi, Z, rattlers, p [N/m], <f> [N] and the max residual force.");
  cmd->add_option("scene", opts->common.input, "scene file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--from", opts->from,
                  "import a packing (CSV '# box Lx=<m> Ly=<m>' + 'x,y,radius[,is_wall]', packing.h5, or a LAMMPS "
                  "data file NAME.data of atom_style sphere, types 1-2 mobile, 3-4 wall grains) instead of preparing one")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--csv", opts->csv, "also export <out>/packing.csv");
  cmd->add_flag("--allow-material-change", opts->allow_material_change,
                "--from a packing.h5 prepared with another material: use the scene's (masses rescaled to its density)");
  add_common_options(cmd, opts->common);
  cmd->footer("Scene keys read: material.*, packing.*, seed, threads.\n" + scene_key_reference());
  cmd->callback([opts] { run_prepare(*opts); });
}

}  // namespace granwave::cli

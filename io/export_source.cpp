#include "io/export_source.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "io/granwave_file.h"
#include "io/packing_io.h"
#include "io/run_file.h"
#include "core/errors.h"

namespace granwave::io {

std::string granwave_file_kind(const std::string& path) {
  const FileKind kind = file_kind(path);
  if (kind == FileKind::packing) return "packing";
  if (kind == FileKind::analysis) return "analysis";
  // RunFile: a run of an earlier layout is refused by name first.
  if (kind == FileKind::run && RunFile(path).has_static()) return "run";
  if (kind == FileKind::run)
    throw InputError(path + ": a run file without its final state (/static): an interrupted or checkpoint file? "
                            "export the complete run.h5");
  throw InputError(path + ": neither a packing.h5 (/grains), a run.h5 (/reference, /static) nor an analysis.h5 (/statics)");
}

ExportSource read_packing_source(const std::string& path) {
  ExportSource s;
  s.path = path;
  PackingContacts c;
  Packing pk = read_packing_h5(path, &c);
  s.grains = std::move(pk.grains);
  s.box = pk.box;
  if (!pk.material) throw InputError(path + ": stores no material (shear_modulus_Pa, poisson_ratio, density_kg_m3)");
  s.material = *pk.material;
  s.ci = std::move(c.i);
  s.cj = std::move(c.j);
  s.fn = std::move(c.fn);
  return s;
}

ExportSource read_run_source(const std::string& path, const Material& material, const RunSpec& run) {
  // Shared with the frame reader, which reads the grain snapshots while the export writes them.
  const auto file = std::make_shared<const RunFile>(path);  // InputError: not a run of this layout
  const RunFile& f = *file;
  ExportSource s;
  s.path = path;
  s.material = material;
  RunReference ref = f.reference();
  const std::size_t n = ref.x.size();
  for (std::size_t a = 0; a < n; ++a) s.grains.add(ref.x[a], ref.y[a], ref.radius[a], material.density, ref.is_wall[a] != 0);
  s.box.lx = f.grid().lx;
  s.box.ly = f.grid().ly;
  // The run's walls are the packing's: y is periodic only when no grain is frozen.
  s.box.periodic_y = true;
  for (auto w : ref.is_wall) s.box.periodic_y = s.box.periodic_y && !w;
  s.ci = std::move(ref.contact_i);
  s.cj = std::move(ref.contact_j);
  s.fn = std::move(ref.fn);
  RunState rs;
  rs.ux = f.static_displacement_x();
  rs.uy = f.static_displacement_y();
  rs.dfn = f.contact_change("dfn");
  rs.dft = f.contact_change("dft");
  const RunAttributes at = f.attributes();
  if (!at.force_grain) throw InputError(path + ": has no root attribute force_grain (a grain index)");
  rs.force_grain = static_cast<int>(*at.force_grain);
  rs.force_x = at.force_x;
  rs.force_y = at.force_y;
  if (!std::isfinite(at.timestep)) throw InputError(path + ": has no root attribute timestep_s");
  rs.timestep = at.timestep;
  rs.spec = run;
  if (f.has_events())
    for (const RunEvent& e : f.events()) rs.steps = std::max(rs.steps, e.step);
  rs.frames.time = f.grain_snapshot_times();
  rs.frames.step = f.grain_snapshot_steps();
  rs.frames.read = [file](std::size_t k) { return file->grain_snapshot(k); };
  s.run = std::move(rs);
  return s;
}

}  // namespace granwave::io

#include "io/export_source.h"

#include <cmath>

#include "io/h5.h"
#include "io/packing_io.h"
#include "sim/errors.h"

namespace granwave::io {

std::string granwave_file_kind(const std::string& path) {
  const auto f = h5::File::open(path);
  if (f.exists("/grains/x")) return "packing";
  if (f.exists("/reference/x") && f.exists("/static/ux")) return "run";
  if (f.exists("/statics/sigma_yy")) return "analysis";
  if (f.exists("/reference/x"))
    throw InputError(path + ": a run file without its final state (/static): an interrupted or checkpoint file? "
                            "export the complete run.h5");
  throw InputError(path + ": neither a packing.h5 (/grains), a run.h5 (/reference, /static) nor an analysis.h5 (/statics)");
}

ExportSource read_packing_source(const std::string& path) {
  ExportSource s;
  s.path = path;
  Packing pk = read_packing_h5(path);
  s.grains = std::move(pk.grains);
  s.box = pk.box;
  if (!pk.material) throw InputError(path + ": stores no material (shear_modulus_Pa, poisson_ratio, density_kg_m3)");
  s.material = *pk.material;
  const auto f = h5::File::open(path);
  s.ci = f.read_ints("/contacts/i");
  s.cj = f.read_ints("/contacts/j");
  s.fn = f.read_doubles("/contacts/fn");
  if (s.cj.size() != s.ci.size() || s.fn.size() != s.ci.size())
    throw InputError(path + ": /contacts/i, j, fn differ in length");
  for (std::size_t c = 0; c < s.ci.size(); ++c)
    if (s.ci[c] < 0 || s.cj[c] < 0 || static_cast<std::size_t>(std::max(s.ci[c], s.cj[c])) >= s.grains.size())
      throw InputError(path + ": /contacts row " + std::to_string(c) + " names a grain that does not exist");
  return s;
}

ExportSource read_run_source(const std::string& path, const Material& material, const RunSpec& run) {
  const auto f = h5::File::open(path);
  ExportSource s;
  s.path = path;
  s.material = material;
  const auto x = f.read_doubles("/reference/x"), y = f.read_doubles("/reference/y");
  const auto r = f.read_doubles("/reference/radius");
  const auto wall = f.read_bytes("/reference/is_wall");
  const std::size_t n = x.size();
  if (y.size() != n || r.size() != n || wall.size() != n)
    throw InputError(path + ": /reference datasets differ in length");
  for (std::size_t a = 0; a < n; ++a) s.grains.add(x[a], y[a], r[a], material.density, wall[a] != 0);
  const auto box = f.read_doubles("/box");
  if (box.size() != 2 || !(box[0] > 0) || !(box[1] > 0)) throw InputError(path + ": /box must hold [Lx, Ly] > 0 [m]");
  s.box.lx = box[0];
  s.box.ly = box[1];
  // The run's walls are the packing's: y is periodic only when no grain is frozen.
  s.box.periodic_y = true;
  for (auto w : wall) s.box.periodic_y = s.box.periodic_y && !w;
  s.ci = f.read_ints("/reference/contact_i");
  s.cj = f.read_ints("/reference/contact_j");
  s.fn = f.read_doubles("/reference/fn");
  RunState rs;
  rs.ux = f.read_doubles("/static/ux");
  rs.uy = f.read_doubles("/static/uy");
  rs.dfn = f.read_doubles("/static/dfn");
  rs.dft = f.read_doubles("/static/dft");
  if (s.cj.size() != s.ci.size() || s.fn.size() != s.ci.size() || rs.dfn.size() != s.ci.size() ||
      rs.dft.size() != s.ci.size())
    throw InputError(path + ": /reference/contact_i, contact_j, fn and /static/dfn, dft differ in length");
  if (rs.ux.size() != n || rs.uy.size() != n) throw InputError(path + ": /static/ux, uy do not match /reference");
  // Attributes with their unit suffix; files before that had the bare names.
  auto attr = [&](const std::string& name, const std::string& old) {
    if (f.has_attr("/", name)) return f.read_attr_double("/", name);
    if (f.has_attr("/", old)) return f.read_attr_double("/", old);
    throw InputError(path + ": has no root attribute " + name);
  };
  rs.force_grain = static_cast<int>(f.read_attr_integer("/", "force_grain", 0, static_cast<long>(n) - 1));
  rs.force_x = attr("force_x_N", "force_x");
  rs.force_y = attr("force_y_N", "force_y");
  rs.timestep = attr("timestep_s", "timestep");
  rs.spec = run;
  if (f.exists("/events/step")) {
    const auto step = f.read_doubles("/events/step");
    for (double v : step) rs.steps = std::max(rs.steps, static_cast<long>(v));
  }
  s.run = std::move(rs);
  return s;
}

}  // namespace granwave::io

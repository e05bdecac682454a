#include "io/elastic_file.h"

#include "core/errors.h"
#include "granwave_version.h"
#include "io/h5.h"

namespace granwave::io {

void write_elastic(const std::string& path, const ElasticField& e) {
  h5::File f = h5::File::create(path);
  const std::size_t nd = e.depth.size(), nx = e.x.size();
  f.write("/x", e.x, "l", "horizontal position from the force (periodic, period = width)");
  f.write("/d", e.depth, "l", "depth below the force, d = -y (negative above the force)");
  const std::string per = "sigma * l / f (per unit applied force), compression positive; rows are depths d, columns x";
  f.write_matrix("/sigma_xx", e.sigma_xx, nd, nx, "1", "elastic sigma_xx " + per);
  f.write_matrix("/sigma_yy", e.sigma_yy, nd, nx, "1", "elastic sigma_yy " + per);
  f.write_matrix("/sigma_xy", e.sigma_xy, nd, nx, "1", "elastic sigma_xy " + per);
  f.attach_scale("/d", {"/sigma_xx", "/sigma_yy", "/sigma_xy"}, 0);
  f.attach_scale("/x", {"/sigma_xx", "/sigma_yy", "/sigma_xy"}, 1);
  f.attr("/", "description",
         std::string("granwave elastic: linear isotropic plane-strain elasticity, periodic in x, exact per "
                     "Fourier mode; response to a downward unit force spread as a Gaussian of standard "
                     "deviation load_width"));
  f.attr("/", "parameters", e.parameters);
  f.attr("/", "problem", e.problem);
  f.attr("/", "walls", e.walls);
  f.attr("/", "height", e.height);
  f.attr("/", "width", e.width);
  f.attr("/", "nu", e.nu);
  f.attr("/", "load_width", e.load_width);
  f.attr("/", "force_height", e.force_height);
  f.attr("/", "modes", e.modes);
  f.attr("/", "length_unit", std::string("l (coarse-graining cell side)"));
  f.attr("/", "position_frame", std::string("x [l] from the point of application of the force, periodic with period width; "
                                            "d = -y [l] the depth below the force, y upward"));
  f.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  f.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  f.commit();
}

ElasticField read_elastic(const std::string& path) {
  const h5::File f = h5::File::open(path);
  ElasticField e;
  e.x = f.read_doubles("/x");
  e.depth = f.read_doubles("/d");
  e.sigma_xx = f.read_doubles("/sigma_xx");
  e.sigma_yy = f.read_doubles("/sigma_yy");
  e.sigma_xy = f.read_doubles("/sigma_xy");
  for (const auto* v : {&e.sigma_xx, &e.sigma_yy, &e.sigma_xy})
    if (v->size() != e.depth.size() * e.x.size())
      throw InputError(path + ": /sigma_* must hold " + std::to_string(e.depth.size()) + " depths x " +
                       std::to_string(e.x.size()) + " points");
  e.parameters = f.read_attr_string("/", "parameters");
  e.problem = f.read_attr_string("/", "problem");
  e.walls = f.read_attr_string("/", "walls");
  e.height = f.read_attr_double("/", "height");
  e.width = f.read_attr_double("/", "width");
  e.nu = f.read_attr_double("/", "nu");
  e.load_width = f.read_attr_double("/", "load_width");
  e.force_height = f.read_attr_double("/", "force_height");
  e.modes = f.read_attr_integer("/", "modes", 0, 1L << 40);
  return e;
}

}  // namespace granwave::io

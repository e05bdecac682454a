// `granwave elastic`: the elastic reference stress field of a point force (DESIGN §4), written
// as DIR/elastic.csv and DIR/elastic.h5 in units of the coarse-graining cell l.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/elastic.h"
#include "cli/commands.h"
#include "granwave_version.h"
#include "sim/errors.h"

namespace granwave::cli {
namespace {

namespace fs = std::filesystem;
namespace elastic = analysis::elastic;
using elastic::ElasticProblem;

/// Every flag's value; defaults here are the only ones (help text shows them).
struct ElasticOptions {
  std::string problem = "layer";
  std::string walls = "rough";
  double height = 0;             // [l]
  double width = 0;              // [l]
  double nu = 0.28;              // [-]
  double load_width = 0.5;       // [l]
  double force_height = -1;      // [l], strip only; < 0 → H/2
  double step = 0.5;             // [l]
  int modes = 0;                 // 0 → automatic
  std::string out = "outputs/elastic";
};

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// Checks every value, naming the flag; returns the problem to solve.
ElasticProblem resolve(const ElasticOptions& o, bool force_height_given) {
  auto fail = [](const std::string& msg) { throw InputError(msg); };
  ElasticProblem p;
  p.kind = o.problem == "strip" ? ElasticProblem::Kind::Strip : ElasticProblem::Kind::Layer;
  p.walls = o.walls == "smooth" ? ElasticProblem::Walls::Smooth : ElasticProblem::Walls::Rough;
  if (!(std::isfinite(o.height) && o.height > 0)) fail("--height must be > 0 (in l), got " + fmt(o.height));
  if (o.height < 1) fail("--height must be at least 1 l so that an integer depth lies inside, got " + fmt(o.height));
  if (!(std::isfinite(o.width) && o.width > 0)) fail("--width must be > 0 (in l), got " + fmt(o.width));
  if (!(o.nu > -1 && o.nu < 0.5)) fail("--nu must satisfy -1 < nu < 0.5, got " + fmt(o.nu));
  if (!(std::isfinite(o.load_width) && o.load_width >= 0))
    fail("--load-width must be >= 0 (in l; 0 = a point force), got " + fmt(o.load_width));
  if (o.modes < 0) fail("--modes must be >= 0 (0 = automatic), got " + std::to_string(o.modes));
  if (!(std::isfinite(o.step) && o.step > 0 && o.step <= o.width))
    fail("--step must satisfy 0 < step <= width (in l), got " + fmt(o.step));
  if (force_height_given) {
    if (p.kind != ElasticProblem::Kind::Strip) fail("--force-height applies to --problem strip only");
    if (!(o.force_height > 0 && o.force_height < o.height))
      fail("--force-height must lie strictly between the walls, 0 < h < " + fmt(o.height) + ", got " +
           fmt(o.force_height));
  }
  p.height = o.height;
  p.width = o.width;
  p.nu = o.nu;
  p.load_width = o.load_width;
  p.force_height = force_height_given ? o.force_height : -1;
  p.modes = o.modes;
  p.validate();
  return p;
}

/// Integer depths inside the body: layer d = 1..H; strip top wall … bottom wall without 0.
std::vector<double> integer_depths(const ElasticProblem& p) {
  std::vector<double> d;
  const double eps = 1e-9 * p.height;
  for (long i = long(std::ceil(p.min_depth() - eps)); i <= long(std::floor(p.max_depth() + eps)); ++i)
    if (i != 0) d.push_back(double(i));
  return d;
}

std::string describe(const ElasticProblem& p, const std::string& problem, const std::string& walls) {
  std::ostringstream s;
  s << "problem=" << problem << " walls=" << walls << " height=" << fmt(p.height) << " l width=" << fmt(p.width)
    << " l nu=" << fmt(p.nu) << " load_width=" << fmt(p.load_width) << " l";
  if (p.kind == ElasticProblem::Kind::Strip) s << " force_height=" << fmt(p.resolved_force_height()) << " l";
  return s.str();
}

void write_csv(const fs::path& path, const elastic::StressProfile& r, const std::string& params) {
  std::ofstream f(path);
  if (!f) throw IoError(path.string() + ": cannot create file: " + std::strerror(errno));
  f << "# granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ") elastic reference, plane strain: " << params
    << " modes=" << r.modes
    << "; x and d (depth below the force, negative above) in l, stresses per unit applied force in 1/l,"
       " compression positive\n";
  f << "x,d,sigma_xx,sigma_yy,sigma_xy\n";
  char line[160];
  for (std::size_t i = 0; i < r.depth.size(); ++i)
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      const std::size_t k = r.index(i, j);
      std::snprintf(line, sizeof line, "%.10g,%.10g,%.12g,%.12g,%.12g\n", r.x[j], r.depth[i], r.sigma_xx[k],
                    r.sigma_yy[k], r.sigma_xy[k]);
      f << line;
    }
  f.close();
  if (!f) throw IoError(path.string() + ": write failed: " + std::strerror(errno));
}

// --- HDF5 (C API): small helpers that throw on failure ---------------------------------------

void check(herr_t status, const std::string& what) {
  if (status < 0) throw IoError("HDF5: cannot " + what);
}

void string_attribute(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);  // room for the terminating null
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = attr < 0 ? -1 : H5Awrite(attr, type, value.c_str());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  check(st, std::string("write attribute ") + name);
}

void number_attribute(hid_t obj, const char* name, double value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = attr < 0 ? -1 : H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  check(st, std::string("write attribute ") + name);
}

void integer_attribute(hid_t obj, const char* name, int value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = attr < 0 ? -1 : H5Awrite(attr, H5T_NATIVE_INT, &value);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  check(st, std::string("write attribute ") + name);
}

void dataset(hid_t file, const char* name, const std::vector<double>& data, std::vector<hsize_t> dims,
             const std::string& units, const std::string& description) {
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t set = H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = set < 0 ? -1 : H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  if (st >= 0) {
    string_attribute(set, "unit", units);
    string_attribute(set, "description", description);
  }
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  check(st, std::string("write dataset ") + name);
}

void write_h5(const fs::path& path, const elastic::StressProfile& r, const ElasticProblem& p,
              const std::string& problem, const std::string& walls, const std::string& params) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw IoError(path.string() + ": cannot create file");
  try {
    const hsize_t nd = r.depth.size(), nx = r.x.size();
    dataset(file, "x", r.x, {nx}, "l", "horizontal position from the force (periodic, period = width)");
    dataset(file, "d", r.depth, {nd}, "l", "depth below the force, d = -y (negative above the force)");
    const std::string per = "per unit applied force, compression positive; rows are depths d, columns x";
    dataset(file, "sigma_xx", r.sigma_xx, {nd, nx}, "1/l", "elastic sigma_xx " + per);
    dataset(file, "sigma_yy", r.sigma_yy, {nd, nx}, "1/l", "elastic sigma_yy " + per);
    dataset(file, "sigma_xy", r.sigma_xy, {nd, nx}, "1/l", "elastic sigma_xy " + per);
    string_attribute(file, "description",
                     "granwave elastic: linear isotropic plane-strain elasticity, periodic in x, exact per "
                     "Fourier mode; response to a downward unit force spread as a Gaussian of standard "
                     "deviation load_width");
    string_attribute(file, "parameters", params + " modes=" + std::to_string(r.modes));
    string_attribute(file, "problem", problem);
    string_attribute(file, "walls", walls);
    number_attribute(file, "height", p.height);
    number_attribute(file, "width", p.width);
    number_attribute(file, "nu", p.nu);
    number_attribute(file, "load_width", p.load_width);
    number_attribute(file, "force_height", p.resolved_force_height());
    integer_attribute(file, "modes", r.modes);
    string_attribute(file, "length_unit", "l (coarse-graining cell side)");
    string_attribute(file, "granwave_version", GRANWAVE_VERSION);
    string_attribute(file, "git_hash", GRANWAVE_GIT_HASH);
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  check(H5Fclose(file), "close " + path.string());
}

/// Writes next to the final name, then renames, so a partial file never looks complete.
template <class Write>
void write_atomically(const fs::path& path, Write write) {
  fs::path tmp = path;
  tmp += ".tmp";
  try {
    write(tmp);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void run(const ElasticOptions& o, bool force_height_given) {
  const ElasticProblem p = resolve(o, force_height_given);
  const std::vector<double> depths = integer_depths(p);
  if (depths.empty()) throw InputError("--height: no integer depth lies inside the body");
  const std::vector<double> x = elastic::grid(p.width, o.step);
  const elastic::StressProfile r = elastic::solve(p, x, depths);
  const std::string params = describe(p, o.problem, o.walls);

  const fs::path dir(o.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--out: cannot create directory " + dir.string() + ": " + ec.message());
  write_atomically(dir / "elastic.csv", [&](const fs::path& t) { write_csv(t, r, params); });
  write_atomically(dir / "elastic.h5", [&](const fs::path& t) { write_h5(t, r, p, o.problem, o.walls, params); });

  // Summary: FWHM/d at the deepest (up to three) depths below the force, and the least-squares
  // slope of W = a·d through them.
  std::ostringstream s;
  s.precision(4);
  double wd = 0, dd = 0;
  int shown = 0;
  std::string list;
  for (std::size_t i = depths.size(); i-- > 0 && shown < 3;) {
    if (depths[i] <= 0) break;
    const double w = elastic::fwhm(x, r.row(r.sigma_yy, i));
    std::ostringstream one;
    one.precision(4);
    one << "d=" << depths[i] << ":" << w / depths[i];
    list = one.str() + (list.empty() ? "" : " ") + list;
    if (std::isfinite(w)) {
      wd += w * depths[i];
      dd += depths[i] * depths[i];
    }
    ++shown;
  }
  s << "elastic " << o.problem << " (" << o.walls << " walls, H=" << p.height << " l, Lx=" << p.width
    << " l, nu=" << p.nu << ", s=" << p.load_width << " l, " << r.modes << " modes): FWHM/d [-] " << list
    << ", slope W/d=" << (dd > 0 ? wd / dd : std::nan(""))
    << (list.find("nan") != std::string::npos ? " (nan: sigma_yy stays above half its peak across the period)" : "")
    << "; " << depths.size() << " depths x " << x.size()
    << " points (step " << o.step << " l), stresses per unit force in 1/l -> " << (dir / "elastic.csv").string()
    << ", " << (dir / "elastic.h5").string();
  std::printf("%s\n", s.str().c_str());
}

}  // namespace

void register_elastic(CLI::App& app) {
  auto o = std::make_shared<ElasticOptions>();
  auto* cmd = app.add_subcommand(
      "elastic",
      "Elastic reference for the Green function: stress under a downward unit point force in a periodic\n"
      "plane-strain layer or strip (exact per Fourier mode), written as DIR/elastic.csv and DIR/elastic.h5");
  cmd->footer(
      "Lengths in units of the coarse-graining cell l; stresses per unit applied force in 1/l, compression\n"
      "positive; d = depth below the force (negative above). The load is a normalised Gaussian of standard\n"
      "deviation --load-width (0: a point force, Flamant's load). Output grid: x = -width/2 ... width/2 in steps of --step at every integer\n"
      "depth (layer: d = 1..H; strip: top wall ... bottom wall, d = 0 excluded).\n"
      "Example (paper's L = 40 l box): granwave elastic --problem layer --height 20 --width 40 --out out/el");
  cmd->add_option("--problem", o->problem,
                  "layer: between the load plane and one wall at depth H (the paper's problem);\n"
                  "strip: the whole strip of height H with the force inside it")
      ->check(CLI::IsMember({"layer", "strip"}))
      ->capture_default_str();
  cmd->add_option("--walls", o->walls, "rough: clamped, u = 0; smooth: sigma_xy = 0 and u_y = 0")
      ->check(CLI::IsMember({"rough", "smooth"}))
      ->capture_default_str();
  cmd->add_option("--height", o->height, "H [l]: layer: force to wall; strip: wall to wall")->required();
  cmd->add_option("--width", o->width, "Lx [l]: period in x")->required();
  cmd->add_option("--nu", o->nu, "Poisson ratio, -1 < nu < 0.5 (paper: effective nu_e = 0.28)")
      ->capture_default_str();
  cmd->add_option("--load-width", o->load_width, "s [l]: standard deviation of the Gaussian load; 0 = a point force")
      ->capture_default_str();
  auto* fh = cmd->add_option("--force-height", o->force_height,
                             "strip only: height of the force above the bottom wall [l] (default H/2)");
  cmd->add_option("--step", o->step, "grid step in x [l]")->capture_default_str();
  cmd->add_option("--modes", o->modes, "Fourier modes kept; 0 = automatic (dropped terms < 1e-16)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->callback([o, fh] { run(*o, fh->count() > 0); });
}

}  // namespace granwave::cli

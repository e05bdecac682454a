// `granwave elastic`: the elastic reference stress field of a point force (DESIGN §4), written
// as DIR/elastic.csv and DIR/elastic.h5 in units of the coarse-graining cell l.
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
#include "cli/common.h"
#include "granwave_version.h"
#include "io/elastic_file.h"
#include "io/text_file.h"
#include "core/errors.h"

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
  double nu = 0.28;              // [1]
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

/// The largest grid elastic makes: 1e7 points are ~0.24 GB of stresses in memory and ~0.6 GB of
/// CSV; the paper's largest box (L = 120 l, H = 60 l, step 0.5 l) is 1.4e4.
constexpr double kMaxGridPoints = 1e7;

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
  // The grid is every integer depth times width/step + 1 points, three stresses each, kept in
  // memory and written twice (CSV ~60 bytes a point): its size is known before any work, so a
  // grid that would not fit (or whose depth count overflows an integer) is refused here.
  const double depth_count = std::floor(o.height), point_count = std::floor(o.width / o.step) + 1;
  if (depth_count > kMaxGridPoints)
    fail("--height " + fmt(o.height) + " l means " + fmt(depth_count) + " integer depths, more than the " +
         fmt(kMaxGridPoints) + " grid points elastic writes; lower --height");
  if (point_count > kMaxGridPoints)
    fail("--width " + fmt(o.width) + " l / --step " + fmt(o.step) + " l means " + fmt(point_count) +
         " points in x, more than the " + fmt(kMaxGridPoints) + " grid points elastic writes; lower --width or raise --step");
  if (depth_count * point_count > kMaxGridPoints)
    fail("--height " + fmt(o.height) + " l with --width " + fmt(o.width) + " l / --step " + fmt(o.step) + " l is " +
         fmt(depth_count) + " depths x " + fmt(point_count) + " points = " + fmt(depth_count * point_count) +
         " grid points (~" + fmt(std::ceil(depth_count * point_count * 84e-9)) + " GB in memory and files), more "
         "than the " + fmt(kMaxGridPoints) + " elastic writes; lower --height or --width, or raise --step");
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
  io::TextFile f(path.string());
  f.printf("# granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH ") elastic reference, plane strain: %s modes=%d"
           "; x and d (depth below the force, negative above) in l, stresses per unit applied force sigma*l/f [1],"
           " compression positive\nx,d,sigma_xx,sigma_yy,sigma_xy\n",
           params.c_str(), r.modes);
  for (std::size_t i = 0; i < r.depth.size(); ++i)
    for (std::size_t j = 0; j < r.x.size(); ++j) {
      const std::size_t k = r.index(i, j);
      f.printf("%.10g,%.10g,%.12g,%.12g,%.12g\n", r.x[j], r.depth[i], r.sigma_xx[k], r.sigma_yy[k], r.sigma_xy[k]);
    }
  f.commit();
}

void run(const ElasticOptions& o, bool force_height_given) {
  const ElasticProblem p = resolve(o, force_height_given);
  check_out_folder(o.out, "--out " + o.out, false);  // before the solve
  const std::vector<double> depths = integer_depths(p);
  if (depths.empty()) throw InputError("--height: no integer depth lies inside the body");
  const std::vector<double> x = elastic::grid(p.width, o.step);
  const elastic::StressProfile r = elastic::solve(p, x, depths);
  const std::string params = describe(p, o.problem, o.walls);

  const fs::path dir(o.out);
  check_out_folder(o.out, "--out " + o.out);
  // Each under a temporary name until complete.
  write_csv(dir / "elastic.csv", r, params);
  io::write_elastic((dir / "elastic.h5").string(),
                    {r.x, r.depth, r.sigma_xx, r.sigma_yy, r.sigma_xy, params + " modes=" + std::to_string(r.modes),
                     o.problem, o.walls, p.height, p.width, p.nu, p.load_width, p.resolved_force_height(), long(r.modes)});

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
    << " l, nu=" << p.nu << ", s=" << p.load_width << " l, " << r.modes << " modes): FWHM/d " << list
    << ", slope W/d=" << (dd > 0 ? wd / dd : std::nan(""))
    << (list.find("nan") != std::string::npos ? " (nan: sigma_yy stays above half its peak across the period)" : "")
    << "; " << depths.size() << " depths x " << x.size()
    << " points (step " << o.step << " l), stresses per unit force sigma*l/f [1] -> " << (dir / "elastic.csv").string()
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
      "Lengths in units of the coarse-graining cell l; stresses per unit applied force, σ·l/f [1] (dimensionless),\n"
      "compression positive; d = depth below the force (negative above). The load is a normalised Gaussian of standard\n"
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

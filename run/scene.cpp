#include "run/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <toml++/toml.h>
#include <utility>
#include <variant>

#include "core/errors.h"

namespace granwave {

namespace {

/// One declaration holds a key's name, where it lives, its unit, range and help (STYLE).
struct Key {
  std::string name;  // dotted path, e.g. "packing.pressure"
  std::variant<double*, int*, bool*, std::string*, std::uint64_t*, RunMethod*> target;
  std::string unit;  // SI; "1" for a dimensionless number, "–" for a name, choice or flag
  std::string help;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
};

/// The words of key run.method, in the order of the message that lists them.
constexpr std::pair<const char*, RunMethod> run_methods[] = {
    {"dynamic", RunMethod::dynamic}, {"static", RunMethod::static_solve}, {"hybrid", RunMethod::hybrid},
    {"linear", RunMethod::linear}};

std::vector<Key> keys_of(Scene& s) {
  auto pos = [](Key k) {
    k.min = 0.0;
    k.min_exclusive = true;
    return k;
  };
  auto nonneg = [](Key k) {
    k.min = 0.0;
    return k;
  };
  auto range = [](Key k, double lo, double hi) {
    k.min = lo;
    k.max = hi;
    return k;
  };
  auto open_range = [&](Key k, double lo, double hi) {
    k = range(k, lo, hi);
    k.min_exclusive = k.max_exclusive = true;
    return k;
  };
  return {
      {"name", &s.name, "–", "scene name; outputs go to outputs/<name>/"},
      {"seed", &s.seed, "1", "random seed of the packing"},
      nonneg({"threads", &s.threads, "1", "OpenMP threads, 0 = all cores; at most 4 x the cores"}),
      range({"material.shear_modulus", &s.material.shear_modulus, "Pa",
             "shear modulus G of the grains (1e3: soft gels, to 1e13: beyond diamond)"},
            1e3, 1e13),
      range({"material.poisson_ratio", &s.material.poisson_ratio, "1", "Poisson ratio of the grains"}, -1.0, 0.5),
      range({"material.density", &s.material.density, "kg/m^3", "grain density (1: aerogels, to 1e5: beyond osmium)"},
            1.0, 1e5),
      range({"packing.n_grains", &s.packing.n_grains, "1",
             "number of grains N of the periodic cell; >= 8 so the cell exceeds 4 R (a grain must not reach two "
             "images of one neighbour)"},
            8, 1e8),
      range({"packing.radius_small", &s.packing.radius_small, "m", "radius of the small grains (1 nm to 1 m)"}, 1e-9, 1.0),
      range({"packing.radius_large", &s.packing.radius_large, "m", "radius of the large grains (1 nm to 1 m)"}, 1e-9, 1.0),
      pos({"packing.aspect", &s.packing.aspect, "1", "height / width of the periodic cell"}),
      pos({"packing.pressure", &s.packing.pressure, "N/m", "target 2D pressure"}),
      range({"packing.pressure_tolerance", &s.packing.pressure_tolerance, "1", "relative pressure tolerance"}, 1e-12, 0.5),
      range({"packing.force_tolerance", &s.packing.force_tolerance, "1", "max residual force / <f> to reach"}, 1e-16, 1.0),
      range({"packing.gas_fraction", &s.packing.gas_fraction, "1", "packing fraction of the initial gas"}, 0.01, 0.5),
      range({"packing.start_fraction", &s.packing.start_fraction, "1", "packing fraction of the first compression"}, 0.1, 0.95),
      range({"packing.fraction_step", &s.packing.fraction_step, "1", "compression step while unjammed"}, 1e-5, 0.1),
      range({"packing.tile_x", &s.packing.tile_x, "1", "copies of the periodic cell along x"}, 1, 100),
      range({"packing.tile_y", &s.packing.tile_y, "1", "copies of the periodic cell along y"}, 1, 100),
      nonneg({"packing.wall_thickness", &s.packing.wall_thickness, "m", "frozen wall layer thickness, 0 = 2 R_large"}),
      {"packing.walls", &s.packing.walls, "–", "freeze top and bottom layers into rough walls"},
      range({"packing.rattler_min_contacts", &s.packing.rattler_min_contacts, "1", "fewer contacts make a rattler"}, 0, 6),
      range({"packing.max_outer_iterations", &s.packing.max_outer_iterations, "1", "pressure-servo iterations"}, 1, 10000),
      range({"packing.friction", &s.packing.friction, "1",
             "mu_prep: friction during the compression, 0 = frictionless (paper); 1e6 = no sliding (mu -> inf)"},
            0.0, 1e6),
      {"packing.protocol", &s.packing.protocol, "–",
       "quench (the gas compressed at once to packing.start_fraction and relaxed) or shake (then each grain kicked "
       "at random packing.shake_cycles times, each kick relaxed and kept if the pressure fell: granwave's own "
       "design, not the paper's, whose shaking is its frictionless compression); then both the servo and Newton to "
       "packing.pressure"},
      range({"packing.shake_amplitude", &s.packing.shake_amplitude, "1",
             "shake: largest random kick of a grain, over packing.radius_small"}, 1e-6, 2.0),
      range({"packing.shake_cycles", &s.packing.shake_cycles, "1", "shake: random kicks, each relaxed with FIRE"}, 1, 100000),
      {"run.method", &s.run.method, "–",
       "dynamic (transient to equilibrium), static (direct solve K u = f), hybrid (the transient until "
       "run.record_time or the reflected events, then the final state by the solve if the transient stayed "
       "linear) or linear (the linearised dynamics M u'' = f - K u - damping, K fixed, recorded the same way "
       "until run.record_time, the reflected events or rest, then the final state by the solve)"},
      nonneg({"run.record_time", &s.run.record_time, "s",
              "hybrid, linear: transient recorded up to this time, 0 = until every probe has its B' event (or, at a "
              "probe whose reflected front A' never comes, the expected reflection time t_A + 4 x 2w/c)"}),
      range({"run.friction", &s.run.friction, "1", "friction coefficient mu_f during the run; 1e6 = no sliding"}, 0.0, 1e6),
      nonneg({"run.timestep", &s.run.timestep, "s", "timestep, 0 = derived from run.dt_safety"}),
      range({"run.dt_safety", &s.run.dt_safety, "1", "dt x (network frequency bound) / 2pi; Verlet stable below 1/pi"}, 1e-4, 0.3),
      nonneg({"run.damping", &s.run.damping, "1/s", "global viscous damping on translation"}),
      nonneg({"run.damping_rot", &s.run.damping_rot, "1/s", "global viscous damping on rotation"}),
      range({"run.normal_dashpot", &s.run.normal_dashpot, "1", "contact dashpot, fraction of critical"}, 0.0, 1.0),
      // Beyond 1e3 <f> the grain is shot through the packing in a few steps, and the run crawls
      // through ever larger pair lists and stress cells before any check can see it.
      range({"run.force_amplitude", &s.run.force_amplitude, "1",
              "point force f / <f> (row source: each grain's, before its profile)"}, 0.0, 1e3),
      range({"run.force_angle", &s.run.force_angle, "deg", "direction of the force from +x (-90 = down)"}, -360, 360),
      range({"run.force_grain", &s.run.force_grain, "1", "grain index, -1 = nearest the centre"}, -1, 1e9),
      {"run.source", &s.run.source, "–",
       "point (the force on the force grain) or row (on every mobile non-rattler grain with |y - y_row| < l/2, "
       "each force_amplitude x <f> times the profile of run.source_mode)"},
      {"run.source_row", &s.run.source_row, "l",
       "row source: the row's height above the force grain (run.force_grain), 0 = through it"},
      range({"run.source_mode", &s.run.source_mode, "1",
             "row source: m of the profile cos(2 pi m (x - x_force) / L_x) along x, 0 = uniform"},
            0, 1e6),
      {"run.source_pulse", &s.run.source_pulse, "–",
       "step (the force on from t = 0) or ricker (a Ricker wavelet of centre frequency run.source_frequency, "
       "peak at t = 1.5 / f_c; dynamic method only)"},
      nonneg({"run.source_frequency", &s.run.source_frequency, "Hz", "ricker pulse: centre frequency f_c"}),
      pos({"run.max_time", &s.run.max_time, "s", "simulated time limit"}),
      pos({"run.kinetic_tolerance", &s.run.kinetic_tolerance, "1", "equilibrium: kinetic energy / its maximum in the run"}),
      pos({"run.residual_tolerance", &s.run.residual_tolerance, "1", "equilibrium: max residual response force / f"}),
      nonneg({"run.checkpoint_every", &s.run.checkpoint_every, "s", "wall time between checkpoints for --resume, 0 = none"}),
      pos({"probes.cell", &s.probes.cell, "m", "coarse-graining cell side l"}),
      {"probes.positions", &s.probes.positions, "l", "probe cells 'x,y;x,y' in units of l from the force"},
      range({"probes.every", &s.probes.every, "1", "sample probes every k steps"}, 1, 1e9),
      range({"probes.snapshot_every", &s.probes.snapshot_every, "1", "field snapshot every m steps, 0 = none"}, 0, 1e9),
      range({"probes.grain_snapshot_every", &s.probes.grain_snapshot_every, "1",
             "every grain's position, u, velocity and force change with every k-th field snapshot, 0 = none"}, 0, 1e9),
      pos({"probes.snapshot_until", &s.probes.snapshot_until, "s", "no snapshots after this time"}),
      range({"probes.wave_every", &s.probes.wave_every, "1",
             "wave field (the mobile grains' mean u and v on x-bins and depth bands of l, run.h5 /wavefield) "
             "every k steps, 0 = none"}, 0, 1e9),
      pos({"probes.wave_until", &s.probes.wave_until, "s", "no wave field samples after this time"}),
      range({"probes.wave_bins", &s.probes.wave_bins, "1",
             "wave field bins along x, 0 = L_x over the mean grain diameter; at most L_x / the smallest grain radius"},
            0, 1e9),
      range({"events.arrival_fraction", &s.events.arrival_fraction, "1", "front arrival: fraction of the peak"}, 1e-6, 0.999),
      pos({"events.noise_factor", &s.events.noise_factor, "1", "threshold in noise standard deviations"}),
      pos({"events.threshold", &s.events.threshold, "1", "smallest front deviation, fraction of f/l"}),
      pos({"events.peak_window", &s.events.peak_window, "s", "a maximum must stand this long"}),
      nonneg({"events.settle_window", &s.events.settle_window, "s", "skipped after a maximum"}),
      nonneg({"events.smooth_window", &s.events.smooth_window, "s", "moving mean for B, B' and the rise"}),
      range({"events.rise_fraction", &s.events.rise_fraction, "1", "reflected rise / (peak - minimum)"}, 1e-6, 1.0),
      range({"events.arrival_tolerance", &s.events.arrival_tolerance, "1", "early margin on expected arrivals"}, 0.0, 0.999),
      open_range({"analysis.elastic_nu", &s.analysis.elastic_nu, "1", "Poisson ratio of the elastic reference"}, -1.0,
                 0.5),
      range({"analysis.realizations", &s.analysis.realizations, "1", "realisations for granwave green"}, 1, 100000),
      range({"render.width", &s.render.width, "px", "image width"}, 16, 16384),
      range({"render.height", &s.render.height, "px", "image height"}, 16, 16384),
      range({"render.percentile", &s.render.percentile, "%", "robust colour-scale percentile"}, 1.0, 100.0),
  };
}

std::string where(const std::string& origin, const toml::source_region& src) {
  std::ostringstream o;
  o << origin;
  if (src.begin.line) o << ":" << src.begin.line;
  return o.str();
}

void assign(const Key& k, const toml::node& node, const std::string& at) {
  auto fail = [&](const std::string& why) { throw InputError(at + ": key '" + k.name + "': " + why); };
  auto check_range = [&](double v) {
    if (!std::isfinite(v)) fail("must be finite");
    if (v < k.min || (k.min_exclusive && v == k.min) || v > k.max || (k.max_exclusive && v == k.max)) {
      std::ostringstream o;
      o << v << " is out of range: must be " << (k.min_exclusive ? "> " : ">= ") << k.min;
      if (std::isfinite(k.max)) o << (k.max_exclusive ? " and < " : " and <= ") << k.max;
      if (k.unit != "–") o << " [" << k.unit << "]";
      fail(o.str());
    }
  };
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          if (auto v = node.value_exact<double>()) {
            check_range(*v);
            *p = *v;
          } else if (auto i = node.value_exact<int64_t>()) {
            check_range(static_cast<double>(*i));
            *p = static_cast<double>(*i);
          } else {
            fail("expected a number [" + k.unit + "]");
          }
        } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
          auto i = node.value_exact<int64_t>();
          if (!i) fail("expected an integer");
          if constexpr (std::is_same_v<T, std::uint64_t>) {
            if (*i < 0) fail("must be >= 0");
          } else {
            check_range(static_cast<double>(*i));
          }
          *p = static_cast<T>(*i);
        } else if constexpr (std::is_same_v<T, bool>) {
          auto b = node.value_exact<bool>();
          if (!b) fail("expected true or false");
          *p = *b;
        } else if constexpr (std::is_same_v<T, RunMethod>) {
          auto s = node.value_exact<std::string>();
          if (!s) fail("expected a string");
          const auto* m = std::find_if(std::begin(run_methods), std::end(run_methods),
                                       [&](const auto& w) { return *s == w.first; });
          if (m == std::end(run_methods))
            throw InputError(at + ": key '" + k.name + "' must be \"dynamic\", \"static\", \"hybrid\" or \"linear\", got \"" +
                             *s + "\"");
          *p = m->second;
        } else {
          auto s = node.value_exact<std::string>();
          if (!s) fail("expected a string");
          *p = *s;
        }
      },
      k.target);
}

// "; did you mean 'run.damping'?" for the nearest key within 3 edits (Levenshtein), else "".
std::string did_you_mean(const std::string& key, const std::vector<Key>& keys) {
  const Key* best = nullptr;
  std::size_t best_d = 4;
  for (const auto& k : keys) {
    const std::string& c = k.name;
    std::vector<std::size_t> row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (key[i - 1] == c[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[c.size()] < best_d) best_d = row[c.size()], best = &k;
  }
  return best ? "; did you mean '" + best->name + "'?" : "";
}

void walk(const toml::table& t, const std::string& prefix, std::vector<Key>& keys, const std::string& origin,
          std::set<std::string>& seen) {
  for (auto&& [name, node] : t) {
    const std::string full = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (auto* sub = node.as_table()) {
      bool is_section = false;
      for (const auto& k : keys) is_section |= k.name.rfind(full + ".", 0) == 0;
      if (!is_section) throw InputError(where(origin, node.source()) + ": unknown section '" + full + "'");
      walk(*sub, full, keys, origin, seen);
      continue;
    }
    const Key* k = nullptr;
    for (const auto& c : keys)
      if (c.name == full) k = &c;
    if (!k) throw InputError(where(origin, node.source()) + ": unknown key '" + full + "'" + did_you_mean(full, keys));
    assign(*k, node, where(origin, node.source()));
    seen.insert(full);
  }
}

void validate(const Scene& s, const std::string& origin) {
  auto bad = [&](const std::string& m) { throw InputError(origin + ": " + m); };
  if (s.packing.radius_small > s.packing.radius_large)
    bad("key 'packing.radius_small' must not exceed 'packing.radius_large'");
  // Both radii come from a bidisperse mixture: a ratio past 10 (an imported packing's radii must
  // lie within 0.1 .. 10 x their median) makes cells of the small grains' size hold the large
  // ones, and the preparation runs for long before it fails.
  if (s.packing.radius_large > 10.0 * s.packing.radius_small) {
    std::ostringstream m;
    m << "key 'packing.radius_large': " << s.packing.radius_large << " m is "
      << s.packing.radius_large / s.packing.radius_small << " x packing.radius_small = " << s.packing.radius_small
      << " m; the two radii may differ by at most 10 x";
    bad(m.str());
  }
  if (s.packing.start_fraction <= s.packing.gas_fraction)
    bad("key 'packing.start_fraction' must exceed 'packing.gas_fraction'");
  if (s.packing.protocol != "quench" && s.packing.protocol != "shake")
    bad("key 'packing.protocol' must be \"quench\" or \"shake\", got \"" + s.packing.protocol + "\"");
  if (s.packing.protocol == "shake" && s.packing.friction > 0.0)
    bad("key 'packing.protocol': \"shake\" is a frictionless preparation; with 'packing.friction' > 0 use \"quench\"");
  if (s.run.source != "point" && s.run.source != "row")
    bad("key 'run.source' must be \"point\" or \"row\", got \"" + s.run.source + "\"");
  if (s.run.source == "point" && s.run.source_row != 0.0)
    bad("key 'run.source_row': only the row source has a row; set run.source = \"row\" or drop the key");
  if (s.run.source == "point" && s.run.source_mode != 0)
    bad("key 'run.source_mode': only the row source has a profile; set run.source = \"row\" or drop the key");
  if (s.run.source_pulse != "step" && s.run.source_pulse != "ricker")
    bad("key 'run.source_pulse' must be \"step\" or \"ricker\", got \"" + s.run.source_pulse + "\"");
  if (s.run.source_pulse == "step" && s.run.source_frequency != 0.0)
    bad("key 'run.source_frequency': the step has no frequency; set run.source_pulse = \"ricker\" or drop the key");
  if (s.run.source_pulse == "ricker" && !(s.run.source_frequency > 0.0))
    bad("key 'run.source_frequency': the ricker pulse needs its centre frequency f_c > 0 [Hz]");
  // A pulse leaves no static response: only the transient to rest (run.method = "dynamic") has one.
  if (s.run.source_pulse == "ricker" && s.run.method != RunMethod::dynamic)
    bad("key 'run.method': the static, hybrid and linear methods need a final static response, and "
        "run.source_pulse = \"ricker\" leaves none; use run.method = \"dynamic\" or run.source_pulse = \"step\"");
  const ProbeSpec defaults;
  if (s.probes.wave_every == 0 && s.probes.wave_until != defaults.wave_until)
    bad("key 'probes.wave_until': only a run that records the wave field has it; set probes.wave_every or drop "
        "the key");
  if (s.probes.wave_every == 0 && s.probes.wave_bins != defaults.wave_bins)
    bad("key 'probes.wave_bins': only a run that records the wave field has it; set probes.wave_every or drop "
        "the key");
  if (s.probes.wave_every > 0 && s.run.method == RunMethod::static_solve)
    bad("key 'probes.wave_every': run.method = \"static\" has no transient to record a wave field of; use "
        "\"dynamic\", \"hybrid\" or \"linear\", or drop the key");
  // The name is a folder under outputs/: a portable file name that stays there ("..", "/", a
  // leading "-" read as an option by other tools, a leading "." hidden).
  const bool name_ok = !s.name.empty() && s.name.size() <= 100 && s.name[0] != '.' && s.name[0] != '-' &&
                       s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._+-") ==
                           std::string::npos;
  if (!name_ok)
    bad("key 'name': \"" + s.name + "\" is not a folder name: use 1 to 100 letters, digits and . _ + -, not starting "
        "with . or -");
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& origin, const std::vector<std::string>& overrides) {
  Scene s;
  auto keys = keys_of(s);
  std::set<std::string> seen;
  try {
    toml::table t = toml::parse(std::string_view(text), std::string_view(origin));
    walk(t, "", keys, origin, seen);
  } catch (const toml::parse_error& e) {
    throw InputError(where(origin, e.source()) + ": TOML syntax: " + std::string(e.description()));
  }
  for (const auto& o : overrides) {
    // TOML would read a second line as a second key, which the snippet below then drops.
    if (o.find_first_of("\r\n") != std::string::npos)
      throw InputError("--set '" + o + "': holds a line break; give one key=value per --set");
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set '" + o + "': expected key=value");
    const std::string key = o.substr(0, eq);
    std::string value = o.substr(eq + 1);
    const Key* k = nullptr;
    for (const auto& c : keys)
      if (c.name == key) k = &c;
    if (!k) throw InputError("--set '" + o + "': unknown key '" + key + "'" + did_you_mean(key, keys));
    // Bare words are taken as strings for string keys, so --set name=foo works.
    if ((std::holds_alternative<std::string*>(k->target) || std::holds_alternative<RunMethod*>(k->target)) &&
        (value.empty() || value.front() != '"'))
      value = "\"" + value + "\"";
    try {
      const std::string snippet = "v = " + value;
      toml::table t = toml::parse(std::string_view(snippet), std::string_view("--set"));
      assign(*k, *t.get("v"), "--set");
    } catch (const toml::parse_error& e) {
      throw InputError("--set '" + o + "': cannot read the value: " + std::string(e.description()));
    }
  }
  validate(s, origin);
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the scene file (is it a folder?)");
  Scene s = parse_scene(buf.str(), path, overrides);
  // Legal TOML, but almost surely not what was meant (a wrong or truncated file).
  if (toml::parse(buf.str()).empty())
    warn(path + ": the scene file sets no key; every key" + (overrides.empty() ? "" : " not given by --set") +
         " takes its built-in default (see 'granwave info " + path + "')");
  return s;
}

std::string resolved_scene_toml(const Scene& scene) {
  Scene s = scene;
  auto keys = keys_of(s);
  std::ostringstream o;
  o.precision(17);
  std::string section;
  for (const auto& k : keys) {
    const auto dot = k.name.find('.');
    const std::string sec = dot == std::string::npos ? "" : k.name.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    if (sec != section) {
      o << "\n[" << sec << "]\n";
      section = sec;
    }
    o << leaf << " = ";
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, bool>)
            o << (*p ? "true" : "false");
          else if constexpr (std::is_same_v<T, std::string>)
            o << toml::value<std::string>(*p);
          else if constexpr (std::is_same_v<T, RunMethod>)
            o << toml::value<std::string>(run_method_name(*p));
          else if constexpr (std::is_same_v<T, double>) {
            // Shortest text that reads back to the same double.
            std::string str;
            for (int prec = 6; prec <= 17; ++prec) {
              std::ostringstream v;
              v.precision(prec);
              v << *p;
              str = v.str();
              if (std::strtod(str.c_str(), nullptr) == *p) break;  // stod throws on subnormals
            }
            if (str.find_first_of(".eEn") == std::string::npos) str += ".0";
            o << str;
          } else
            o << *p;
        },
        k.target);
    o << "  # " << (k.unit == "–" ? "" : "[" + k.unit + "] ") << k.help << "\n";
  }
  return o.str();
}

namespace {

// A key's value as text, a double as the shortest text that reads back to it.
std::string value_text(const Key& k) {
  std::string out;
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, RunMethod>) {
          out = run_method_name(*p);
        } else {
          for (int prec = 6; prec <= 17; ++prec) {
            std::ostringstream o;
            o.precision(prec);
            o << *p;
            out = o.str();
            if constexpr (!std::is_same_v<T, double>) break;
            else if (std::strtod(out.c_str(), nullptr) == *p) break;
          }
        }
      },
      k.target);
  return out;
}

}  // namespace

std::vector<std::string> scene_differences(const Scene& was, const Scene& now, const std::vector<std::string>& ignore) {
  Scene a = was, b = now;
  const auto ka = keys_of(a), kb = keys_of(b);
  const auto text = value_text;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < ka.size() && i < kb.size(); ++i) {
    const std::string& key = ka[i].name;
    const std::string sec = key.substr(0, key.find('.'));
    if (std::find(ignore.begin(), ignore.end(), sec) != ignore.end()) continue;
    if (std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
    const std::string x = text(ka[i]), y = text(kb[i]);
    if (x != y) out.push_back("key '" + key + "' = " + x + " there, " + y + " now");
  }
  return out;
}

void check_set_sections(const std::vector<std::string>& overrides, const std::vector<std::string>& sections,
                        const std::string& command) {
  Scene s;
  const auto keys = keys_of(s);
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    bool known = false;
    for (const auto& k : keys) known |= k.name == key;
    if (!known) continue;  // parse_scene names it, with a did-you-mean
    const auto dot = key.find('.');
    const std::string sec = dot == std::string::npos ? key : key.substr(0, dot);
    if (std::find(sections.begin(), sections.end(), sec) != sections.end()) continue;
    std::string list;
    for (const auto& x : sections) list += (list.empty() ? "" : ", ") + x + (x == "threads" ? "" : ".*");
    throw InputError("--set '" + o + "': " + command + " reads only the keys " + list + " of the stored scene; key '" +
                     key + "' does not change what it does (it was fixed when the file was made: rerun the stage "
                     "that uses it)");
  }
}

const char* run_method_name(RunMethod m) {
  for (const auto& [word, method] : run_methods)
    if (method == m) return word;
  return "?";  // not reached: every method has its word
}

std::string scene_key_reference() {
  Scene s;
  auto keys = keys_of(s);
  std::ostringstream o;
  for (const auto& k : keys) o << "  " << k.name << "  [" << k.unit << "]  " << k.help << "\n";
  return o.str();
}

std::string scene_key_markdown() {
  Scene s;
  const auto keys = keys_of(s);
  auto bound = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  std::ostringstream o;
  o << "| key | default | unit | range | meaning |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& k : keys) {
    std::string range = "–";
    if (std::isfinite(k.min) && std::isfinite(k.max))
      range = (k.min_exclusive ? "(" : "[") + bound(k.min) + ", " + bound(k.max) + (k.max_exclusive ? ")" : "]");
    else if (std::isfinite(k.min))
      range = (k.min_exclusive ? "> " : "≥ ") + bound(k.min);
    else if (std::holds_alternative<std::uint64_t*>(k.target))
      range = "≥ 0";
    std::string help = k.help;
    for (std::size_t at = help.find('|'); at != std::string::npos; at = help.find('|', at + 2))
      help.replace(at, 1, "\\|");
    std::string value = value_text(k);
    if (std::holds_alternative<std::string*>(k.target) || std::holds_alternative<RunMethod*>(k.target))
      value = "\"" + value + "\"";
    if (std::holds_alternative<bool*>(k.target)) value = value == "1" ? "true" : "false";
    o << "| `" << k.name << "` | `" << value << "` | " << k.unit << " | " << range << " | " << help << " |\n";
  }
  return o.str();
}

}  // namespace granwave

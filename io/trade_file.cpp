#include "io/trade_file.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "granwave_version.h"
#include "io/h5.h"
#include "core/errors.h"

namespace granwave::io {

namespace {

const std::vector<std::string> kKnobs = {"dt_safety", "tolerances", "method", "every", "cell", "realizations", "N"};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ";") + x;
  return s;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';'))
    if (!item.empty()) out.push_back(item);
  return out;
}

TradeProvenance read_provenance(const h5::File& f) {
  const std::string& path = f.path();
  TradeProvenance p;
  auto text = [&](const char* name) { return f.has_attr("/", name) ? f.read_attr_string("/", name) : std::string(); };
  p.scene_text = text("scene");
  p.scene_name = text("scene_name");
  p.command = text("command");
  if (f.has_attr("/", "seed")) p.seed = f.read_attr_integer("/", "seed", 0, std::numeric_limits<long>::max());
  if (f.has_attr("/", "quick")) p.quick = f.read_attr_integer("/", "quick", 0, 1) != 0;
  if (f.has_attr("/", "load_average_start")) p.load_start = f.read_attr_double("/", "load_average_start");
  if (f.has_attr("/", "load_average_end")) p.load_end = f.read_attr_double("/", "load_average_end");
  p.measured_realisations = f.exists("/realizations/stated_W");
  std::stringstream lines(text("depends_on"));
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) throw InputError(path + ": root attribute depends_on: '" + line + "' is not 'key = value'");
    p.depends_on.emplace_back(line.substr(0, eq), line.substr(eq + 3));
  }
  return p;
}

}  // namespace

double TradeError::of(const std::string& quantity) const {
  if (quantity == "W") return width_slope;
  if (quantity == "profile") return profile;
  if (quantity == "arrival")
    return std::isfinite(a_time) && std::isfinite(b_time) ? std::max(a_time, b_time) : std::numeric_limits<double>::quiet_NaN();
  if (quantity == "speed") return speed;
  throw InputError("--quantity '" + quantity + "': one of W, profile, arrival, speed");
}

void write_trade(const std::string& path, const std::vector<TradePoint>& points, const TradeProvenance& prov) {
  h5::File f = h5::File::create(path);
  f.attr("/", "layout", std::string("granwave trade"));
  f.attr("/", "scene", prov.scene_text);
  f.attr("/", "scene_name", prov.scene_name);
  f.attr("/", "seed", prov.seed);
  f.attr("/", "granwave_version", std::string(GRANWAVE_VERSION));
  f.attr("/", "git_hash", std::string(GRANWAVE_GIT_HASH));
  f.attr("/", "command", prov.command);
  f.attr("/", "quick", static_cast<long>(prov.quick));
  f.attr("/", "load_average_start", prov.load_start);
  f.attr("/", "load_average_end", prov.load_end);
  std::string depends;
  for (const auto& [key, value] : prov.depends_on) depends += key + " = " + value + "\n";
  f.attr("/", "depends_on", depends);
  f.attr("/", "units",
         std::string("cost_s, cpu_s: s (wall and CPU time of the point: the run, with the preparation where the knob "
                     "changes the packing); errors: relative [1] against the knob's most accurate setting (last row), "
                     "realizations: the estimate of n realisations against that of all of them (the last row), the RMS over "
                     "disjoint groups of n, bias and noise, beside stated_*: the groups' own stated standard errors; "
                     "NaN: the quantity does not exist for that point"));
  for (const auto& knob : kKnobs) {
    std::vector<std::string> value, sets;
    std::vector<double> cost, cpu, steps, ew, ep, ea, eb, es, sw, sp, sa, sb, ss;
    std::vector<std::uint8_t> failed;
    for (const auto& p : points) {
      if (p.knob != knob) continue;
      value.push_back(p.value);
      sets.push_back(join(p.sets));
      cost.push_back(p.cost_s);
      cpu.push_back(p.cpu_s);
      steps.push_back(p.steps);
      ew.push_back(p.error.width_slope);
      ep.push_back(p.error.profile);
      ea.push_back(p.error.a_time);
      eb.push_back(p.error.b_time);
      es.push_back(p.error.speed);
      sw.push_back(p.stated.width_slope);
      sp.push_back(p.stated.profile);
      sa.push_back(p.stated.a_time);
      sb.push_back(p.stated.b_time);
      ss.push_back(p.stated.speed);
      failed.push_back(p.failed);
    }
    if (value.empty()) continue;
    const std::string g = "/" + knob;
    f.ensure_group(g);
    f.write_strings(g + "/value", value, "the setting, cheapest first, most accurate (the reference) last");
    f.write_strings(g + "/sets", sets, "the scene overrides of the point, key=value separated by ';'");
    f.write(g + "/cost_s", cost, "s", "wall time of the point (run; with preparation where the knob changes the packing)");
    f.write(g + "/cpu_s", cpu, "s", "CPU time of the same, all threads");
    f.write(g + "/steps", steps, "1", "timesteps of the run(s)");
    f.write(g + "/failed", failed, "1", "1 = the run was unstable or refused");
    f.write(g + "/error_W", ew, "1", "relative error in W/|y| below the force");
    f.write(g + "/error_profile", ep, "1", "relative L2 error of the sigma_yy profile below the force");
    f.write(g + "/error_a_time", ea, "1", "largest relative error of the A time over the probes");
    f.write(g + "/error_b_time", eb, "1", "largest relative error of the B time over the probes");
    f.write(g + "/error_speed", es, "1", "relative error of the event-front wave speed");
    if (knob != "realizations") continue;
    const std::string of = " of the mean of n realisations, the RMS over disjoint groups of n of their own";
    f.write(g + "/stated_W", sw, "1", "stated relative standard error of W/|y|" + of);
    f.write(g + "/stated_profile", sp, "1", "stated relative L2 standard error of the sigma_yy profile" + of);
    f.write(g + "/stated_a_time", sa, "1", "largest stated relative standard error of the A time" + of);
    f.write(g + "/stated_b_time", sb, "1", "largest stated relative standard error of the B time" + of);
    f.write(g + "/stated_speed", ss, "1", "stated relative standard error of the wave speed" + of);
  }
  f.commit();
}

TradeTable read_trade(const std::string& path) {
  const h5::File f = h5::File::open(path);
  if (!f.has_attr("/", "layout") || f.read_attr_string("/", "layout") != "granwave trade")
    throw InputError(path + ": not a trade.h5 of granwave trade (root attribute layout)");
  TradeTable table{read_provenance(f), {}};
  std::vector<TradePoint>& out = table.points;
  for (const auto& knob : kKnobs) {
    const std::string g = "/" + knob;
    if (!f.exists(g)) continue;
    const auto value = f.read_strings(g + "/value"), sets = f.read_strings(g + "/sets");
    const auto cost = f.read_doubles(g + "/cost_s"), cpu = f.read_doubles(g + "/cpu_s"), steps = f.read_doubles(g + "/steps");
    const auto ew = f.read_doubles(g + "/error_W"), ep = f.read_doubles(g + "/error_profile");
    const auto ea = f.read_doubles(g + "/error_a_time"), eb = f.read_doubles(g + "/error_b_time");
    const auto es = f.read_doubles(g + "/error_speed");
    const auto failed = f.read_bytes(g + "/failed");
    const bool has_stated = f.exists(g + "/stated_W");
    const auto nans = std::vector<double>(value.size(), std::numeric_limits<double>::quiet_NaN());
    auto stated = [&](const char* name) { return has_stated ? f.read_doubles(g + "/stated_" + name) : nans; };
    const auto sw = stated("W"), sp = stated("profile"), sa = stated("a_time"), sb = stated("b_time"), ss = stated("speed");
    const std::size_t n = value.size();
    for (const auto* v : {&cost, &cpu, &steps, &ew, &ep, &ea, &eb, &es, &sw, &sp, &sa, &sb, &ss})
      if (v->size() != n) throw InputError(path + ": the datasets of " + g + " differ in length");
    if (sets.size() != n || failed.size() != n) throw InputError(path + ": the datasets of " + g + " differ in length");
    for (std::size_t k = 0; k < n; ++k) {
      TradePoint p;
      p.knob = knob;
      p.value = value[k];
      p.sets = split(sets[k]);
      p.cost_s = cost[k];
      p.cpu_s = cpu[k];
      p.steps = steps[k];
      p.failed = failed[k] != 0;
      p.error.width_slope = ew[k];
      p.error.profile = ep[k];
      p.error.a_time = ea[k];
      p.error.b_time = eb[k];
      p.error.speed = es[k];
      p.stated.width_slope = sw[k];
      p.stated.profile = sp[k];
      p.stated.a_time = sa[k];
      p.stated.b_time = sb[k];
      p.stated.speed = ss[k];
      out.push_back(std::move(p));
    }
  }
  if (out.empty()) throw InputError(path + ": no knob in the trade file");
  return table;
}

}  // namespace granwave::io

// Gathering `granwave paper`'s numbers from the cells' and ensembles' files.
#include "studies/paper_results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "run/scene.h"
#include "io/analysis_file.h"
#include "io/packing_io.h"
#include "sim/prepare.h"
#include "core/errors.h"

namespace granwave::studies::paper {

double number(const Json& j) { return j.is_number() ? j.get<double>() : kNaN; }
const Json& at(const Json& j, const std::vector<std::string>& path) {
  static const Json null;
  const Json* p = &j;
  for (const auto& key : path) {
    if (!p->is_object() || !p->contains(key)) return null;
    p = &(*p)[key];
  }
  return *p;
}
Json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

CellStats cell_stats(const Plan& plan, int p) {
  std::vector<double> phi, z, za, rf, pr, zb, rb;
  const Scene scene = load_scene(plan.scene_path(p));
  CellStats out;
  out.rattler_min_contacts = scene.packing.rattler_min_contacts;
  out.overlap = 0.0;
  out.hertz = plan.cells[p] > 0;
  for (int k = 0; k < plan.cells[p]; ++k) {
    PackingContacts c;
    const Packing pk = read_packing_h5(plan.cell_path(p, k), &c);
    const std::size_t n = pk.grains.size();
    phi.push_back(pk.stats.phi);
    z.push_back(pk.stats.z);
    za.push_back(pk.stats.z_all);
    rf.push_back(static_cast<double>(pk.stats.rattlers) / static_cast<double>(n));
    pr.push_back(pk.stats.pressure);
    const analysis::Backbone b = analysis::backbone(n, c.i, c.j, kBackboneMinContacts);
    zb.push_back(b.z), rb.push_back(b.removed_fraction);
    // The overlap prepare warns about (run/stages.cpp): w/R of ⟨f⟩ at the mean radius.
    const std::vector<double>& radius = pk.grains.radius;
    double r_mean = 0.0;
    for (double r : radius) r_mean += r / static_cast<double>(radius.size());
    const double w_r = overlap_ratio(pk.stats.mean_force, r_mean, scene.material);
    out.overlap = std::max(out.overlap, w_r);
    out.hertz = out.hertz && w_r <= hertz_warn_overlap;
  }
  out.phi = analysis::mean_error(phi), out.z = analysis::mean_error(z), out.z_all = analysis::mean_error(za);
  out.rattler_fraction = analysis::mean_error(rf), out.pressure = analysis::mean_error(pr);
  out.z_backbone = analysis::mean_error(zb), out.backbone_rattlers = analysis::mean_error(rb);
  out.n = plan.cells[p];
  return out;
}

CaseResult case_result(const Plan& plan, const Case& c) {
  const std::string dir = plan.case_dir(c);
  CaseResult r;
  r.summary = read_json(dir + "/summary.json");
  const Json& s = r.summary;
  // The ensemble's estimates (analysis/estimators.h: per-row width fit, jackknife over realisations).
  const Json& est = at(s, {"estimates", "width_slope_below"});
  if (!est.is_object()) throw InputError(dir + "/summary.json: no estimates (made by an older granwave: rerun its green)");
  r.width = {number(at(est, {"value"})), number(at(est, {"error"}))};
  if (const Json& conv = at(s, {"estimates", "width_slope_below_convergence"}); conv.is_array())
    for (const Json& c : conv) {
      r.width_convergence.push_back({number(at(c, {"value"})), number(at(c, {"error"}))});
      r.width_convergence_k.push_back(at(c, {"realizations"}).is_number() ? c["realizations"].get<int>() : 0);
    }
  r.speed = {number(at(s, {"ensemble", "speed_front_m_per_s", "mean"})),
             number(at(s, {"ensemble", "speed_front_m_per_s", "std_error"}))};
  r.single_peak = at(s, {"statics", "single_peak"}).is_boolean() && at(s, {"statics", "single_peak"}).get<bool>();
  const Json& refs = at(s, {"elastic", "references"});
  if (refs.is_object())
    for (const auto& [name, ref] : refs.items()) {
      r.elastic_width[name] = number(at(ref, {"width_slope_below"}));
      r.elastic_rms[name] = number(at(s, {"estimates", "misfit", name, "yy", "value"}));  // noise removed
    }
  const Json& ws = at(s, {"estimates", "wall_shear"});
  r.wall_shear = {number(at(ws, {"value"})), number(at(ws, {"error"}))};
  // Events per probe over the realisations (their own summary.json).
  if (c.method == "hybrid") {
    std::vector<std::vector<std::vector<double>>> t, v;  // [probe][kind][realisation]
    for (int k = 0; k < c.realizations; ++k) {
      const Json rs = read_json(dir + "/realization_" + std::to_string(k) + "/summary.json");
      const double force = number(at(rs, {"geometry", "force_N"})), cell = number(at(rs, {"geometry", "cell_m"}));
      const Json& probes = at(rs, {"waves", "probes"});
      if (!probes.is_array()) continue;
      t.resize(std::max(t.size(), probes.size()), std::vector<std::vector<double>>(4));
      v.resize(t.size(), std::vector<std::vector<double>>(4));
      r.probe_depth.resize(t.size(), kNaN);
      for (std::size_t p = 0; p < probes.size(); ++p) {
        r.probe_depth[p] = -number(probes[p]["y_l"]);
        const Json& ev = probes[p]["events"];
        for (std::size_t e = 0; e < ev.size() && e < 4; ++e) {
          const double time = number(ev[e]["offline_time_s"]), value = number(ev[e]["offline_value_N_per_m"]);
          if (std::isfinite(time)) t[p][e].push_back(time), v[p][e].push_back(value * cell / force);
        }
      }
    }
    for (std::size_t p = 0; p < t.size(); ++p) {
      r.events.emplace_back(), r.event_values.emplace_back();
      for (int e = 0; e < 4; ++e) {
        r.events.back().push_back(analysis::mean_error(t[p][e]));
        r.event_values.back().push_back(analysis::mean_error(v[p][e]));
      }
    }
  }
  return r;
}

double profile_difference(const std::string& a_h5, const std::string& b_h5, const std::string& component, double half) {
  const io::StaticsContent fa = io::read_analysis_h5(a_h5).statics, fb = io::read_analysis_h5(b_h5).statics;
  auto field = [&](const io::StaticsContent& s) -> const std::vector<double>& {
    if (component == "sigma_xx") return s.sigma_xx;
    if (component == "sigma_yy") return s.sigma_yy;
    if (component == "sigma_xy") return s.sigma_xy;
    throw std::logic_error("profile_difference: no stress component " + component);
  };
  const auto &xa = fa.x, &ya = fa.y, &xb = fb.x, &yb = fb.y, &sa = field(fa), &sb = field(fb);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ya.size(); ++i) {
    if (ya[i] >= 0) continue;  // below the force
    std::size_t j = 0;
    while (j < yb.size() && std::abs(yb[j] - ya[i]) > 0.25) ++j;
    if (j == yb.size()) continue;
    for (std::size_t c = 0; c < xa.size(); ++c) {
      if (std::abs(xa[c]) > half) continue;
      const auto it = std::lower_bound(xb.begin(), xb.end(), xa[c]);
      if (it == xb.begin() || it == xb.end()) continue;
      const std::size_t hi = static_cast<std::size_t>(it - xb.begin()), lo = hi - 1;
      const double f = (xa[c] - xb[lo]) / (xb[hi] - xb[lo]);
      const double vb = (1 - f) * sb[j * xb.size() + lo] + f * sb[j * xb.size() + hi];
      const double va = sa[i * xa.size() + c];
      if (!std::isfinite(va) || !std::isfinite(vb)) continue;
      num += (va - vb) * (va - vb), den += vb * vb;
    }
  }
  return den > 0 ? std::sqrt(num / den) : kNaN;
}

}  // namespace granwave::studies::paper

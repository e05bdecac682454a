// `granwave paper`'s report.md and paper.json from the gathered numbers.
#include "cli/paper_report_md.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/elastic.h"
#include "analysis/number_text.h"
#include "analysis/paper_report.h"
#include "analysis/paper_values.h"
#include "cli/paper_results.h"
#include "granwave_version.h"
#include "io/text_file.h"
#include "sim/prepare.h"
#include "core/errors.h"

namespace granwave::cli::paper {

namespace {

namespace fs = std::filesystem;
using analysis::PaperRow;

Json jnum(double v) { return std::isfinite(v) ? Json(v) : Json(); }
Json jm(const Measured& m) { return Json{{"value", jnum(m.value)}, {"error", jnum(m.error)}}; }

std::string fmt(double v, int precision = 4) { return analysis::detail::num(v, precision); }

/// W/|y| of an elastic reference below the force: FWHM of σ_yy at depths 2 l … h₀ − 2 l, fitted
/// through the origin (W = k d, least squares), the measure the analysis applies to the packing.
double elastic_width_slope(analysis::elastic::ElasticProblem problem) {
  namespace el = analysis::elastic;
  const double h0 = problem.kind == el::ElasticProblem::Kind::Layer ? problem.height : problem.resolved_force_height();
  std::vector<double> depths;
  for (double d = 2.0; d <= h0 - 2.0 + 1e-9; d += 1.0) depths.push_back(d);
  if (depths.empty()) return kNaN;
  const std::vector<double> x = el::grid(problem.width, 0.05);
  const el::StressProfile r = el::solve(problem, x, depths);
  double wd = 0, dd = 0;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    const double w = el::fwhm(x, r.row(r.sigma_yy, i));
    if (std::isfinite(w)) wd += w * depths[i], dd += depths[i] * depths[i];
  }
  return dd > 0 ? wd / dd : kNaN;
}
std::string fm(const Measured& m) { return analysis::format_measured(m); }

/// The elastic width slopes in the paper's geometry: its square of side L = size_l with the force
/// at the centre, rough walls L/2 below and above, ν = `nu` (the paper's ν_e if not finite), the
/// references' Gaussian load, depths 2 l … L/2 − 2 l (elastic_width_slope's range).
struct PaperGeometry {
  double size = 0, nu = 0, load_width = 0;
  std::vector<double> depths;
  double half_plane = kNaN, layer = kNaN, strip = kNaN;
};
PaperGeometry paper_geometry(double nu) {
  namespace el = analysis::elastic;
  PaperGeometry g;
  g.size = analysis::paper_value("size_l").measured.value;
  g.nu = std::isfinite(nu) ? nu : analysis::paper_value("nu_e").measured.value;
  el::ElasticProblem q;
  q.width = g.size, q.nu = g.nu, q.walls = el::ElasticProblem::Walls::Rough;
  g.load_width = q.load_width;
  for (double d = 2.0; d <= g.size / 2.0 - 2.0 + 1e-9; d += 1.0) g.depths.push_back(d);
  g.half_plane = analysis::half_plane_width_slope(g.depths, g.load_width, 0.05);
  q.kind = el::ElasticProblem::Kind::Layer, q.height = g.size / 2.0;
  g.layer = elastic_width_slope(q);
  q.kind = el::ElasticProblem::Kind::Strip, q.height = g.size, q.force_height = g.size / 2.0;
  g.strip = elastic_width_slope(q);
  return g;
}
/// The paper's value of a key of scenes/paper/paper_values.json, and its text as printed.
Measured pv(const std::string& key) { return analysis::paper_value(key).measured; }
std::string pt(const std::string& key) { return analysis::paper_value(key).shown(); }
std::vector<double> values(const std::vector<Measured>& m) {
  std::vector<double> v;
  for (const auto& x : m) v.push_back(x.value);
  return v;
}
/// Standard errors for a weighted fit: a realisation count of one gives none, so a floor.
std::vector<double> errors(const std::vector<Measured>& m, double floor) {
  std::vector<double> v;
  for (const auto& x : m) v.push_back(std::max(std::isfinite(x.error) ? x.error : 0.0, floor));
  return v;
}

/// W/|y| at k/4, k/2 and k realisations (summary.json estimates.width_slope_below_convergence),
/// for a row's note: how far the estimate has settled.
std::string convergence_note(const CaseResult& c) {
  if (c.width_convergence.empty()) return "convergence k/4, k/2, k: n/a (no estimates in summary.json)";
  std::string out = "convergence k/4, k/2, k:";
  for (std::size_t i = 0; i < c.width_convergence.size(); ++i)
    out += std::string(i ? "," : "") + " " + analysis::format_measured(c.width_convergence[i]) + " (" +
           std::to_string(c.width_convergence_k[i]) + ")";
  return out;
}

/// The PNG files of a folder, sorted, as paths relative to `base`.
std::vector<std::string> pngs(const std::string& folder, const std::string& base) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".png") out.push_back(fs::relative(e.path(), base).string());
  std::sort(out.begin(), out.end());
  return out;
}

/// What a figure of figures.py shows, from the start of its file name.
std::string figure_caption(const std::string& stem) {
  for (const auto& [prefix, caption] : std::vector<std::pair<std::string, std::string>>{
           {"fig3a", "Fig. 3a: σ_yy at the probes with A, B, A′, B′"},
           {"fig4a", "Fig. 4a: static σ_xx, σ_yy, σ_xy profiles and the elastic references"},
           {"fig4b", "Fig. 4b: the width W against depth with the fitted slopes"},
           {"spectra", "spectra of the probes and arrival time against distance"}})
    if (stem.rfind(prefix, 0) == 0) return caption;
  return stem;
}

std::string image(const std::string& rel, const std::string& caption) {
  return "![" + caption + "](" + rel + ")\n\n*" + caption + "*\n\n";
}

/// The 1-minute load average (/proc/loadavg), NaN if unreadable.
double load_average() {
  std::ifstream in("/proc/loadavg");
  double v = kNaN;
  in >> v;
  return v;
}

}  // namespace

void write_report(const Plan& plan, const Timing& timing, const std::string& figures_note) {
  const std::string& dir = plan.dir;
  const std::size_t np = kPressures.size();
  std::vector<CellStats> cells;
  for (std::size_t p = 0; p < np; ++p) cells.push_back(cell_stats(plan, static_cast<int>(p)));
  std::map<std::string, CaseResult> res;
  for (const Case& c : plan.cases) res[c.id] = case_result(plan, c);
  auto of = [&](int p, int tile, double mu, const std::string& m) -> const CaseResult& {
    return res.at(plan.find(p, tile, mu, m)->id);
  };
  const CaseResult& main = of(kMain, 1, 0.3, "hybrid");
  const double cell_l = number(at(main.summary, {"geometry", "lx_l"}));  // L of one cell [l]
  auto L = [&](int tile) { return fmt(cell_l * tile, 3) + " l"; };

  std::vector<PaperRow> rows;
  // Fig. 2 and its text. The paper's Z counts its floaters ("Z_c a little smaller than 4, because
  // of the existence of floaters"): its rows compare with Z over all mobile grains. Its φ is one
  // protocol's; ours carries the spread that the protocol alone makes (kPhiProtocolSpread).
  std::vector<Measured> phi_compared;
  for (const auto& c : cells) phi_compared.push_back(analysis::with_systematic(c.phi, analysis::kPhiProtocolSpread));
  for (int p = kMain; p >= 0; --p) {
    const std::string phi_key = "phi_" + kPressureNames[p].substr(1), z_key = "z_" + kPressureNames[p].substr(1);
    rows.push_back(analysis::make_row("Fig. 2", "φ at " + fmt(kPressures[p]) + " N/m", pt(phi_key), pv(phi_key),
                                      phi_compared[p],
                                      std::to_string(cells[p].n) + " seeds of N = " + std::to_string(plan.scale.n_cell) +
                                          ": s.e. " + fmt(cells[p].phi.error, 2) + " ⊕ protocol spread " +
                                          fmt(analysis::kPhiProtocolSpread) + " (bench/results/2026-12-22.md)"));
    rows.push_back(analysis::make_row("Fig. 2", "Z at " + fmt(kPressures[p]) + " N/m", pt(z_key), pv(z_key), cells[p].z_all,
                                      "all mobile grains, floaters counted (as the paper's); backbone " +
                                          fm(cells[p].z_backbone)));
  }
  const double zc = pv("z_c").value;
  std::vector<Measured> za, zamc, zb;
  for (const auto& c : cells) za.push_back(c.z_all), zb.push_back(c.z_backbone);
  for (std::size_t p = 0; p < np; ++p) zamc.push_back({za[p].value - zc, za[p].error});
  const analysis::LineFit fit_a_all = analysis::fit_power_law(kPressures, values(zamc), errors(zamc, 1e-3));
  auto free_fit_of = [&](const std::vector<Measured>& z) {
    const std::vector<double> v = values(z);
    const double lowest = *std::min_element(v.begin(), v.end());
    return analysis::fit_offset_power_law(kPressures, v, errors(z, 1e-3), std::min(3.0, lowest - 1.0), lowest - 1e-3);
  };
  const analysis::OffsetPowerFit free_all = free_fit_of(za), free_backbone = free_fit_of(zb);
  rows.push_back(analysis::make_row("Fig. 2", "a in Z − Z_c ∼ p^a, Z_c = " + pt("z_c"), pt("z_exponent"), pv("z_exponent"),
                                    {fit_a_all.slope, fit_a_all.slope_error}, "Z over all mobile grains"));
  rows.push_back(analysis::make_row("Fig. 2", "Z_c with Z_c free", pt("z_c"), pv("z_c"), {free_all.offset, free_all.offset_error},
                                    "Z over all mobile grains; then a = " + fm({free_all.fit.slope, free_all.fit.slope_error})));
  // Fig. 3: the transient at 2e3 N/m.
  std::optional<bool> a_decreases;
  if (main.event_values.size() >= 2) {
    a_decreases = true;
    for (std::size_t p = 1; p < main.event_values.size(); ++p)
      if (!(main.event_values[p][0].value < main.event_values[p - 1][0].value)) a_decreases = false;
  }
  rows.push_back(analysis::make_yes_no_row("Fig. 3a", "first maximum A smaller at larger depth", true, a_decreases,
                                           std::to_string(main.events.size()) + " probes, mean over " +
                                               std::to_string(plan.find(kMain, 1, 0.3, "hybrid")->realizations) +
                                               " realisations (table below)"));
  std::optional<bool> all_events;
  if (!main.events.empty()) {
    all_events = true;
    for (const auto& pr : main.events)
      for (const auto& e : pr) all_events = *all_events && std::isfinite(e.value);
  }
  rows.push_back(analysis::make_yes_no_row("Fig. 3a", "A, B, A′, B′ at every probe", true, all_events, "offline event rules"));
  // The speed against pressure is beyond the paper (it states no exponent; it cites the 3D
  // effective-medium moduli ∝ p^{1/3}, so c ∝ p^{1/6}): fitted only where Hertz holds, the
  // pressures whose cells prepare does not warn about (w/R ≤ hertz_warn_overlap).
  std::vector<Measured> speed;
  std::vector<double> hertz_p, hertz_c, hertz_e;
  for (std::size_t p = 0; p < np; ++p) {
    speed.push_back(of(static_cast<int>(p), 1, 0.3, "hybrid").speed);
    if (!cells[p].hertz) continue;
    hertz_p.push_back(kPressures[p]), hertz_c.push_back(speed.back().value);
    hertz_e.push_back(std::max(std::isfinite(speed.back().error) ? speed.back().error : 0.0, 1.0));
  }
  const analysis::LineFit fit_c = analysis::fit_power_law(hertz_p, hertz_c, hertz_e);
  const Measured speed_reference{pv("emt_moduli_exponent").value / 2.0, 0.0};  // c = √(modulus/ρ)
  // Fig. 3b, 4.
  rows.push_back(analysis::make_yes_no_row("Fig. 3b", "a single peak of σ_yy at every depth", true, main.single_peak,
                                           "mean field at 2·10³ N/m, L = " + L(1)));
  rows.push_back(analysis::make_row("Fig. 4b", "W/|y| (simulation) at 2·10³ N/m", pt("width_simulation"),
                                    pv("width_simulation"), main.width,
                                    "W = FWHM of the width model fitted to σ_yy, W = k|y| below the force, jackknife over realisations (docs/estimators.md), L = " + L(1) + "; " +
                                        convergence_note(main)));
  // The paper's elastic width is the half-plane's (Flamant), in its geometry and depth range; our
  // layer and strip, in the paper's geometry and in ours, are shown beside it (Fig. 4 below).
  const PaperGeometry pg = paper_geometry(number(at(main.summary, {"geometry", "nu"})));
  rows.push_back(analysis::make_row("Fig. 4b", "W/|y| (elastic, half-plane, the paper's depths)", pt("width_elastic"),
                                    pv("width_elastic"), {pg.half_plane, 0.0},
                                    "Flamant, FWHM 2√(√2−1) = 1.2872 for a point force; Gaussian load s = " +
                                        fmt(pg.load_width) + " l, depths " + fmt(pg.depths.front()) + " … " +
                                        fmt(pg.depths.back()) + " l"));
  // Fig. 5a, 5b.
  std::vector<Measured> w5a, w5b, shear;
  for (std::size_t p = 0; p < np; ++p) {
    w5a.push_back(of(static_cast<int>(p), 2, 0.3, "static").width);
    w5b.push_back(of(static_cast<int>(p), 2, 0.0, "static").width);
    shear.push_back(of(static_cast<int>(p), 2, 0.0, "static").wall_shear);
    rows.push_back(analysis::make_row("Fig. 5a", "W/|y| at " + fmt(kPressures[p]) + " N/m", pt("width_pressures"),
                                      pv("width_pressures"), w5a.back(),
                                      "μ = 0.3, rough walls, L = " + L(2) + "; " +
                                          convergence_note(of(static_cast<int>(p), 2, 0.3, "static"))));
  }
  std::vector<double> lp;
  for (double p : kPressures) lp.push_back(std::log10(p));
  const analysis::LineFit w_trend = analysis::fit_line(lp, values(w5a), errors(w5a, 1e-3));
  rows.push_back(analysis::make_bound_row("Fig. 5a", "d(W/|y|)/d log₁₀ p", pt("width_pressure_dependence"),
                                          {w_trend.slope, w_trend.slope_error}, "d(W/|y|)/d log₁₀ p",
                                          "weighted line through the five W/|y|; agrees when consistent with 0 at 2σ"));
  const analysis::LineFit shear_fit = analysis::fit_power_law(kPressures, values(shear), errors(shear, 1e-12));
  std::optional<bool> shear_grows;
  if (std::isfinite(shear_fit.slope)) shear_grows = shear_fit.slope > 2.0 * shear_fit.slope_error;
  rows.push_back(analysis::make_yes_no_row(
      "Fig. 5b", "wall shear stress grows with p (μ = 0)", true, shear_grows,
      "fitted peak |σ_xy| l/f on the row nearest the bottom wall ∝ p^" + fm({shear_fit.slope, shear_fit.slope_error})));
  const auto smooth_rms = [&](int p) {
    const auto& m = of(p, 2, 0.0, "static").elastic_rms;
    return m.count("strip_smooth") ? m.at("strip_smooth") : kNaN;
  };
  std::optional<bool> low_better;
  if (std::isfinite(smooth_rms(0)) && std::isfinite(smooth_rms(4))) low_better = smooth_rms(0) < smooth_rms(4);
  rows.push_back(analysis::make_yes_no_row("Fig. 5b", "smooth-wall elastic fits best at the lowest p", true, low_better,
                                           "misfit of σ_yy (noise removed) against strip_smooth: " + fmt(smooth_rms(0), 3) +
                                               " at 2·10¹, " + fmt(smooth_rms(4), 3) + " at 2·10⁵ N/m"));
  // Finite size.
  const std::string h40 = plan.case_dir(*plan.find(kMain, 1, 0.3, "hybrid")) + "/analysis.h5";
  const std::string h80 = plan.case_dir(*plan.find(kMain, 2, 0.3, "static")) + "/analysis.h5";
  const std::string h120 = plan.case_dir(*plan.find(kMain, 3, 0.3, "static")) + "/analysis.h5";
  const double half = std::floor(cell_l / 4.0);  // |x| ≤ L/4 of the smallest box
  std::map<std::string, std::pair<double, double>> diff;  // component -> (L1 vs L2, L2 vs L3)
  for (const char* comp : {"sigma_xx", "sigma_yy", "sigma_xy"})
    diff[comp] = {profile_difference(h40, h80, comp, half), profile_difference(h80, h120, comp, half)};
  auto saturates = [&](const std::string& comp) -> std::optional<bool> {
    const auto [a, b] = diff[comp];
    if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    return b < a;
  };
  rows.push_back(analysis::make_yes_no_row("size", "σ_xx saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", true, saturates("sigma_xx"),
                                           "Δ = " + fmt(diff["sigma_xx"].first, 3) + ", " + fmt(diff["sigma_xx"].second, 3) +
                                               " (L = " + L(1) + ", " + L(2) + ", " + L(3) + ")"));
  rows.push_back(analysis::make_yes_no_row("size", "σ_xy saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", true, saturates("sigma_xy"),
                                           "Δ = " + fmt(diff["sigma_xy"].first, 3) + ", " + fmt(diff["sigma_xy"].second, 3)));
  std::optional<bool> yy_least;
  if (std::isfinite(diff["sigma_yy"].first) && std::isfinite(diff["sigma_xx"].first) &&
      std::isfinite(diff["sigma_xy"].first))
    yy_least = diff["sigma_yy"].first < std::min(diff["sigma_xx"].first, diff["sigma_xy"].first);
  rows.push_back(analysis::make_yes_no_row("size", "σ_yy the least size-sensitive component", true, yy_least,
                                           "Δ(L₁, L₂) of σ_yy = " + fmt(diff["sigma_yy"].first, 3)));
  std::vector<Measured> w_size{main.width, of(kMain, 2, 0.3, "static").width, of(kMain, 3, 0.3, "static").width};

  // paper.json: what the plots need.
  Json pj;
  pj["format"] = "granwave-paper/2";
  pj["scale"] = plan.scale.name;
  pj["granwave_version"] = GRANWAVE_VERSION;
  pj["git_hash"] = GRANWAVE_GIT_HASH;
  pj["paper_values"] = analysis::paper_values_file();
  pj["pressures_N_per_m"] = kPressures;
  pj["cell_grains"] = plan.scale.n_cell;
  pj["cell_l"] = jnum(cell_l);
  pj["backbone_min_contacts"] = kBackboneMinContacts;
  for (std::size_t p = 0; p < np; ++p) {
    Json c;
    c["phi"] = jm(cells[p].phi), c["phi_compared"] = jm(phi_compared[p]), c["z"] = jm(cells[p].z);
    c["z_all"] = jm(cells[p].z_all), c["z_backbone"] = jm(cells[p].z_backbone);
    c["rattler_fraction"] = jm(cells[p].rattler_fraction), c["backbone_rattler_fraction"] = jm(cells[p].backbone_rattlers);
    c["rattler_min_contacts"] = cells[p].rattler_min_contacts, c["seeds"] = cells[p].n;
    c["overlap_ratio"] = jnum(cells[p].overlap), c["hertz"] = cells[p].hertz;
    pj["cells"].push_back(c);
    pj["speed_front_m_per_s"].push_back(jm(speed[p]));
    pj["width_rough"].push_back(jm(w5a[p]));
    pj["width_smooth"].push_back(jm(w5b[p]));
    pj["wall_shear_smooth_per_l"].push_back(jm(shear[p]));
    pj["wall_shear_rough_per_l"].push_back(jm(of(static_cast<int>(p), 2, 0.3, "static").wall_shear));
    pj["case_transient"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 1, 0.3, "hybrid")));
    pj["case_rough"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 2, 0.3, "static")));
    pj["case_smooth"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 2, 0.0, "static")));
  }
  pj["fit_z_all"] = {{"zc", zc}, {"a", jnum(fit_a_all.slope)}, {"a_error", jnum(fit_a_all.slope_error)},
                     {"ln_A", jnum(fit_a_all.intercept)}};
  pj["fit_z_all_free"] = {{"zc", jnum(free_all.offset)}, {"a", jnum(free_all.fit.slope)}, {"ln_A", jnum(free_all.fit.intercept)}};
  pj["fit_z_backbone_free"] = {{"zc", jnum(free_backbone.offset)}, {"a", jnum(free_backbone.fit.slope)},
                               {"ln_A", jnum(free_backbone.fit.intercept)}};
  pj["fit_speed"] = {{"b", jnum(fit_c.slope)}, {"b_error", jnum(fit_c.slope_error)}, {"ln_A", jnum(fit_c.intercept)},
                     {"pressures_N_per_m", hertz_p}, {"reference_b", speed_reference.value},
                     {"description", "c = A p^b over the pressures where Hertz holds (w/R <= " + fmt(hertz_warn_overlap) +
                                         "); reference_b: half the effective-medium moduli exponent the paper cites "
                                         "(3D), beyond the paper"}};
  pj["width_trend"] = {{"slope", jnum(w_trend.slope)}, {"slope_error", jnum(w_trend.slope_error)}};
  pj["elastic_paper_geometry"] = {{"size_l", pg.size}, {"load_width_l", pg.load_width}, {"depths_l", pg.depths},
                                  {"half_plane", jnum(pg.half_plane)}, {"layer_rough", jnum(pg.layer)},
                                  {"strip_rough", jnum(pg.strip)}, {"nu", pg.nu}};
  pj["case_size"] = {fs::path(h40).parent_path().string(), fs::path(h80).parent_path().string(),
                     fs::path(h120).parent_path().string()};
  pj["size_l"] = {jnum(cell_l), jnum(2 * cell_l), jnum(3 * cell_l)};
  {
    io::TextFile f(dir + "/paper.json");
    f.write(pj.dump(1) + "\n");
    f.commit();
  }

  // report.md: its prose quotes the rows of its table (row_sentence) and the numbers of its other
  // tables, never a number of its own.
  auto row = [&](const std::string& quantity) -> const PaperRow& {
    for (const auto& x : rows)
      if (x.quantity == quantity) return x;
    throw std::logic_error("paper report: no row '" + quantity + "'");
  };
  std::ostringstream r;
  int agreeing = 0, differing = 0, unknown = 0;
  for (const auto& x : rows)
    (x.agreement == analysis::Agreement::yes ? agreeing : x.agreement == analysis::Agreement::no ? differing : unknown)++;
  const auto* main_case = plan.find(kMain, 1, 0.3, "hybrid");
  r << "# The paper reproduced: `granwave paper --scale " << plan.scale.name << "`\n\n";
  r << "Gland, Wang & Makse, *Numerical Study of the Stress Response of Two-Dimensional Dense Granular Packings*, "
       "against granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH "). The paper's values and their words are "
       "those of " << analysis::paper_values_file() << ".\n\n";
  r << "- Scale `" << plan.scale.name << "`: periodic cells of N = " << plan.scale.n_cell << " (L = " << L(1)
    << "), Fig. 5 and the size study tile them (L = " << L(2) << ", " << L(3) << "). The paper's sizes are `--scale full` "
       "(N = 10⁴, L = " << pt("size_l") << " l; Fig. 5 at L = 80 l, N = 4·10⁴ by tiling — the paper writes N = 20 000 for "
       "L = 80 l there and N = 40 000 elsewhere; we keep L).\n";
  r << "- Preparation: each cell is compressed frictionless (`packing.protocol = \"quench\"`), which is the paper's "
       "protocol as it describes it (" << analysis::paper_value("preparation").where << ": “"
    << analysis::paper_value("preparation").quote << "”): its shaking is that frictionless compression. "
       "granwave's `packing.protocol = \"shake\"` (random kicks, kept when the pressure falls) is granwave's own "
       "design, not the paper's, and is not used here.\n";
  r << "- Realisations: Fig. 3/4 " << main_case->realizations << " (hybrid: the transient, then the static solve), "
       "wave speed at the other pressures " << plan.find(0, 1, 0.3, "hybrid")->realizations << ", Fig. 5a "
    << plan.find(kMain, 2, 0.3, "static")->realizations << ", Fig. 5b " << plan.find(kMain, 2, 0.0, "static")->realizations
    << " (paper: " << pt("realizations_main") << ", " << pt("realizations_rough") << ", " << pt("realizations_smooth")
    << "), size L₃ " << plan.find(kMain, 3, 0.3, "static")->realizations << " (static solves). Realisation k of every "
       "case at a pressure is the same packing (seed " << plan.seed << " + k).\n";
  r << "- Cost (this command and its processes, CPU = user + system): " << fmt(timing.total_wall, 3) << " s wall, "
    << fmt(timing.total_cpu, 3) << " s CPU over the " << timing.invocations << " invocation(s) that made this folder, "
    << "the last " << fmt(timing.wall, 3) << " s wall, " << fmt(timing.cpu, 3) << " s CPU; " << omp_get_num_procs()
    << " cores, load average " << fmt(load_average(), 3) << " at the end (wall times on a shared machine are "
       "noise; the CPU time is not)" << figures_note << ".\n";
  r << "- agree? is yes when |paper − granwave| ≤ 2σ, σ = √(σ_paper² + σ_granwave²) (analysis/paper_report.h); a "
       "paper number quoted without error carries half a unit of its last digit; a yes/no agrees when the answers "
       "are the same; a claim without a number (\"no appreciable …\") agrees when granwave's effect is consistent "
       "with none at 2σ, and granwave's column gives its 2σ bound. σ_granwave is the standard error over "
       "realisations (or the fit's, whichever is larger), for φ combined with the preparation protocol's spread "
       "±" << fmt(analysis::kPhiProtocolSpread) << " (bench/results/2026-12-22.md).\n\n";
  r << "## Paper against granwave\n\n" << agreeing << " agree, " << differing << " differ, " << unknown
    << " cannot be judged.\n\n" << analysis::rows_markdown(rows) << "\n";

  const std::string figs = dir + "/figures";
  auto fig = [&](const std::string& name, const std::string& caption) {
    if (fs::exists(figs + "/" + name)) r << image("figures/" + name, caption);
    else r << "*(" << name << " not drawn" << figures_note << ")*\n\n";
  };
  auto said = [&](std::initializer_list<const char*> keys) {
    std::string out, last;
    for (const char* k : keys) {
      const auto& v = analysis::paper_value(k);
      if (v.quote == last) continue;
      out += "*Paper* (" + v.where + "): “" + v.quote + "”\n\n";
      last = v.quote;
    }
    return out;
  };
  r << "## Fig. 2: packing fraction and coordination against pressure\n\n"
    << said({"z_exponent", "z_c", "z_2e3", "phi_2e3", "z_2e1"});
  fig("fig2_phi_z.png", "φ and Z (over all mobile grains, and the backbone) against p, mean ± standard error over seeds, with the fits");
  r << "Z is counted three ways: over **all mobile grains** (floaters counted: the paper's Z, whose Z_c lies below "
       "4 because of its floaters; the rows above), over the **backbone** (rattlers, grains with fewer than "
    << kBackboneMinContacts << " = d + 1 force-bearing contacts, removed repeatedly: a frictionless disc needs three "
       "non-collinear contacts to be stably held), and the cells' own /stats/z (fewer than "
    << cells[kMain].rattler_min_contacts << " contacts removed, `packing.rattler_min_contacts`, the static solve's rule). "
       "The backbone is the isostatic count: with Z_c free it gives Z_c = "
    << fm({free_backbone.offset, free_backbone.offset_error}) << ", a = " << fm({free_backbone.fit.slope, free_backbone.fit.slope_error})
    << " (isostatic: 2d = 4).\n\n";
  r << "| p [N/m] | seeds | φ ± s.e. | φ ± (s.e. ⊕ protocol) | Z, all mobile grains | Z, backbone (< " << kBackboneMinContacts
    << ") | /stats/z (< " << cells[kMain].rattler_min_contacts << ") | backbone rattlers / N |\n"
       "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < np; ++p)
    r << "| " << fmt(kPressures[p]) << " | " << cells[p].n << " | " << fm(cells[p].phi) << " | " << fm(phi_compared[p])
      << " | " << fm(cells[p].z_all) << " | " << fm(cells[p].z_backbone) << " | " << fm(cells[p].z) << " | "
      << fm(cells[p].backbone_rattlers) << " |\n";
  r << "\n## Fig. 3: the transient at 2·10³ N/m\n\n*Paper:* σ_yy(x = 1, y, t) below the force: a first maximum A at the "
       "front, a fast oscillation, a slow relaxation B, the reflected peak A′ and the relaxation B′; A smaller at "
       "larger depth.\n\n";
  fig("fig3_probes_mean.png", "σ_yy l/f at the probes, mean over realisations (band: standard error), with the mean A, B, A′, B′");
  r << "| depth [l] | A [µs] | B [µs] | A′ [µs] | B′ [µs] | σ_yy l/f at A |\n| --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < main.events.size(); ++p) {
    r << "| " << fmt(main.probe_depth[p]);
    for (int e = 0; e < 4; ++e) r << " | " << fm({main.events[p][e].value * 1e6, main.events[p][e].error * 1e6});
    r << " | " << fm(main.event_values[p][0]) << " |\n";
  }
  r << "\n*One realisation* (`granwave figures` on realisation 0: its probes with the events, its spectra, its "
       "static profiles and widths):\n\n";
  for (const auto& png : pngs(figs + "/realisation_0", dir))
    r << image(png, figure_caption(fs::path(png).stem().string()) + ", realisation 0 (seed " + std::to_string(plan.seed) + ")");
  r << "## Fig. 4: the static response at 2·10³ N/m, L = " << L(1) << "\n\n" << said({"width_simulation", "width_elastic"});
  r << "The paper's elastic W/|y| is Flamant's half-plane: its FWHM is 2√(√2 − 1) |y| = 1.2872 |y| at every depth "
       "for a point force, whatever ν. A finite layer fitted down to its clamped base is narrower and the strip "
       "(the force inside the body) wider. Elastic W/|y| by the same FWHM measure, fitted through the origin over "
       "depths 2 l … h₀ − 2 l:\n\n"
       "| reference | the paper's geometry (L = " << fmt(pg.size) << " l, force at the centre, depths " << fmt(pg.depths.front())
    << " … " << fmt(pg.depths.back()) << " l, ν = " << fmt(pg.nu) << ") | this run's geometry (L = " << L(1)
    << ", ν = " << fmt(number(at(main.summary, {"geometry", "nu"})), 3) << ") | misfit of σ_yy (noise removed), this run |\n"
       "| --- | --- | --- | --- |\n"
       "| half-plane (Flamant) | " << fmt(pg.half_plane) << " | | |\n";
  auto elastic_of = [&](const std::string& name) {
    return main.elastic_width.count(name) ? main.elastic_width.at(name) : kNaN;
  };
  auto rms_of = [&](const CaseResult& c, const std::string& name) {
    return c.elastic_rms.count(name) ? c.elastic_rms.at(name) : kNaN;
  };
  r << "| layer_rough | " << fmt(pg.layer) << " | " << fmt(elastic_of("layer_rough")) << " | "
    << fmt(rms_of(main, "layer_rough"), 3) << " |\n| strip_rough | " << fmt(pg.strip) << " | "
    << fmt(elastic_of("strip_rough")) << " | " << fmt(rms_of(main, "strip_rough"), 3) << " |\n";
  for (const auto& [name, w] : main.elastic_width)
    if (name != "layer_rough" && name != "strip_rough")
      r << "| " << name << " | | " << fmt(w) << " | " << fmt(rms_of(main, name), 3) << " |\n";
  r << "| simulation (mean field) | | " << fm(main.width) << " | |\n";
  r << "\nFollows: the " << at(main.summary, {"elastic", "follows"}).dump() << " reference; best joint fit below the "
    << "force: " << at(main.summary, {"fits", "below", "best"}).dump() << ".\n\n";
  for (const auto& png : pngs(figs + "/fig4_mean", dir))
    r << image(png, figure_caption(fs::path(png).stem().string()) + ", mean of " +
                        std::to_string(main_case->realizations) + " realisations");
  r << "## Fig. 5a: frictional grains, rough walls, L = " << L(2) << "\n\n"
    << said({"width_pressure_dependence", "width_pressures"});
  fig("fig5a_profiles.png", "σ_yy l/f at three depths for the five pressures (symbols) and the rough-wall strip solution (lines)");
  fig("fig5_width.png", "W/|y| against p: Fig. 5a (μ = 0.3, rough) and 5b (μ = 0, smooth reference)");
  r << "| p [N/m] | W/\\|y\\| μ = 0.3 | RMS vs strip_rough | W/\\|y\\| μ = 0 | RMS vs strip_smooth | wall \\|σ_xy\\| l/f, μ = 0 | μ = 0.3 |\n"
       "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < np; ++p) {
    const auto& a = of(static_cast<int>(p), 2, 0.3, "static");
    const auto& b = of(static_cast<int>(p), 2, 0.0, "static");
    r << "| " << fmt(kPressures[p]) << " | " << fm(a.width) << " | " << fmt(rms_of(a, "strip_rough"), 3) << " | "
      << fm(b.width) << " | " << fmt(rms_of(b, "strip_smooth"), 3) << " | " << fm(b.wall_shear) << " | " << fm(a.wall_shear)
      << " |\n";
  }
  r << "\nThe pressure dependence: a weighted line through the five W/|y| (μ = 0.3) against log₁₀ p has the slope "
    << fm({w_trend.slope, w_trend.slope_error}) << ", so |d(W/|y|)/d log₁₀ p| < "
    << analysis::format_measured({std::abs(w_trend.slope) + 2.0 * w_trend.slope_error, 0.0})
    << " at 2σ over the four decades.\n\n";
  r << "## Fig. 5b: frictionless grains, smooth-wall reference, L = " << L(2) << "\n\n*Paper:* "
    << pt("realizations_smooth") << " realisations; a small pressure dependence, better agreement with the smooth-wall "
       "solution at the lowest pressure; a shear stress at the walls of frozen grains that grows with pressure.\n\n";
  fig("fig5b_profiles.png", "σ_yy l/f at three depths for the five pressures, μ = 0, and the smooth-wall strip solution");
  fig("fig5b_wall_shear.png", "fitted peak |σ_xy| l/f on the row nearest the bottom wall against p");
  r << "## Finite size at 2·10³ N/m\n\n*Paper:* L = 40 … 120 l: no appreciable size effect on σ_yy, slight effects on "
       "σ_xx and σ_xy saturating above 80 l.\n\n| L | W/\\|y\\| | realisations |\n| --- | --- | --- |\n";
  for (int t = 1; t <= 3; ++t)
    r << "| " << L(t) << " | " << fm(w_size[t - 1]) << " | "
      << (t == 1 ? main_case : plan.find(kMain, t, 0.3, "static"))->realizations << " |\n";
  r << "\nΔ(a, b) = ‖σ_a − σ_b‖/‖σ_b‖ over the rows below the force, |x| ≤ " << fmt(half) << " l:\n\n"
       "| component | Δ(L₁, L₂) | Δ(L₂, L₃) |\n| --- | --- | --- |\n";
  for (const auto& [comp, d] : diff) r << "| " << comp << " | " << fmt(d.first, 3) << " | " << fmt(d.second, 3) << " |\n";
  r << "\n";
  fig("size_profiles.png", "σ_xx, σ_yy, σ_xy l/f at one depth for L₁, L₂, L₃");

  r << "## Where granwave differs from the paper, and why\n\n";
  const std::string phi_hi = "φ at " + fmt(kPressures[kMain]) + " N/m", phi_lo = "φ at " + fmt(kPressures[0]) + " N/m";
  r << "- " << analysis::row_sentence(row(phi_hi)) << "; " << analysis::row_sentence(row(phi_lo)) << "; "
    << analysis::row_sentence(row("Z at " + fmt(kPressures[kMain]) + " N/m")) << ". From 2·10¹ to 2·10³ N/m our φ grows "
       "by " << fmt(cells[kMain].phi.value - cells[0].phi.value, 3) << ", the paper's by "
    << fmt(pv("phi_2e3").value - pv("phi_2e1").value, 3) << ": the paper's packings compress more over the same "
       "pressures, which no preparation protocol does at a fixed contact law (φ − φ_J ∝ p^{2/3} for Hertz, set by "
       "the stiffness C_n = 4G/(1−ν)); it points to a different pressure or stiffness scale (the paper quotes "
       "2·10³ N/m as \"10 MPa in 3D\") or size distribution (the paper's R = 0.1 ± 0.01 mm, ours 0.09 and 0.11 mm "
       "in equal numbers). The preparation moves φ by ±" << fmt(analysis::kPhiProtocolSpread) << " (granwave's own "
       "shaking design, `packing.protocol = \"shake\"`, against the quench, bench/results/2026-12-22.md): that "
       "spread is in the error of every φ row, and it moves the jamming point, not φ's growth with p.\n";
  r << "- " << analysis::row_sentence(row("W/|y| (simulation) at 2·10³ N/m")) << ". "
    << analysis::row_sentence(row("W/|y| (elastic, half-plane, the paper's depths)"))
    << ": the paper's elastic width is the half-plane's, and a finite body changes it (the paper's geometry: layer "
    << fmt(pg.layer, 3) << ", strip " << fmt(pg.strip, 3) << "). The measured field follows the "
    << at(main.summary, {"elastic", "follows"}).dump() << " (misfit of σ_yy, noise removed, " << fmt(rms_of(main, "strip_rough"), 3)
    << " against the rough strip, " << fmt(rms_of(main, "layer_rough"), 3) << " against the rough layer); its W/|y|, "
    << fm(main.width) << " against the rough strip's " << fmt(elastic_of("strip_rough")) << " in this run's geometry, is "
    << analysis::gap_words(main.width, {elastic_of("strip_rough"), 0.0}) << ". Size: W/|y| = ";
  for (int t = 1; t <= 3; ++t) r << fm(w_size[t - 1]) << " at L = " << L(t) << (t < 3 ? ", " : "");
  r << ". Width measure: granwave's W is the full width at half maximum of a smooth peak (Pearson VII with the box's "
       "periodic images) fitted to each row of the coarse-grained mean σ_yy (cell l), W/|y| its slope through the origin "
       "over every analysed depth, its error the jackknife's over realisations (docs/estimators.md); the paper says "
       "\"the half-amplitude spread\" and not how it fitted: W = a + k|y| on the mean field's widths gives k = "
    << fm({number(at(main.summary, {"statics", "width_slope_below_affine"})),
           number(at(main.summary, {"statics", "width_slope_below_affine_error"}))})
    << " with a = " << fmt(number(at(main.summary, {"statics", "width_slope_below_intercept_l"})), 3) << " l.\n";
  {
    namespace el = analysis::elastic;
    el::ElasticProblem base;
    base.width = number(at(main.summary, {"geometry", "lx_l"}));
    const double h0 = number(at(main.summary, {"geometry", "force_height_l"}));
    const double H = number(at(main.summary, {"geometry", "strip_height_l"}));
    r << "\n  Elastic W/|y| of this run's geometry (L_x = " << fmt(base.width, 3) << " l, force " << fmt(h0, 3)
      << " l above the bottom wall, walls " << fmt(H, 3) << " l apart) against ν, same FWHM measure, depths 2 l … h₀ − 2 l "
         "(the half-plane's does not depend on ν):\n\n  | ν | layer, rough | strip, rough | layer, smooth | strip, smooth |\n"
         "  | --- | --- | --- | --- | --- |\n";
    for (double nu : {0.1, 0.2, pv("nu_e").value, 0.4}) {
      r << "  | " << fmt(nu) << " |";
      for (auto [kind, walls] : {std::pair{el::ElasticProblem::Kind::Layer, el::ElasticProblem::Walls::Rough},
                                 {el::ElasticProblem::Kind::Strip, el::ElasticProblem::Walls::Rough},
                                 {el::ElasticProblem::Kind::Layer, el::ElasticProblem::Walls::Smooth},
                                 {el::ElasticProblem::Kind::Strip, el::ElasticProblem::Walls::Smooth}}) {
        el::ElasticProblem q = base;
        q.kind = kind, q.walls = walls, q.nu = nu;
        q.height = kind == el::ElasticProblem::Kind::Layer ? h0 : H;
        if (kind == el::ElasticProblem::Kind::Strip) q.force_height = h0;
        double k = kNaN;
        try {
          if (std::isfinite(q.width) && std::isfinite(q.height)) k = elastic_width_slope(q);
        } catch (const InputError&) {
        }
        r << " " << fmt(k, 3) << " |";
      }
      r << "\n";
    }
    r << "\n";
  }
  r << "- **Fig. 5b, frictionless**: the response of one frictionless packing fluctuates far more than a frictional "
       "one, and the more so the lower the pressure (Z nearer 4): W/|y| of the mean field at 2·10¹ N/m is "
    << fm(w5b[0]) << ", and the smooth-wall elastic reference's misfit (noise removed) is "
    << fmt(smooth_rms(0), 3) << " at 2·10¹ N/m against " << fmt(smooth_rms(4), 3) << " at 2·10⁵ N/m (the paper: best "
       "at the lowest pressure). A response that becomes elastic only beyond a length growing as Z → 4 would give "
       "this (Ellenbroek, Somfai, van Hecke & van Saarloos, PRL 97, 258001 (2006)); "
    << plan.find(0, 2, 0.0, "static")->realizations << " realisations cannot say more (the paper used "
    << pt("realizations_smooth") << ").\n";
  r << "- Every other row marked **no** is at this scale's sizes and realisations: L = " << L(1) << " for Figs. 2-4 "
       "and " << L(2) << " for Fig. 5.\n\n";
  r << "## Beyond the paper\n\n";
  r << "- **Wave speed against pressure**: not a claim of the paper, which states no exponent; it cites effective-"
       "medium moduli of 3D packings (" << analysis::paper_value("emt_moduli_exponent").where << ": “"
    << analysis::paper_value("emt_moduli_exponent").quote << "”), whence c = √(M/ρ) ∝ p^{"
    << fmt(speed_reference.value, 3) << "}, a 3D effective-medium figure tried on our 2D packings. Fitted only over the "
       "pressures where Hertz holds, whose cells prepare does not warn about (w/R of ⟨f⟩ ≤ " << fmt(hertz_warn_overlap)
    << "): b = " << fm({fit_c.slope, fit_c.slope_error}) << " over " << hertz_p.size() << " pressures, "
    << analysis::gap_words({fit_c.slope, fit_c.slope_error}, speed_reference) << " from " << fmt(speed_reference.value, 3)
    << ".\n\n";
  fig("fig3_speed.png", "front wave speed against p, mean ± standard error, the fit over the pressures where Hertz holds, and p^{1/6} through 2·10³ N/m");
  r << "| p [N/m] | c [m/s] | realisations | w/R of ⟨f⟩ | in the fit |\n| --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < np; ++p)
    r << "| " << fmt(kPressures[p]) << " | " << fm(speed[p]) << " | "
      << plan.find(static_cast<int>(p), 1, 0.3, "hybrid")->realizations << " | " << fmt(cells[p].overlap, 3) << " | "
      << (cells[p].hertz ? "yes" : "no: past Hertz") << " |\n";
  r << "\n- The frictional isostatic point (issue 11 §4): packings prepared with friction (`packing.friction`) and "
       "their stress response against Z − Z_c are in the source tree's examples/paper/isostatic.md, made by "
       "scripts/isostatic.py.\n\n";
  r << "## Not done here\n\n- The paper's texture tensor and orientational order parameter.\n";
  io::TextFile f(dir + "/report.md");
  f.write(r.str());
  f.commit();
}

}  // namespace granwave::cli::paper

// `granwave paper`'s report.md and paper.json from its findings (paper_findings.h): the table of
// the paper against granwave, the sections of report.md, the numbers of paper.json.
#include "studies/paper_report_md.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/number_text.h"
#include "analysis/paper_report.h"
#include "analysis/paper_values.h"
#include "analysis/report.h"
#include "granwave_version.h"
#include "io/text_file.h"
#include "sim/prepare.h"
#include "studies/paper_findings.h"
#include "studies/paper_results.h"

namespace granwave::studies::paper {

namespace {

namespace fs = std::filesystem;
using analysis::PaperRow;

Json jnum(double v) { return std::isfinite(v) ? Json(v) : Json(); }
Json jm(const Measured& m) { return Json{{"value", jnum(m.value)}, {"error", jnum(m.error)}}; }

std::string fmt(double v, int precision = 4) { return analysis::detail::num(v, precision); }
std::string fm(const Measured& m) { return analysis::format_measured(m); }

/// The paper's value of a key of scenes/paper/paper_values.json, and its text as printed.
Measured pv(const std::string& key) { return analysis::paper_value(key).measured; }
std::string pt(const std::string& key) { return analysis::paper_value(key).shown(); }

/// An integer's digits in groups of three ("20000" → "20 000").
std::string grouped(const std::string& digits) {
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ' ';
    out += digits[i];
  }
  return out;
}

/// The side of `tile` cells, as the report writes it.
std::string length_text(const Findings& f, int tile) { return fmt(f.cell_l * tile, 3) + " l"; }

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

// --- The table: the paper against granwave, row by row ------------------------------------------

/// Fig. 2 and its text. The paper's Z counts its floaters ("Z_c a little smaller than 4, because
/// of the existence of floaters"): its rows compare with Z over all mobile grains. Its φ is one
/// protocol's; ours carries the spread that the protocol alone makes (kPhiProtocolSpread).
void add_fig2_rows(const Findings& f, std::vector<PaperRow>& rows) {
  const auto& cells = f.cells;
  for (int p = kMain; p >= 0; --p) {
    const std::string phi_key = "phi_" + kPressureNames[p].substr(1), z_key = "z_" + kPressureNames[p].substr(1);
    rows.push_back(analysis::make_row("Fig. 2", "φ at " + fmt(kPressures[p]) + " N/m", pt(phi_key), pv(phi_key),
                                      f.phi_compared[p],
                                      std::to_string(cells[p].n) + " seeds of N = " + std::to_string(f.plan->scale.n_cell) +
                                          ": s.e. " + fmt(cells[p].phi.error, 2) + " ⊕ protocol spread " +
                                          fmt(analysis::kPhiProtocolSpread) + " (bench/results/2026-12-22.md)"));
    rows.push_back(analysis::make_row("Fig. 2", "Z at " + fmt(kPressures[p]) + " N/m", pt(z_key), pv(z_key), cells[p].z_all,
                                      "all mobile grains, floaters counted (as the paper's); backbone " +
                                          fm(cells[p].z_backbone)));
  }
  rows.push_back(analysis::make_row("Fig. 2", "a in Z − Z_c ∼ p^a, Z_c = " + pt("z_c"), pt("z_exponent"), pv("z_exponent"),
                                    {f.z_fit.slope, f.z_fit.slope_error}, "Z over all mobile grains"));
  rows.push_back(analysis::make_row("Fig. 2", "Z_c with Z_c free", pt("z_c"), pv("z_c"), {f.z_free.offset, f.z_free.offset_error},
                                    "Z over all mobile grains; then a = " + fm({f.z_free.fit.slope, f.z_free.fit.slope_error})));
}

/// Fig. 3: the transient at 2·10³ N/m; Fig. 4b: its static width against the paper's and Flamant's.
void add_fig3_fig4_rows(const Findings& f, std::vector<PaperRow>& rows) {
  const CaseResult& main = f.main_result();
  rows.push_back(analysis::make_yes_no_row("Fig. 3a", "first maximum A smaller at larger depth", true, f.a_decreases,
                                           std::to_string(main.events.size()) + " probes, mean over " +
                                               std::to_string(f.plan->find(kMain, 1, 0.3, "hybrid")->realizations) +
                                               " realisations (table below)"));
  rows.push_back(analysis::make_yes_no_row("Fig. 3a", "A, B, A′, B′ at every probe", true, f.all_events, "offline event rules"));
  rows.push_back(analysis::make_yes_no_row("Fig. 3b", "a single peak of σ_yy at every depth", true, main.single_peak,
                                           "mean field at 2·10³ N/m, L = " + length_text(f, 1)));
  rows.push_back(analysis::make_row("Fig. 4b", "W/|y| (simulation) at 2·10³ N/m", pt("width_simulation"),
                                    pv("width_simulation"), main.width,
                                    "W = FWHM of the width model fitted to σ_yy, W = k|y| below the force, jackknife over realisations (docs/estimators.md), L = " + length_text(f, 1) + "; " +
                                        convergence_note(main)));
  const PaperGeometry& pg = f.geometry;
  rows.push_back(analysis::make_row("Fig. 4b", "W/|y| (elastic, half-plane, the paper's depths)", pt("width_elastic"),
                                    pv("width_elastic"), {pg.half_plane, 0.0},
                                    "Flamant, FWHM 2√(√2−1) = 1.2872 for a point force; Gaussian load s = " +
                                        fmt(pg.load_width) + " l, depths " + fmt(pg.depths.front()) + " … " +
                                        fmt(pg.depths.back()) + " l"));
}

/// Fig. 5a, 5b: the widths at every pressure, their trend, the wall shear, the smooth-wall fit.
void add_fig5_rows(const Findings& f, std::vector<PaperRow>& rows) {
  for (std::size_t p = 0; p < kPressures.size(); ++p)
    rows.push_back(analysis::make_row("Fig. 5a", "W/|y| at " + fmt(kPressures[p]) + " N/m", pt("width_pressures"),
                                      pv("width_pressures"), f.width_rough[p],
                                      "μ = 0.3, rough walls, L = " + length_text(f, 2) + "; " +
                                          convergence_note(f.of(static_cast<int>(p), 2, 0.3, "static"))));
  rows.push_back(analysis::make_bound_row("Fig. 5a", "d(W/|y|)/d log₁₀ p", pt("width_pressure_dependence"),
                                          {f.width_trend.slope, f.width_trend.slope_error}, "d(W/|y|)/d log₁₀ p",
                                          "weighted line through the five W/|y|; agrees when consistent with 0 at 2σ"));
  std::optional<bool> shear_grows;
  if (std::isfinite(f.shear_fit.slope)) shear_grows = f.shear_fit.slope > 2.0 * f.shear_fit.slope_error;
  rows.push_back(analysis::make_yes_no_row(
      "Fig. 5b", "wall shear stress grows with p (μ = 0)", true, shear_grows,
      "fitted peak |σ_xy|·l/f [1] on the row nearest the bottom wall ∝ p^" + fm({f.shear_fit.slope, f.shear_fit.slope_error})));
  std::optional<bool> low_better;
  if (std::isfinite(f.smooth_misfit(0)) && std::isfinite(f.smooth_misfit(4))) low_better = f.smooth_misfit(0) < f.smooth_misfit(4);
  rows.push_back(analysis::make_yes_no_row("Fig. 5b", "smooth-wall elastic fits best at the lowest p", true, low_better,
                                           "misfit of σ_yy (noise removed) against strip_smooth: " + fmt(f.smooth_misfit(0), 3) +
                                               " at 2·10¹, " + fmt(f.smooth_misfit(4), 3) + " at 2·10⁵ N/m"));
}

/// Finite size: σ_xx and σ_xy saturate, σ_yy the least sensitive.
void add_size_rows(const Findings& f, std::vector<PaperRow>& rows) {
  const auto& diff = f.size_difference;
  auto saturates = [&](const std::string& comp) -> std::optional<bool> {
    const auto [a, b] = diff.at(comp);
    if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    return b < a;
  };
  rows.push_back(analysis::make_yes_no_row("size", "σ_xx saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", true, saturates("sigma_xx"),
                                           "Δ = " + fmt(diff.at("sigma_xx").first, 3) + ", " + fmt(diff.at("sigma_xx").second, 3) +
                                               " (L = " + length_text(f, 1) + ", " + length_text(f, 2) + ", " + length_text(f, 3) + ")"));
  rows.push_back(analysis::make_yes_no_row("size", "σ_xy saturates: Δ(L₂, L₃) < Δ(L₁, L₂)", true, saturates("sigma_xy"),
                                           "Δ = " + fmt(diff.at("sigma_xy").first, 3) + ", " + fmt(diff.at("sigma_xy").second, 3)));
  std::optional<bool> yy_least;
  if (std::isfinite(diff.at("sigma_yy").first) && std::isfinite(diff.at("sigma_xx").first) &&
      std::isfinite(diff.at("sigma_xy").first))
    yy_least = diff.at("sigma_yy").first < std::min(diff.at("sigma_xx").first, diff.at("sigma_xy").first);
  rows.push_back(analysis::make_yes_no_row("size", "σ_yy the least size-sensitive component", true, yy_least,
                                           "Δ(L₁, L₂) of σ_yy = " + fmt(diff.at("sigma_yy").first, 3)));
}

std::vector<PaperRow> paper_rows(const Findings& f) {
  std::vector<PaperRow> rows;
  add_fig2_rows(f, rows);
  add_fig3_fig4_rows(f, rows);
  add_fig5_rows(f, rows);
  add_size_rows(f, rows);
  return rows;
}

// --- paper.json: what scripts/paper_plots.py draws ------------------------------------------------

void write_paper_json(const Findings& f) {
  const Plan& plan = *f.plan;
  Json pj;
  pj["format"] = "granwave-paper/3";
  pj["scale"] = plan.scale.name;
  pj["granwave_version"] = GRANWAVE_VERSION;
  pj["git_hash"] = GRANWAVE_GIT_HASH;
  pj["paper_values"] = analysis::paper_values_file();
  pj["pressures_N_per_m"] = kPressures;
  pj["cell_grains"] = plan.scale.n_cell;
  pj["cell_l"] = jnum(f.cell_l);
  pj["backbone_min_contacts"] = kBackboneMinContacts;
  for (std::size_t p = 0; p < kPressures.size(); ++p) {
    const CellStats& cell = f.cells[p];
    Json c;
    c["phi"] = jm(cell.phi), c["phi_compared"] = jm(f.phi_compared[p]), c["z"] = jm(cell.z);
    c["z_all"] = jm(cell.z_all), c["z_backbone"] = jm(cell.z_backbone);
    c["rattler_fraction"] = jm(cell.rattler_fraction), c["backbone_rattler_fraction"] = jm(cell.backbone_rattlers);
    c["rattler_min_contacts"] = cell.rattler_min_contacts, c["seeds"] = cell.n;
    c["overlap_ratio"] = jnum(cell.overlap), c["hertz"] = cell.hertz;
    pj["cells"].push_back(c);
    pj["speed_front_m_per_s"].push_back(jm(f.speed[p]));
    pj["width_rough"].push_back(jm(f.width_rough[p]));
    pj["width_smooth"].push_back(jm(f.width_smooth[p]));
    pj["wall_shear_smooth"].push_back(jm(f.wall_shear[p]));
    pj["wall_shear_rough"].push_back(jm(f.of(static_cast<int>(p), 2, 0.3, "static").wall_shear));
    pj["case_transient"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 1, 0.3, "hybrid")));
    pj["case_rough"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 2, 0.3, "static")));
    pj["case_smooth"].push_back(plan.case_dir(*plan.find(static_cast<int>(p), 2, 0.0, "static")));
  }
  pj["fit_z_all"] = {{"zc", f.zc}, {"a", jnum(f.z_fit.slope)}, {"a_error", jnum(f.z_fit.slope_error)},
                     {"ln_A", jnum(f.z_fit.intercept)}};
  pj["fit_z_all_free"] = {{"zc", jnum(f.z_free.offset)}, {"a", jnum(f.z_free.fit.slope)}, {"ln_A", jnum(f.z_free.fit.intercept)}};
  pj["fit_z_backbone_free"] = {{"zc", jnum(f.z_backbone_free.offset)}, {"a", jnum(f.z_backbone_free.fit.slope)},
                               {"ln_A", jnum(f.z_backbone_free.fit.intercept)}};
  pj["fit_speed"] = {{"b", jnum(f.speed_fit.slope)}, {"b_error", jnum(f.speed_fit.slope_error)}, {"ln_A", jnum(f.speed_fit.intercept)},
                     {"pressures_N_per_m", f.hertz_pressures}, {"reference_b", f.speed_reference.value},
                     {"description", "c = A p^b over the pressures where Hertz holds (w/R <= " + fmt(hertz_warn_overlap) +
                                         "); reference_b: half the effective-medium moduli exponent the paper cites "
                                         "(3D), beyond the paper"}};
  pj["width_trend"] = {{"slope", jnum(f.width_trend.slope)}, {"slope_error", jnum(f.width_trend.slope_error)}};
  const PaperGeometry& pg = f.geometry;
  pj["elastic_paper_geometry"] = {{"size_l", pg.size}, {"load_width_l", pg.load_width}, {"depths_l", pg.depths},
                                  {"half_plane", jnum(pg.half_plane)}, {"layer_rough", jnum(pg.layer)},
                                  {"strip_rough", jnum(pg.strip)}, {"nu", pg.nu}};
  pj["case_size"] = Json::array();
  for (const std::string& h5 : f.size_h5) pj["case_size"].push_back(fs::path(h5).parent_path().string());
  pj["size_l"] = {jnum(f.cell_l), jnum(2 * f.cell_l), jnum(3 * f.cell_l)};
  io::TextFile out(plan.dir + "/paper.json");
  out.write(pj.dump(1) + "\n");
  out.commit();
}

// --- report.md: its prose quotes the rows of its table (row_sentence) and the numbers of its
// other tables, never a number of its own --------------------------------------------------------

/// The PNG files of a folder, sorted, as paths relative to `base`.
std::vector<std::string> pngs(const std::string& folder, const std::string& base) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".png") out.push_back(fs::relative(e.path(), base).string());
  std::sort(out.begin(), out.end());
  return out;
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

/// report.md, section by section.
class ReportMd {
 public:
  ReportMd(const Findings& f, const std::vector<PaperRow>& rows, std::string figures_note)
      : f_(f), plan_(*f.plan), rows_(rows), note_(std::move(figures_note)), figs_(plan_.dir + "/figures") {}

  std::string text(const Timing& timing) {
    header(timing);
    fig2();
    fig3();
    fig4();
    fig5();
    size();
    differences();
    beyond();
    r_ << "## Not done here\n\n- The paper's texture tensor and orientational order parameter.\n";
    return r_.str();
  }

 private:
  const Findings& f_;
  const Plan& plan_;
  const std::vector<PaperRow>& rows_;
  const std::string note_;
  const std::string figs_;
  std::ostringstream r_;

  std::string L(int tile) const { return length_text(f_, tile); }
  const Case& main_case() const { return *plan_.find(kMain, 1, 0.3, "hybrid"); }
  const PaperRow& row(const std::string& quantity) const {
    for (const auto& x : rows_)
      if (x.quantity == quantity) return x;
    throw std::logic_error("paper report: no row '" + quantity + "'");
  }
  /// A figure of <out>/figures, or a line saying it was not drawn.
  void fig(const std::string& name, const std::string& caption) {
    if (fs::exists(figs_ + "/" + name)) r_ << image("figures/" + name, caption);
    else r_ << "*(" << name << " not drawn" << note_ << ")*\n\n";
  }
  /// The paper's words of these values, each quote once.
  static std::string said(std::initializer_list<const char*> keys) {
    std::string out, last;
    for (const char* k : keys) {
      const auto& v = analysis::paper_value(k);
      if (v.quote == last) continue;
      out += "*Paper* (" + v.where + "): “" + v.quote + "”\n\n";
      last = v.quote;
    }
    return out;
  }

  void header(const Timing& timing);
  void fig2();
  void fig3();
  void fig4();
  void fig5();
  void size();
  void differences();
  void elastic_against_nu();
  void beyond();
};

void ReportMd::header(const Timing& timing) {
  auto& r = r_;
  int agreeing = 0, differing = 0, unknown = 0;
  for (const auto& x : rows_)
    (x.agreement == analysis::Agreement::yes ? agreeing : x.agreement == analysis::Agreement::no ? differing : unknown)++;
  r << "# The paper reproduced: `granwave paper --scale " << plan_.scale.name << "`\n\n";
  r << "Gland, Wang & Makse, *Numerical Study of the Stress Response of Two-Dimensional Dense Granular Packings*, "
       "against granwave " GRANWAVE_VERSION " (" GRANWAVE_GIT_HASH "). The paper's values and their words are "
       "those of " << analysis::paper_values_file() << ".\n\n";
  r << "- Scale `" << plan_.scale.name << "`: periodic cells of N = " << plan_.scale.n_cell << " (L = " << L(1)
    << "), Fig. 5 and the size study tile them (L = " << L(2) << ", " << L(3) << "). The paper's sizes are `--scale full` "
       "(N = 10⁴, L = " << pt("size_l") << " l; Fig. 5 at L = " << pt("size_fig5_l") << " l, N = 4·10⁴ by tiling — the "
       "paper writes N = " << grouped(pt("grains_fig5")) << " for L = " << pt("size_fig5_l") << " l there and N = "
    << grouped(pt("grains_saturation")) << " elsewhere; we keep L).\n";
  r << "- Preparation: each cell is compressed frictionless (`packing.protocol = \"quench\"`), which is the paper's "
       "protocol as it describes it (" << analysis::paper_value("preparation").where << ": “"
    << analysis::paper_value("preparation").quote << "”): its shaking is that frictionless compression. "
       "granwave's `packing.protocol = \"shake\"` (random kicks, kept when the pressure falls) is granwave's own "
       "design, not the paper's, and is not used here.\n";
  r << "- Realisations: Fig. 3/4 " << main_case().realizations << " (hybrid: the transient, then the static solve), "
       "wave speed at the other pressures " << plan_.find(0, 1, 0.3, "hybrid")->realizations << ", Fig. 5a "
    << plan_.find(kMain, 2, 0.3, "static")->realizations << ", Fig. 5b " << plan_.find(kMain, 2, 0.0, "static")->realizations
    << " (paper: " << pt("realizations_main") << ", " << pt("realizations_rough") << ", " << pt("realizations_smooth")
    << "), size L₃ " << plan_.find(kMain, 3, 0.3, "static")->realizations << " (static solves). Realisation k of every "
       "case at a pressure is the same packing (seed " << plan_.seed << " + k).\n";
  r << "- Cost (this command and its processes, CPU = user + system): " << fmt(timing.total_wall, 3) << " s wall, "
    << fmt(timing.total_cpu, 3) << " s CPU over the " << timing.invocations << " invocation(s) that made this folder, "
    << "the last " << fmt(timing.wall, 3) << " s wall, " << fmt(timing.cpu, 3) << " s CPU; " << omp_get_num_procs()
    << " cores, load average " << fmt(load_average(), 3) << " at the end (wall times on a shared machine are "
       "noise; the CPU time is not)" << note_ << ".\n";
  r << "- agree? is yes when |paper − granwave| ≤ 2σ, σ = √(σ_paper² + σ_granwave²) (analysis/paper_report.h); a "
       "paper number quoted without error carries half a unit of its last digit; a yes/no agrees when the answers "
       "are the same; a claim without a number (\"no appreciable …\") agrees when granwave's effect is consistent "
       "with none at 2σ, and granwave's column gives its 2σ bound. σ_granwave is the standard error over "
       "realisations (or the fit's, whichever is larger), for φ combined with the preparation protocol's spread "
       "±" << fmt(analysis::kPhiProtocolSpread) << " (bench/results/2026-12-22.md).\n\n";
  r << "## Paper against granwave\n\n" << agreeing << " agree, " << differing << " differ, " << unknown
    << " cannot be judged.\n\n" << analysis::rows_markdown(rows_) << "\n";
}

void ReportMd::fig2() {
  auto& r = r_;
  const auto& cells = f_.cells;
  r << "## Fig. 2: packing fraction and coordination against pressure\n\n"
    << said({"z_exponent", "z_c", "z_2e3", "phi_2e3", "z_2e1"});
  fig("fig2_phi_z.png", "φ and Z against p, mean over seeds with error bars: φ's standard error ⊕ the preparation protocol's spread; Z over all mobile grains (as the paper's, floaters counted) and over the backbone (grains with fewer than " + std::to_string(kBackboneMinContacts) + " contacts removed), with the fits of Z − Z_c ∝ p^a and the paper's values (squares, dotted)");
  r << "Z is counted three ways: over **all mobile grains** (floaters counted: the paper's Z, whose Z_c lies below "
       "4 because of its floaters; the rows above), over the **backbone** (rattlers, grains with fewer than "
    << kBackboneMinContacts << " = d + 1 force-bearing contacts, removed repeatedly: a frictionless disc needs three "
       "non-collinear contacts to be stably held), and the cells' own /stats/z (fewer than "
    << cells[kMain].rattler_min_contacts << " contacts removed, `packing.rattler_min_contacts`, the static solve's rule). "
       "The backbone is the isostatic count: with Z_c free it gives Z_c = "
    << fm({f_.z_backbone_free.offset, f_.z_backbone_free.offset_error}) << ", a = "
    << fm({f_.z_backbone_free.fit.slope, f_.z_backbone_free.fit.slope_error}) << " (isostatic: 2d = 4).\n\n";
  r << "| p [N/m] | seeds | φ ± s.e. | φ ± (s.e. ⊕ protocol) | Z, all mobile grains | Z, backbone (< " << kBackboneMinContacts
    << ") | /stats/z (< " << cells[kMain].rattler_min_contacts << ") | backbone rattlers / N |\n"
       "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < kPressures.size(); ++p)
    r << "| " << fmt(kPressures[p]) << " | " << cells[p].n << " | " << fm(cells[p].phi) << " | " << fm(f_.phi_compared[p])
      << " | " << fm(cells[p].z_all) << " | " << fm(cells[p].z_backbone) << " | " << fm(cells[p].z) << " | "
      << fm(cells[p].backbone_rattlers) << " |\n";
}

void ReportMd::fig3() {
  auto& r = r_;
  const CaseResult& main = f_.main_result();
  r << "\n## Fig. 3: the transient at 2·10³ N/m\n\n*Paper:* σ_yy(x = 1, y, t) below the force: a first maximum A at the "
       "front, a fast oscillation, a slow relaxation B, the reflected peak A′ and the relaxation B′; A smaller at "
       "larger depth.\n\n";
  fig("fig3_probes_mean.png", "σ_yy·l/f [1] at the probes (x = 1 l), 2·10³ N/m, mean over realisations (band: standard error), with the mean times of A, B, A′, B′ (error bar: their standard error)");
  r << "| depth [l] | A [µs] | B [µs] | A′ [µs] | B′ [µs] | σ_yy·l/f at A [1] |\n| --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < main.events.size(); ++p) {
    r << "| " << fmt(main.probe_depth[p]);
    for (int e = 0; e < 4; ++e) r << " | " << fm({main.events[p][e].value * 1e6, main.events[p][e].error * 1e6});
    r << " | " << fm(main.event_values[p][0]) << " |\n";
  }
  r << "\n*One realisation* (`granwave figures` on realisation 0: its probes with the events, its spectra, its "
       "static profiles and widths):\n\n";
  for (const auto& png : pngs(figs_ + "/realisation_0", plan_.dir))
    r << image(png, analysis::figure_caption(fs::path(png).stem().string()) + " Realisation 0 (seed " + std::to_string(plan_.seed) + ").");
}

void ReportMd::fig4() {
  auto& r = r_;
  const CaseResult& main = f_.main_result();
  const PaperGeometry& pg = f_.geometry;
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
  r << "| layer_rough | " << fmt(pg.layer) << " | " << fmt(value_of(main.elastic_width, "layer_rough")) << " | "
    << fmt(value_of(main.elastic_rms, "layer_rough"), 3) << " |\n| strip_rough | " << fmt(pg.strip) << " | "
    << fmt(value_of(main.elastic_width, "strip_rough")) << " | " << fmt(value_of(main.elastic_rms, "strip_rough"), 3) << " |\n";
  for (const auto& [name, w] : main.elastic_width)
    if (name != "layer_rough" && name != "strip_rough")
      r << "| " << name << " | | " << fmt(w) << " | " << fmt(value_of(main.elastic_rms, name), 3) << " |\n";
  r << "| simulation (mean field) | | " << fm(main.width) << " | |\n";
  r << "\nFollows: the " << at(main.summary, {"elastic", "follows"}).dump() << " reference; best joint fit below the "
    << "force: " << at(main.summary, {"fits", "below", "best"}).dump() << ".\n\n";
  for (const auto& png : pngs(figs_ + "/fig4_mean", plan_.dir))
    r << image(png, analysis::figure_caption(fs::path(png).stem().string()) + " Mean of " +
                        std::to_string(main_case().realizations) + " realisations.");
}

void ReportMd::fig5() {
  auto& r = r_;
  r << "## Fig. 5a: frictional grains, rough walls, L = " << L(2) << "\n\n"
    << said({"width_pressure_dependence", "width_pressures"});
  fig("fig5a_profiles.png", "σ_yy·l/f [1] at three depths (panels) for the five pressures (symbols, error bars: standard error of the ensemble mean) and the rough-wall strip solution (lines)");
  fig("fig5_width.png", "W/|y| against p: Fig. 5a (μ = 0.3, rough walls) and 5b (μ = 0, smooth reference), with the paper's slopes of Figs. 5a (dashed) and 4b (dotted)");
  r << "| p [N/m] | W/\\|y\\| μ = 0.3 | RMS vs strip_rough | W/\\|y\\| μ = 0 | RMS vs strip_smooth | wall \\|σ_xy\\|·l/f [1], μ = 0 | μ = 0.3 |\n"
       "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < kPressures.size(); ++p) {
    const auto& a = f_.of(static_cast<int>(p), 2, 0.3, "static");
    const auto& b = f_.of(static_cast<int>(p), 2, 0.0, "static");
    r << "| " << fmt(kPressures[p]) << " | " << fm(a.width) << " | " << fmt(value_of(a.elastic_rms, "strip_rough"), 3) << " | "
      << fm(b.width) << " | " << fmt(value_of(b.elastic_rms, "strip_smooth"), 3) << " | " << fm(b.wall_shear) << " | "
      << fm(a.wall_shear) << " |\n";
  }
  const analysis::LineFit& trend = f_.width_trend;
  r << "\nThe pressure dependence: a weighted line through the five W/|y| (μ = 0.3) against log₁₀ p has the slope "
    << fm({trend.slope, trend.slope_error}) << ", so |d(W/|y|)/d log₁₀ p| < "
    << analysis::format_measured({std::abs(trend.slope) + 2.0 * trend.slope_error, 0.0})
    << " at 2σ over the four decades.\n\n";
  r << "## Fig. 5b: frictionless grains, smooth-wall reference, L = " << L(2) << "\n\n*Paper:* "
    << pt("realizations_smooth") << " realisations; a small pressure dependence, better agreement with the smooth-wall "
       "solution at the lowest pressure; a shear stress at the walls of frozen grains that grows with pressure.\n\n";
  fig("fig5b_profiles.png", "σ_yy·l/f [1] at three depths (panels) for the five pressures, μ = 0, and the smooth-wall strip solution (lines)");
  fig("fig5b_wall_shear.png", "fitted peak |σ_xy|·l/f [1] on the row nearest the bottom wall against p");
}

void ReportMd::size() {
  auto& r = r_;
  r << "## Finite size at 2·10³ N/m\n\n*Paper:* L = " << pt("size_l") << " … " << pt("size_largest_l")
    << " l: no appreciable size effect on σ_yy, slight effects on σ_xx and σ_xy saturating above "
    << pt("size_saturation_l") << " l.\n\n| L | W/\\|y\\| | realisations |\n| --- | --- | --- |\n";
  for (int t = 1; t <= 3; ++t)
    r << "| " << L(t) << " | " << fm(f_.width_size[t - 1]) << " | "
      << (t == 1 ? &main_case() : plan_.find(kMain, t, 0.3, "static"))->realizations << " |\n";
  r << "\nΔ(a, b) = ‖σ_a − σ_b‖/‖σ_b‖ over the rows below the force, |x| ≤ " << fmt(f_.size_half) << " l:\n\n"
       "| component | Δ(L₁, L₂) | Δ(L₂, L₃) |\n| --- | --- | --- |\n";
  for (const auto& [comp, d] : f_.size_difference)
    r << "| " << comp << " | " << fmt(d.first, 3) << " | " << fmt(d.second, 3) << " |\n";
  r << "\n";
  fig("size_profiles.png", "σ_xx·l/f, σ_yy·l/f, σ_xy·l/f [1] at one depth for L₁, L₂, L₃");
}

void ReportMd::differences() {
  auto& r = r_;
  const auto& cells = f_.cells;
  const CaseResult& main = f_.main_result();
  const double strip_rough = value_of(main.elastic_width, "strip_rough");
  r << "## Where granwave differs from the paper, and why\n\n";
  const std::string phi_hi = "φ at " + fmt(kPressures[kMain]) + " N/m", phi_lo = "φ at " + fmt(kPressures[0]) + " N/m";
  r << "- " << analysis::row_sentence(row(phi_hi)) << "; " << analysis::row_sentence(row(phi_lo)) << "; "
    << analysis::row_sentence(row("Z at " + fmt(kPressures[kMain]) + " N/m")) << ". From 2·10¹ to 2·10³ N/m our φ grows "
       "by " << fmt(cells[kMain].phi.value - cells[0].phi.value, 3) << ", the paper's by "
    << fmt(pv("phi_2e3").value - pv("phi_2e1").value, 3) << ": the paper's packings compress more over the same "
       "pressures, which no preparation protocol does at a fixed contact law (φ − φ_J ∝ p^{2/3} for Hertz, set by "
       "the stiffness C_n = 4G/(1−ν)); it points to a different pressure or stiffness scale (the paper quotes "
       "2·10³ N/m as \"" << pt("pressure_3d") << "\") or size distribution (the paper's R = " << pt("radius_mm")
    << " mm, ours 0.09 and 0.11 mm in equal numbers). The preparation moves φ by ±" << fmt(analysis::kPhiProtocolSpread) << " (granwave's own "
       "shaking design, `packing.protocol = \"shake\"`, against the quench, bench/results/2026-12-22.md): that "
       "spread is in the "
       "error of every φ row, and it moves the jamming point, not φ's growth with p.\n";
  r << "- " << analysis::row_sentence(row("W/|y| (simulation) at 2·10³ N/m")) << ". "
    << analysis::row_sentence(row("W/|y| (elastic, half-plane, the paper's depths)"))
    << ": the paper's elastic width is the half-plane's, and a finite body changes it (the paper's geometry: layer "
    << fmt(f_.geometry.layer, 3) << ", strip " << fmt(f_.geometry.strip, 3) << "). The measured field follows the "
    << at(main.summary, {"elastic", "follows"}).dump() << " (misfit of σ_yy, noise removed, "
    << fmt(value_of(main.elastic_rms, "strip_rough"), 3) << " against the rough strip, "
    << fmt(value_of(main.elastic_rms, "layer_rough"), 3) << " against the rough layer); its W/|y|, "
    << fm(main.width) << " against the rough strip's " << fmt(strip_rough) << " in this run's geometry, is "
    << analysis::gap_words(main.width, {strip_rough, 0.0}) << ". Size: W/|y| = ";
  for (int t = 1; t <= 3; ++t) r << fm(f_.width_size[t - 1]) << " at L = " << L(t) << (t < 3 ? ", " : "");
  r << ". Width measure: granwave's W is the full width at half maximum of a smooth peak (Pearson VII with the box's "
       "periodic images) fitted to each row of the coarse-grained mean σ_yy (cell l), W/|y| its slope through the origin "
       "over every analysed depth, its error the jackknife's over realisations (docs/estimators.md); the paper says "
       "\"the half-amplitude spread\" and not how it fitted: W = a + k|y| on the mean field's widths gives k = "
    << fm({number(at(main.summary, {"statics", "width_slope_below_affine"})),
           number(at(main.summary, {"statics", "width_slope_below_affine_error"}))})
    << " with a = " << fmt(number(at(main.summary, {"statics", "width_slope_below_intercept_l"})), 3) << " l.\n";
  elastic_against_nu();
  r << "- **Fig. 5b, frictionless**: the response of one frictionless packing fluctuates far more than a frictional "
       "one, and the more so the lower the pressure (Z nearer 4): W/|y| of the mean field at 2·10¹ N/m is "
    << fm(f_.width_smooth[0]) << ", and the smooth-wall elastic reference's misfit (noise removed) is "
    << fmt(f_.smooth_misfit(0), 3) << " at 2·10¹ N/m against " << fmt(f_.smooth_misfit(4), 3) << " at 2·10⁵ N/m (the paper: best "
       "at the lowest pressure). A response that becomes elastic only beyond a length growing as Z → 4 would give "
       "this (Ellenbroek, Somfai, van Hecke & van Saarloos, PRL 97, 258001 (2006)); "
    << plan_.find(0, 2, 0.0, "static")->realizations << " realisations cannot say more (the paper used "
    << pt("realizations_smooth") << ").\n";
  r << "- Every other row marked **no** is at this scale's sizes and realisations: L = " << L(1) << " for Figs. 2-4 "
       "and " << L(2) << " for Fig. 5.\n\n";
}

/// Elastic W/|y| of this run's geometry against ν (RunGeometryWidths), a table in the list item.
void ReportMd::elastic_against_nu() {
  auto& r = r_;
  const RunGeometryWidths& g = f_.run_widths;
  r << "\n  Elastic W/|y| of this run's geometry (L_x = " << fmt(g.lx, 3) << " l, force " << fmt(g.force_height, 3)
    << " l above the bottom wall, walls " << fmt(g.strip_height, 3) << " l apart) against ν, same FWHM measure, depths 2 l … h₀ − 2 l "
       "(the half-plane's does not depend on ν):\n\n  | ν | layer, rough | strip, rough | layer, smooth | strip, smooth |\n"
       "  | --- | --- | --- | --- | --- |\n";
  for (const auto& [nu, widths] : g.by_nu) {
    r << "  | " << fmt(nu) << " |";
    for (double k : widths) r << " " << fmt(k, 3) << " |";
    r << "\n";
  }
  r << "\n";
}

void ReportMd::beyond() {
  auto& r = r_;
  const analysis::LineFit& fit_c = f_.speed_fit;
  r << "## Beyond the paper\n\n";
  r << "- **Wave speed against pressure**: not a claim of the paper, which states no exponent; it cites effective-"
       "medium moduli of 3D packings (" << analysis::paper_value("emt_moduli_exponent").where << ": “"
    << analysis::paper_value("emt_moduli_exponent").quote << "”), whence c = √(M/ρ) ∝ p^{"
    << fmt(f_.speed_reference.value, 3) << "}, a 3D effective-medium figure tried on our 2D packings. Fitted only over the "
       "pressures where Hertz holds, whose cells prepare does not warn about (w/R of ⟨f⟩ ≤ " << fmt(hertz_warn_overlap)
    << "): b = " << fm({fit_c.slope, fit_c.slope_error}) << " over " << f_.hertz_pressures.size() << " pressures, "
    << analysis::gap_words({fit_c.slope, fit_c.slope_error}, f_.speed_reference) << " from " << fmt(f_.speed_reference.value, 3)
    << ".\n\n";
  fig("fig3_speed.png", "front wave speed against p, mean ± standard error, the fit over the pressures where Hertz holds (crosses: past Hertz, w/R > 0.05, not fitted), and the 3D effective-medium p^{1/6} through 2·10³ N/m (dashed)");
  r << "| p [N/m] | c [m/s] | realisations | w/R of ⟨f⟩ | in the fit |\n| --- | --- | --- | --- | --- |\n";
  for (std::size_t p = 0; p < kPressures.size(); ++p)
    r << "| " << fmt(kPressures[p]) << " | " << fm(f_.speed[p]) << " | "
      << plan_.find(static_cast<int>(p), 1, 0.3, "hybrid")->realizations << " | " << fmt(f_.cells[p].overlap, 3) << " | "
      << (f_.cells[p].hertz ? "yes" : "no: past Hertz") << " |\n";
  r << "\n- The frictional isostatic point (issue 11 §4): packings prepared with friction (`packing.friction`) and "
       "their stress response against Z − Z_c are in the source tree's examples/paper/isostatic.md, made by "
       "studies/isostatic.py.\n\n";
}

}  // namespace

void write_report(const Plan& plan, const Timing& timing, const std::string& figures_note) {
  const Findings findings = gather_findings(plan);
  const std::vector<PaperRow> rows = paper_rows(findings);
  write_paper_json(findings);
  io::TextFile f(plan.dir + "/report.md");
  f.write(ReportMd(findings, rows, figures_note).text(timing));
  f.commit();
}

}  // namespace granwave::studies::paper

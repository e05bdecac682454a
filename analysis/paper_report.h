#pragma once
/// The arithmetic of `granwave paper`'s report (the paper against granwave, issue 11 §3): values
/// with standard errors, whether two of them agree, the power-law fits of Figs. 2 and 3, and the
/// table of report.md. Pure functions; studies/paper_results.cpp gathers the numbers.
#include <optional>
#include <string>
#include <vector>

#include "analysis/spectrum.h"

namespace granwave::analysis {

/// A number with its standard error; error 0 means exact (or none known), NaN value = missing.
struct Measured {
  double value = 0.0;
  double error = 0.0;
};

/// Whether granwave agrees with the paper within the error bars.
enum class Agreement { yes, no, unknown };
const char* to_string(Agreement a);

/// Agreement within `k` combined standard errors: |a − b| ≤ k √(σ_a² + σ_b²) (k = 2: a 95 % band
/// for Gaussian errors). Unknown when either value is missing (not finite); with both errors 0 the
/// values must be equal.
Agreement agree(const Measured& paper, const Measured& ours, double k = 2.0);

/// The uncertainty a number quoted without error carries: half a unit of its last written digit
/// ("0.860" → 0.0005, "4.3" → 0.05, "1.15" → 0.005, "20" → 0.5). InputError if `text` is no number.
double quoted_precision(const std::string& text);

/// Mean and standard error of the mean (σ/√n, sample standard deviation); NaN mean if empty, error
/// 0 with one value.
Measured mean_error(const std::vector<double>& values);

/// y = A x^b as a line in log–log (fit_line of analysis/spectrum.h, weights 1/(σ_y/y)² when `sigma`
/// is given): slope = b, intercept = ln A. Points with x ≤ 0 or y ≤ 0 (or not finite) are left out;
/// fewer than 2 left give NaN.
LineFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& sigma = {});

/// Z − Z_c = A p^a (Fig. 2) with Z_c free: the Z_c in [lo, hi] of least χ² of the power-law fit
/// (a grid of 400 steps refined once), with its error where χ² rises by the reduced χ² at the
/// minimum (Δχ² = 1 after rescaling the errors to the scatter, if larger). hi must lie below every Z.
struct OffsetPowerFit {
  double offset = 0.0, offset_error = 0.0;  ///< Z_c and its error
  LineFit fit;                              ///< the power law at that Z_c
  double chi2 = 0.0;                        ///< Σ ((ln(y − Z_c) − fit) / (σ/(y − Z_c)))² there
};
OffsetPowerFit fit_offset_power_law(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& sigma, double lo, double hi);

/// A systematic error added in quadrature to a statistical one: √(σ² + s²).
Measured with_systematic(const Measured& m, double s);

/// How far the preparation protocol alone moves φ: the shaken and the quenched preparations of
/// the same seeds differ by 0.003 at both 2·10¹ and 2·10³ N/m (bench/results/2026-12-22.md: N = 2 500, seeds
/// 1–4, +0.0030 and +0.0023; N = 10⁴, seed 1, +0.0030). Neither is the paper's protocol, so every
/// φ compared with the paper carries it as a systematic error.
constexpr double kPhiProtocolSpread = 0.003;

/// The mean coordination of a packing's backbone: grains with fewer than `min_contacts`
/// force-bearing contacts among the grains left are removed, repeatedly (rattlers), and Z is the
/// mean contact count of the rest among themselves. Contacts are the pairs (i[k], j[k]) of grains
/// 0 … n−1, all mobile (a periodic cell). min_contacts 0 removes nothing: the mean over all grains.
struct Backbone {
  double z = 0.0;                ///< mean coordination of the grains kept [1]
  double removed_fraction = 0.0; ///< rattlers removed, over n [1]
};
Backbone backbone(std::size_t n, const std::vector<int>& i, const std::vector<int>& j, int min_contacts);

/// The Flamant half-plane's width slope measured as granwave measures its elastic references: the
/// FWHM of σ_yy = (2/π)(1/d)(1 + (x/d)²)⁻² (Johnson, Contact Mechanics §2.2), convolved with a
/// Gaussian load of standard deviation `load_width` (0: the point force), sampled every `step` on
/// |x| ≤ 4 d + 8 s at each of `depths`, and fitted through the origin (W = k d, least squares).
/// For the point force every depth gives 2√(√2 − 1) = 1.2872; the load widens the shallow rows.
double half_plane_width_slope(const std::vector<double>& depths, double load_width, double step);

/// The words of a comparison of `a` with `b` in prose, from the rule of `agree` (k = 2):
/// "within the error (|Δ| = g ≤ 2σ = b)" when |a − b| ≤ 2σ, σ = √(σ_a² + σ_b²), else
/// "|Δ| = g, n σ" (n to one decimal); the numbers to the precision of the larger error.
std::string gap_words(const Measured& a, const Measured& b);

/// One row of report.md's table: the paper's value (as the paper writes it, and as a number with
/// its error), granwave's, whether they agree, and why not where we know.
struct PaperRow {
  std::string figure;    ///< "Fig. 2", "Fig. 4b", ...
  std::string quantity;  ///< what is compared, with its unit
  std::string paper_text;
  Measured paper;
  Measured ours;
  std::string ours_text;  ///< shown instead of `ours` when set (a yes or no)
  Agreement agreement = Agreement::unknown;
  std::string note;      ///< the granwave case it comes from, and why it differs
};

/// The row with `agreement` computed from the two error bars.
PaperRow make_row(std::string figure, std::string quantity, std::string paper_text, const Measured& paper,
                  const Measured& ours, std::string note);
/// A yes/no row: agrees when granwave's answer is the paper's; unknown when ours is missing.
PaperRow make_yes_no_row(std::string figure, std::string quantity, bool paper, std::optional<bool> ours,
                         std::string note);

/// A row for a claim without a number that bounds an effect ("no appreciable pressure
/// dependence"): granwave's estimate `ours` of the effect is shown as its 2σ bound
/// "|symbol| < |b| + 2σ_b (b = …)", and it agrees when the effect is consistent with none,
/// |b| ≤ 2σ_b (the paper gives no number to set a tolerance by).
PaperRow make_bound_row(std::string figure, std::string quantity, std::string paper_text, const Measured& ours,
                        const std::string& symbol, std::string note);

/// The prose of a row, from the very strings its table line prints:
/// "**quantity**: <granwave> against the paper's <paper>, <gap_words(ours, paper)>".
std::string row_sentence(const PaperRow& r);

/// "v ± e" with the error's two significant digits setting the value's; "n/a" when missing.
std::string format_measured(const Measured& m);

/// The Markdown table `| figure | quantity | paper | granwave ± error | agree? | note |`.
std::string rows_markdown(const std::vector<PaperRow>& rows);

}  // namespace granwave::analysis

#pragma once
/// Estimates of the ensemble-mean static response with errors that cover their bias (issue 18;
/// docs/estimators.md defines each beside the paper's wording).
///
/// What is estimated is a property of the ensemble's mean response μ(x, y) — the average over
/// infinitely many packings — not of one noisy mean of k of them:
/// - W(y): the FWHM of the width model fitted to the row (analysis/profile_fit.h fit_width), a
///   smooth function of the data, so its noise bias is second order (O(1/k)), where the FWHM of
///   the sampled profile has a first-order bias (its maximum is the largest of noisy samples);
/// - W/|y|: the unweighted least-squares slope through the origin of W(|y|) over the analysed
///   rows, below and above the force;
/// - the misfit against an elastic reference r: ‖μ − r‖/‖r‖ over the rows below the force, its
///   square estimated without the noise: ‖σ̄ − r‖² − Σ s²/k (E‖σ̄ − r‖² = ‖μ − r‖² + Σ var σ̄, the
///   variance from the spread of the realisations);
/// - the wall shear: the amplitude of the rough-wall elastic σ_xy fitted (linear least squares) to
///   the analysed row nearest the bottom wall, times the reference's max |σ_xy| on that row (the
///   fitted peak, where max |σ_xy| of the samples is biased up by noise);
/// - the row peak: the fitted curve's value at x = 0;
/// - the up–down symmetry: √(Σ‖σ(x,−|y|) ± σ(x,|y|)‖² / Σ‖σ(x,−|y|)‖²) over the mirrored rows (+ for
///   σ_xx, σ_yy, − for σ_xy: statics.h symmetry), both sums without their noise parts.
///
/// Errors: the delete-one jackknife over realisations, θ_J = kθ − (k − 1)θ̄₍₋ᵢ₎ (bias-corrected),
/// SE_J = √((k − 1)/k Σ(θ₍₋ᵢ₎ − θ̄₍₋ᵢ₎)²), so rows of one packing are resampled together (their
/// noise is correlated). For one run (k = 1) the plain value with its fit error, no bias estimate.
#include <string>
#include <vector>

#include "analysis/ensemble.h"
#include "analysis/statics.h"
#include "io/analysis_file.h"

namespace granwave::analysis {

// Estimate, ConvergencePoint and StaticEstimates are plain data, the model of analysis.h5's
// /estimates (io/analysis_file.h).
using io::ConvergencePoint;
using io::Estimate;
using io::StaticEstimates;

/// The estimates from the realisations' fields (k ≥ 1, in seed order; one run's field alone for
/// `analyze`), on the cells common to all, for the rows and references of `mean_statics` (the
/// analysis of their mean, or of the one run) with the period geometry.lx.
StaticEstimates static_estimates(const std::vector<ResponseField>& fields, const StaticAnalysis& mean_statics,
                                 const Geometry& geometry);

/// The fields cropped to the cells common to all of them (as average_fields averages).
std::vector<ResponseField> on_common_cells(const std::vector<ResponseField>& fields);

}  // namespace granwave::analysis

#pragma once
/// report.md: the analysis for a person to read.
#include <sstream>
#include <string>

#include "analysis/estimators.h"

#include "analysis/analysis.h"

namespace granwave::analysis {

/// The human report (Markdown), ending with the documentation of summary.json.
std::string report_markdown(const Analysis& analysis);
/// Its section on the wave field (analysis/report_dispersion.cpp).
void dispersion_section(std::ostringstream& md, const DispersionAnalysis& a);
/// Which of the three wave speeds to quote and when they agree (report.md; docs/commands/analyze.md).
std::string wave_speed_guidance();
/// The caption of a figure of scripts/figures.py, from the start of its file name (fig3a, fig4a,
/// fig4b, spectra; the stem itself for another): what the figure draws, which its titles leave out.
std::string figure_caption(const std::string& stem);

/// The terminal lines of W/|y| (estimate, error, bias, convergence) that `analyze`, `green`,
/// `paper` and `trade` print, each starting with a 16-column label and ending with a newline.
std::string width_estimate_lines(const StaticEstimates& e);

/// The terminal lines of the wave field's analysis: the long-wavelength speeds against the moduli,
/// the resolved modes, the Ioffe–Regel frequencies, the depth decay.
std::string dispersion_lines(const DispersionAnalysis& a);

/// The terminal lines of the elastic references: their W/|y| (fitted as the simulation's) and the
/// misfit of σ_yy against each (noise removed for an ensemble).
std::string reference_lines(const StaticAnalysis& s, const StaticEstimates& e);

}  // namespace granwave::analysis

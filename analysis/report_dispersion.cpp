// report.md's section on the wave field: ω(k) of both branches, the line widths, the
// long-wavelength speeds against the packing's moduli, where the coherent wave stops, the
// coherent fraction and the depth decay (analysis/dispersion.h).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/number_text.h"
#include "analysis/report.h"

namespace granwave::analysis {

using detail::num;
using detail::pm;

namespace {

/// f = ω / 2π in kHz, the unit the text quotes frequencies in.
std::string khz(double omega) { return std::isfinite(omega) ? num(omega / (2 * M_PI) / 1e3) : std::string("n/a"); }

void branch_table(std::ostringstream& md, const Branch& b) {
  md << "\n**" << b.name << "** (" << (b.name == "longitudinal" ? "v_x" : "v_y")
     << "): resolved up to m = " << b.last_resolved_mode << "\n\n"
     << "| m | k [rad/mm] | f = ω/2π [kHz] | Γ/2π [kHz] | Q [1] | v_phase [m/s] | v_group [m/s] | ℓ = 2v_g/Γ [mm] |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  int shown = 0;
  for (const BranchPoint& p : b.points) {
    if (!p.resolved || shown++ >= 12) continue;
    md << "| " << p.mode << " | " << num(p.k * 1e-3) << " | " << pm(p.omega / (2 * M_PI) / 1e3, p.omega_error / (2 * M_PI) / 1e3)
       << " | " << num(p.width / (2 * M_PI) / 1e3) << " | " << num(p.q) << " | " << num(p.phase_velocity) << " | "
       << num(p.group_velocity) << " | " << num(p.attenuation_length * 1e3) << " |\n";
  }
  if (shown > 12) md << "\n(" << shown - 12 << " more resolved modes in analysis.h5 /dispersion/" << b.name << ")\n";
}

}  // namespace

void dispersion_section(std::ostringstream& md, const DispersionAnalysis& a) {
  const Dispersion& d = a.dispersion;
  md << "\n## Dispersion and attenuation (the wave field)\n\n";
  md << "The recorded wave field (run.h5 /wavefield: the grains' velocity averaged on " << num(a.bin * 1e3)
     << " mm bins along the periodic x of L_x = " << num(a.lx * 1e3) << " mm and on depth bands of height l), "
     << "Fourier-transformed along x and t (Hann window in t) in each of " << d.bands << " bands"
     << (d.realizations > 1 ? ", over " + std::to_string(d.realizations) + " realisations" : "")
     << ": at each k = 2π m / L_x the peak of the power of v_x (longitudinal) and v_y (transverse) gives ω(k), "
     << "its full width at half maximum Γ (the window's own removed) gives Q = ω/Γ and the attenuation length 2 v_g/Γ. "
     << "Record " << num(d.record * 1e6) << " µs, resolution 2π/T = " << khz(d.resolution)
     << " kHz (the peak fit refines below it). The source is a " << (a.source == "row" ? "row" : "point force")
     << (a.source == "point" ? ": at fixed k along x the power of a point source peaks at the slab's lowest mode "
                               "ω ≈ √(c²k² + ω₀²), ω₀ the cut-off the walls add, which the long-wavelength fit takes out."
                             : ".")
     << "\n";
  branch_table(md, d.longitudinal);
  branch_table(md, d.transverse);
  md << "\n| long wavelengths | longitudinal | transverse |\n| --- | --- | --- |\n";
  md << "| fit ω² = c²k² + ω₀²: c [m/s] | " << pm(d.longitudinal.long_wavelength.speed, d.longitudinal.long_wavelength.speed_error)
     << " | " << pm(d.transverse.long_wavelength.speed, d.transverse.long_wavelength.speed_error) << " |\n";
  md << "| ω₀/2π [kHz] | " << khz(d.longitudinal.long_wavelength.cutoff) << " | " << khz(d.transverse.long_wavelength.cutoff)
     << " |\n";
  md << "| moduli of the stiffness matrix: √((B+G)/ρ), √(G/ρ) [m/s] | " << num(a.moduli.c_l) << " | " << num(a.moduli.c_t)
     << " |\n";
  md << "| (fit − moduli) / error [1] | " << num(a.pull_l) << " | " << num(a.pull_t) << " |\n";
  md << "| Ioffe–Regel (Q = π): f [kHz] | " << khz(d.longitudinal.ioffe_regel) << " | " << khz(d.transverse.ioffe_regel)
     << " |\n";
  md << "\nThe moduli are those the linear dynamics sees (B = " << num(a.moduli.bulk) << " N/m, G = " << num(a.moduli.shear)
     << " N/m, ρ = " << num(a.moduli.density) << " kg/m²; sim/modes.h: biased low by O(d/H) between walls). "
     << "The Ioffe–Regel frequency is where the coherent wave stops propagating (its mean free path reaches the "
        "wavelength's scale); n/a means Q stays above π over the resolved modes. The run's global damping alone "
        "gives Γ = γ = "
     << num(a.damping) << " 1/s (run.damping), so Q ≤ ω/γ at any k.\n";
  for (const std::string& n : a.notes) md << "\n- note: " << n << "\n";
  const Coherence& c = a.coherence;
  md << "\n**Coherent fraction** (" << c.kind << ", " << c.realizations << " realisation" << (c.realizations == 1 ? "" : "s")
     << "): Σ|⟨v⟩|² / Σ⟨|v|²⟩ over each band's cells"
     << (c.kind == "ensemble" ? ", ⟨·⟩ over realisations with the 1/R bias of |⟨v⟩|² removed; jackknife errors"
                              : ", ⟨·⟩ along x (the plane-wave part of the field)")
     << "; in analysis.h5 /coherence and the figure coherence.png.\n";
  const DepthDecay& dd = a.decay;
  md << "\n**Depth decay** of the coherent amplitude (" << dd.geometry << " spreading removed): ℓ = "
     << (std::isfinite(dd.length) ? pm(dd.length * 1e3, dd.length_error * 1e3) + " mm" : std::string("∞ (no decay)"))
     << " over " << dd.depth.size() << " bands.\n";
}

std::string dispersion_lines(const DispersionAnalysis& a) {
  std::ostringstream out;
  const Dispersion& d = a.dispersion;
  for (const Branch* b : {&d.longitudinal, &d.transverse}) {
    const LongWavelength& f = b->long_wavelength;
    const bool l = b == &d.longitudinal;
    out << (l ? "dispersion L    " : "dispersion T    ") << "c = " << pm(f.speed, f.speed_error) << " m/s at long wavelengths ("
        << f.points << " modes; the moduli give " << num(l ? a.moduli.c_l : a.moduli.c_t) << " m/s), resolved to m = "
        << b->last_resolved_mode << ", Ioffe-Regel f = " << khz(b->ioffe_regel) << " kHz\n";
  }
  out << "dispersion      " << d.bands << " bands x " << d.realizations << " realisation(s), record " << num(d.record * 1e6)
      << " us, resolution " << khz(d.resolution) << " kHz; depth decay length "
      << (std::isfinite(a.decay.length) ? pm(a.decay.length * 1e3, a.decay.length_error * 1e3) + " mm" : std::string("inf"))
      << " (" << a.decay.geometry << ")\n";
  return out.str();
}

}  // namespace granwave::analysis

#pragma once
/// The wave analysis past arrival times (DESIGN §4 "Dispersion"): from a run's wave field
/// (probes/wave_field.h, run.h5 /wavefield) the space-time Fourier transform (FFTW) along the
/// periodic x and t at each depth band, the peaks of its power at each wavenumber k = 2π m / L_x
/// for the longitudinal (u_x: k along x) and the transverse (u_y) branch, giving ω(k), the phase
/// and group velocities, the line width Γ, Q = ω / Γ, the attenuation length, the long-wavelength
/// speeds and the frequency where the coherent wave stops propagating; and over an ensemble the
/// coherent fraction of the field.
///
/// Units: k [rad/m], ω [rad/s], Γ [rad/s] (full width at half maximum of the power spectrum),
/// speeds [m/s], lengths [m]. Everything is deterministic (FFTW_ESTIMATE plans).
#include <cstddef>
#include <string>
#include <vector>

namespace granwave::analysis {

/// A wave field as the analysis reads it: uniformly sampled in time, cells of `nx` bins along x
/// (bin ix centred at x − x_source = ix·L_x/nx modulo L_x) and `ny` bands centred at y[j].
struct WaveField {
  std::vector<double> time;  ///< [s] sample times, uniform spacing (the first may be > 0)
  std::vector<double> y;     ///< [m] band centres relative to the source, y upward (depth −y)
  double lx = 0.0;           ///< [m] period along x
  int nx = 0;                ///< bins along x
  /// The four components (ux, uy [m], vx, vy [m/s]) per cell:
  /// values[((t·ny + j)·nx + i)·4 + c], the order of probes::WaveComponent.
  std::vector<double> values;
  std::vector<int> count;    ///< grains per cell (j·nx + i); cells without grains are skipped
  double damping = 0.0;      ///< [1/s] the run's global viscous damping γ (its line width)
  std::size_t ny() const { return y.size(); }
  double dt() const { return time.size() > 1 ? time[1] - time[0] : 0.0; }
};

/// One measured point of a branch at wavenumber k_m = 2π m / L_x.
struct BranchPoint {
  int mode = 0;                  ///< m [1]
  double k = 0.0;                ///< [rad/m]
  double omega = 0.0;            ///< peak frequency [rad/s], refined below the bin; NaN: no peak
  double omega_error = 0.0;      ///< [rad/s] standard error over the depth bands (or the
                                 ///< realisations) combined in quadrature with the bound of the
                                 ///< refinement's bias (1.9·10⁻⁴ × 2π/T at zero_pad 4)
  double width = 0.0;            ///< Γ [rad/s], FWHM of the peak with the window's own width removed
  double width_error = 0.0;      ///< [rad/s] the same scatter, with one bin of the padded transform
  double q = 0.0;                ///< ω / Γ [1]; +inf when Γ = 0
  double phase_velocity = 0.0;   ///< ω / k [m/s]
  /// dω/dk [m/s] by the difference over the resolved neighbours m ± 1 (centred when both are,
  /// one-sided when one is); NaN for an unresolved mode or one without a resolved neighbour.
  double group_velocity = 0.0;
  double attenuation_length = 0.0;  ///< 2 v_g / Γ: the amplitude falls by e over it [m]; +inf: Γ = 0
  double prominence = 0.0;       ///< peak power over the median of its spectrum above 2 × 2π/T [1]
  bool resolved = false;         ///< a peak above DispersionOptions::min_prominence
};

/// A branch's long-wavelength fit ω² = c² k² + ω₀² over its unbroken run of resolved modes from
/// m = 1 with k ≤ DispersionOptions::fit_k_max (and m ≤ 3 whatever their k): c is the speed, ω₀ the cut-off a slab between
/// walls adds (≈ c π / H for clamped walls; 0 in a box periodic in y). Linear least squares in
/// (k², ω²) weighted by 1 / (2ω σ_ω)², the errors from the covariance scaled by the reduced χ² when
/// it exceeds 1. NaN (all four) with fewer than two modes; speed NaN if the slope is not > 0.
struct LongWavelength {
  double speed = 0.0, speed_error = 0.0;    ///< c [m/s]
  /// ω₀ [rad/s], 0 when the fitted ω₀² < 0; its error the upper one-σ step of √(ω₀² ± σ)
  /// (σ / 2ω₀ far from 0, √σ at 0).
  double cutoff = 0.0, cutoff_error = 0.0;
  int points = 0;                           ///< modes in the fit
};

struct Branch {
  std::string name;                ///< "longitudinal" or "transverse"
  std::vector<BranchPoint> points;  ///< m = 1 … max_mode
  LongWavelength long_wavelength;
  /// The lowest peak frequency at which Q falls to π (the Ioffe–Regel limit ω = π Γ as Shintani
  /// and Tanaka define it, Γ the FWHM), linear in ω between the two modes where Q crosses π, over
  /// the unbroken run m = 1 … last_resolved_mode; ω of mode 1 (an upper bound) when Q ≤ π there
  /// already; NaN if Q stays above π [rad/s].
  double ioffe_regel = 0.0;
  int last_resolved_mode = 0;      ///< the highest m of an unbroken run of resolved peaks from m = 1
};

struct DispersionOptions {
  int max_mode = 0;              ///< highest m analysed; 0 = nx / 2
  int zero_pad = 4;              ///< time transform length = zero_pad × samples (rounded up to 2ⁿ)
  double min_prominence = 10.0;  ///< [1] a peak counts when its power exceeds this × the median
  /// [rad/m] long-wavelength fit up to this k (and at least the first 3 resolved modes); 0 = an
  /// eighth of π / bin, where a lattice's sine law bends ω below c k by < 0.7 %
  double fit_k_max = 0.0;
  /// Bands used: those with |y| ≥ this below or above the source (the source band's near field
  /// is left out) [m]; every band with grains when 0.
  double min_distance = 0.0;
};

/// The power |FFT_{x,t}|² of one component averaged over the bands used, for the figure: Hann
/// window in time, ±ω folded together (waves travelling either way along x), normalised so that
/// a travelling wave a cos(kx − ωt) with 0 < m < nx/2 gives a² at its peak.
struct PowerMap {
  std::vector<double> k;      ///< [rad/m] m = 0 … max_mode
  std::vector<double> omega;  ///< [rad/s] 0 … Nyquist of the zero-padded transform
  std::vector<double> power;  ///< [m²/s²] of the velocity component, k-major: power[m·nω + n]
};

struct Dispersion {
  Branch longitudinal, transverse;
  PowerMap power_l, power_t;  ///< of vx and vy
  double resolution = 0.0;    ///< 2π / T of the record [rad/s]; the fit refines the peak below it
  double record = 0.0;        ///< T = samples × dt [s]
  int bands = 0;              ///< depth bands used
  int realizations = 1;       ///< over several, resolution is the coarsest, record the shortest,
                              ///< bands the fewest of theirs
};

/// ω(k) of the wave field (the velocity components: a displacement's static offset, the step
/// response's final value, would leak into low ω; no window along the periodic x). k along x: the
/// longitudinal branch is in v_x, the transverse in v_y. Per band and time sample, the x transform
/// over the nx bins (cells without grains taken as 0, the sum divided by the cells with grains);
/// per mode, the time transform of its complex series, zero-padded, ±ω folded (PowerMap).
/// - ω: the largest local maximum of the Hann-windowed power above ω = 2 × 2π/T (clear of the DC
///   main lobe), refined by the log-parabola (spectrum.h refine_maximum; bias ≤ 1.9·10⁻⁴ × 2π/T
///   at zero_pad 4, 0.015 × 2π/T without padding). What is measured is reported: the engine's
///   Verlet step shifts a harmonic frequency, sin(ω_num dt/2) = ω dt/2, and that is not undone.
/// - Γ: the FWHM of the same peak in the unwindowed power (linear interpolation at half the peak
///   power), the rectangular window's own FWHM (≈ 0.886 × 2π/T, evaluated at the peak's offset
///   from the bins) removed in quadrature, never below 0. An approximation: ≈ 0 for Γ = 0
///   (≤ 0.02 × 2π/T) and right for Γ ≫ 2π/T (a Lorentzian, within 0.6 % at Γ = 8 × 2π/T),
///   biased in between (by up to 0.25 × 2π/T near Γ ≈ 2π/T). Not the Hann power: a mode
///   decaying from the record's start is weighted by t² there, which halves the FWHM for Γ T ≫ 1.
/// The point is the peak of the band-averaged power, its error the scatter of the bands' own
/// peaks (each within half a width, at least 2π/T, of it) over √bands (they are not independent:
/// a lower bound on the noise) combined with the refinement's bias bound. Throws InputError for
/// a field with fewer than 16 samples or 4 bins, non-uniform times, sizes that do not match,
/// max_mode outside [0, nx/2], or no band with grains at |y| ≥ min_distance.
Dispersion measure_dispersion(const WaveField& field, const DispersionOptions& options = {});

/// The same over an ensemble: each realisation's ω(k) measured alone, the point the mean over the
/// realisations of their resolved peaks (resolved if resolved in at least half of them), its error
/// the standard error over them with the refinement's bias bound (Γ's with a padded bin); the
/// power maps averaged on the first one's ω grid (linear) over the modes all have. Realisations
/// may have different L_x (the k of a mode is the mean over them) and different sampling (each is
/// measured on its own grid).
Dispersion measure_dispersion(const std::vector<WaveField>& runs, const DispersionOptions& options = {});

/// The coherent fraction of the velocity field over realisations: at each band j and time t,
///   F(j, t) = Σ_cells |⟨v⟩|²_unbiased / Σ_cells ⟨|v|²⟩,
/// ⟨·⟩ the mean over the R realisations (resampled linearly onto the first one's times, up to the
/// shortest record), |⟨v⟩|²_unbiased = |mean|² − var/R (so that F of independent noise is 0 in
/// expectation, not 1/R), summed over the cells with grains in every realisation; var the sample
/// variance of v over them. The error is the jackknife over realisations (NaN for R = 2). F = 1
/// for identical fields. With one realisation, F is the coherence of the band along x instead:
/// |mean over the band's cells of v|² / mean of |v|² (the plane-wave part of a row source's
/// field), and the error is 0. F is NaN where the band does not move (before the wave). v is
/// (v_x, v_y); every realisation needs the same nx × bands grid (InputError otherwise).
struct Coherence {
  std::vector<double> time;      ///< [s]
  std::vector<double> y;         ///< [m] band centres relative to the source
  std::vector<double> fraction;  ///< [1] fraction[j·nt + t]
  std::vector<double> error;     ///< [1]
  int realizations = 0;
  std::string kind;              ///< "ensemble" or "along x"
};
Coherence coherent_fraction(const std::vector<WaveField>& runs);

/// The realisations of an ensemble on one grid, for coherent_fraction and depth_decay: those with
/// the first one's number of bins (the others are counted in `left_out`), each cut to the bands
/// every one of them has (their band centres lie on one grid of l from the source; a taller or
/// shorter box has more or fewer of them). InputError if no band is common.
struct CommonFields {
  std::vector<WaveField> fields;
  int left_out = 0;
};
CommonFields common_bands(const std::vector<WaveField>& runs);

/// The decay of the coherent amplitude with depth: the peak over time of |⟨v_y⟩| of each band
/// below the source (y < 0), ⟨·⟩ the mean over the realisations on common times (the run itself
/// for one), averaged over the band's cells with grains for a row source, fitted by
/// A(d) = A₀ exp(−d / ℓ) (its plane wave), or taken in the cell below the source (bin 0, at
/// distance d) for a point source, fitted by A₀ exp(−d / ℓ) / √d (its cylindrical wave; the band's
/// x-average of a cylindrical wave does not fall as 1/√d); d the depth [m]. Least squares on
/// log A, the error from the residual scatter. InputError with fewer than two moving bands.
struct DepthDecay {
  std::vector<double> depth;      ///< [m]
  std::vector<double> amplitude;  ///< [m/s]
  /// ℓ [m]; +inf when the amplitude does not fall. The error NaN then, and with two bands.
  double length = 0.0, length_error = 0.0;
  std::string geometry;           ///< "plane" or "cylindrical"
};
DepthDecay depth_decay(const std::vector<WaveField>& runs, bool point_source);

}  // namespace granwave::analysis

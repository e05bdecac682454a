#pragma once
/// Spectral analysis of probe series (DESIGN §4 "Spectral analysis"), with FFTW: windowed
/// amplitude spectrum and dominant frequencies, analytic signal and envelope with the arrival
/// time it gives, cross-correlation between probes and its lag, and the least-squares line
/// used for the wave speed (slope of arrival time against distance = 1/c).
///
/// Series are real, uniformly sampled with step dt [s]; values in any unit (σ in N/m for the
/// probes), which the amplitudes keep. FFTW plans are made with FFTW_ESTIMATE (deterministic,
/// no timing), owned by RAII wrappers and destroyed after use; plan creation is serialised by
/// a mutex, so the functions may be called from several threads.
#include <complex>
#include <cstddef>
#include <limits>
#include <vector>

namespace granwave::analysis {

// ---------------------------------------------------------------------------------------------
// Amplitude spectrum

/// Taper applied before the transform; periodic (DFT-even) forms w_n, n = 0 … N−1.
enum class SpectralWindow {
  rectangular,  ///< w = 1 (coherent gain 1, ENBW 1 bin)
  hann,         ///< w = 0.5 − 0.5 cos(2πn/N) (coherent gain 0.5, ENBW 1.5 bins)
  hamming,      ///< w = 0.54 − 0.46 cos(2πn/N)
  blackman      ///< w = 0.42 − 0.5 cos(2πn/N) + 0.08 cos(4πn/N)
};

/// What is subtracted from the series before the window.
enum class SpectralBaseline {
  none,        ///< nothing
  mean,        ///< the mean of the series
  final_value  ///< the final static value: `static_value`, or the mean of the last tail
};

/// Options of amplitude_spectrum.
struct SpectrumOptions {
  SpectralWindow window = SpectralWindow::hann;
  SpectralBaseline baseline = SpectralBaseline::mean;
  double static_value = std::numeric_limits<double>::quiet_NaN();  ///< [unit of x]; NaN: from tail
  double tail_fraction = 0.1;  ///< [1] final_value from the mean of this last fraction (0, 1]
  std::size_t fft_size = 0;    ///< zero-padded transform length ≥ N; 0: N
};

/// One-sided amplitude spectrum: a sinusoid a·cos(2πft + φ) on a bin gives amplitude a there.
struct Spectrum {
  std::vector<double> frequency;  ///< [Hz] k / (fft_size · dt), k = 0 … fft_size/2
  std::vector<double>
      amplitude;               ///< [unit of x] |X_k| · c_k / Σw, c_k = 1 at 0 and Nyquist, else 2
  double resolution = 0.0;     ///< [Hz] bin spacing 1 / (fft_size · dt)
  double coherent_gain = 1.0;  ///< [1] mean of the window, Σw / N
  double noise_bandwidth = 1.0;  ///< [bins] equivalent noise bandwidth N Σw² / (Σw)²
  double baseline = 0.0;         ///< [unit of x] what was subtracted (SpectrumOptions::baseline)
};

/// The window coefficients w_0 … w_{n−1}.
std::vector<double> window_coefficients(SpectralWindow window, std::size_t n);

/// Amplitude spectrum of x (N ≥ 2 samples) with step dt [s], after subtracting the baseline and
/// applying the window; the window's coherent gain is divided out. Throws InputError.
Spectrum amplitude_spectrum(const std::vector<double>& x, double dt,
                            const SpectrumOptions& options = {});

/// A peak of the amplitude spectrum.
struct SpectralPeak {
  double frequency = 0.0;  ///< [Hz] interpolated
  double amplitude = 0.0;  ///< [unit of x] interpolated (scalloping corrected)
  double bin = 0.0;        ///< fractional bin index of the interpolated maximum
};

/// A local maximum of a sampled positive curve, refined below the sample spacing.
struct RefinedMaximum {
  double bin = 0.0;    ///< fractional index of the vertex
  double value = 0.0;  ///< [unit of the curve] the value there
};

/// The vertex of the parabola through the logarithms of a[k − 1], a[k], a[k + 1] (0 < k < size − 1,
/// a[k] a local maximum), exact for a Gaussian lobe and the same for an amplitude and its power;
/// through the values themselves if one of them is zero.
RefinedMaximum refine_maximum(const std::vector<double>& a, std::size_t k);

/// The `count` largest local maxima of the spectrum (bins 1 … K−2, so DC and Nyquist are never
/// peaks), largest first. Each is refined by a parabola through the logarithms of the three
/// amplitudes around the maximum bin (exact for a Gaussian main lobe; for a Hann-windowed tone
/// the bias is at most 0.016 bin in frequency and 3.8 % in amplitude, against 0.5 bin and 15 %
/// for the bare maximum bin), falling back to the amplitudes themselves if one is zero.
std::vector<SpectralPeak> dominant_frequencies(const Spectrum& spectrum, std::size_t count);

// ---------------------------------------------------------------------------------------------
// Batched transforms (one FFTW plan for many rows, for the space-time transforms)

/// X_k = Σ_n x_n e^{−2πikn/n}, k = 0 … n/2, of each of the x.size() / n real rows of length n
/// stored one after the other: (n/2 + 1) values per row. Throws InputError if n does not divide
/// x.size().
std::vector<std::complex<double>> forward_real_rows(const std::vector<double>& x, std::size_t n);

/// Z_k = Σ_j z_j e^{−2πikj/n_fft}, k = 0 … n_fft − 1, of each of the z.size() / n complex rows of
/// length n stored one after the other, each zero-padded to n_fft ≥ n: n_fft values per row.
std::vector<std::complex<double>> forward_complex_rows(const std::vector<std::complex<double>>& z,
                                                       std::size_t n, std::size_t n_fft);

// ---------------------------------------------------------------------------------------------
// Analytic signal and envelope

/// Analytic signal z = x + i H[x] by FFT (the negative frequencies zeroed, the positive ones
/// doubled, DC and Nyquist kept). The transform is circular: subtract the final value (or
/// pad) first if x does not end where it starts, or the edges are distorted.
std::vector<std::complex<double>> analytic_signal(const std::vector<double>& x);

/// Envelope |z(t)| of the analytic signal [unit of x].
std::vector<double> envelope(const std::vector<double>& x);

/// Arrival time [s]: first time the envelope of x reaches `fraction` (0, 1] of its maximum,
/// linearly interpolated between samples; sample i is at t_start + i·dt. NaN if x is all
/// zero. Throws InputError.
double envelope_arrival_time(const std::vector<double>& x, double dt, double t_start = 0.0,
                             double fraction = 0.5);

// ---------------------------------------------------------------------------------------------
// Cross-correlation

/// Linear (not circular) cross-correlation by zero-padded FFT:
/// c[m + N_x − 1] = Σ_n x[n] · y[n + m], lags m = −(N_x − 1) … N_y − 1 (length N_x + N_y − 1).
/// A positive lag m means y is x delayed by m samples (y[n] = x[n − m] gives the maximum at m).
std::vector<double> cross_correlation(const std::vector<double>& x, const std::vector<double>& y);

/// Lag of the maximum of the cross-correlation.
struct CorrelationLag {
  double lag = 0.0;          ///< [s] positive when y lags x (y(t) = x(t − lag)); sub-sample
  long lag_samples = 0;      ///< lag of the maximum bin [samples]
  double coefficient = 0.0;  ///< [1] c at the maximum bin / sqrt(Σx² Σy²), in [−1, 1]
};

/// The lag of the largest value of cross_correlation(x, y) with |lag| ≤ max_lag [s], refined by
/// a parabola through the three values around it. Remove each series' baseline first (and, for
/// step-like responses, correlate their time derivatives). Throws InputError.
CorrelationLag correlation_lag(const std::vector<double>& x, const std::vector<double>& y,
                               double dt, double max_lag = std::numeric_limits<double>::infinity());

// ---------------------------------------------------------------------------------------------
// Least-squares line and wave speed

/// y = intercept + slope · x fitted by (weighted) least squares.
struct LineFit {
  double intercept = 0.0;          ///< a [unit of y]
  double slope = 0.0;              ///< b [unit of y / unit of x]
  double intercept_error = 0.0;    ///< standard error of a
  double slope_error = 0.0;        ///< standard error of b
  double covariance = 0.0;         ///< cov(a, b)
  double residual_variance = 0.0;  ///< s² = Σ w r² / (n − 2) (NaN for n = 2)
  long points = 0;                 ///< n
};

/// Unweighted fit. Standard errors from the residual variance with n − 2 degrees of freedom:
/// var b = s²/Sxx, var a = s² (1/n + x̄²/Sxx), Sxx = Σ(x − x̄)²; NaN when n = 2.
/// Throws InputError if n < 2, the sizes differ or all x are equal.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

/// Weighted fit, weights w_i > 0 (e.g. 1/σ_i²) taken as relative: the errors are scaled by the
/// residual variance s² = Σ w r² / (n − 2), var b = s²/Sxx, var a = s² (1/Σw + x̄²/Sxx), with
/// x̄ and Sxx weighted. Equal weights give the unweighted fit.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& weights);

/// Wave speed from arrival times t_i at distances d_i, fitting t = t0 + d / c.
struct WaveSpeed {
  double speed = 0.0;        ///< c = 1 / slope [m/s]; NaN if the slope is not positive
  double speed_error = 0.0;  ///< σ_c = σ_slope / slope² [m/s] (first-order propagation)
  double delay = 0.0;        ///< t0, the intercept [s]
  double delay_error = 0.0;  ///< [s]
  LineFit fit;               ///< time [s] against distance [m]
};

/// c from distances [m] and arrival times [s] (unweighted); see fit_line for the errors.
WaveSpeed wave_speed_from_arrivals(const std::vector<double>& distances,
                                   const std::vector<double>& times);
/// Same, weighting each time by 1/time_error² (relative weights).
WaveSpeed wave_speed_from_arrivals(const std::vector<double>& distances,
                                   const std::vector<double>& times,
                                   const std::vector<double>& time_errors);

}  // namespace granwave::analysis

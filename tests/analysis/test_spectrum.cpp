// Spectral analysis (analysis/spectrum.h): spectra, envelope, cross-correlation and line fits,
// each against an analytic reference with the tolerance justified next to it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/spectrum.h"
#include "core/errors.h"

namespace granwave::analysis {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> sampled(std::size_t n, double dt, double (*f)(double, const double*),
                            const double* p) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = f(i * dt, p);
  return x;
}

double cosine(double t, const double* p) {
  return p[0] + p[1] * std::cos(2 * kPi * p[2] * t + p[3]);
}

// ---- Spectrum --------------------------------------------------------------------------------

TEST(SpectrumPeaks, SinusoidBetweenBinsFoundWithinAFractionOfABin) {
  // 1000 samples at 1 kHz: 1 Hz bins; 37.3 Hz lies 0.3 bin from a bin centre, where Hann
  // without interpolation would be off by 0.3 bin. The log-parabola through the Hann main
  // lobe |sinc δ / (1 − δ²)| is biased by 0.016 bin at this offset (at most 0.016 bin at
  // any offset): tolerance 0.02 bin.
  const double dt = 1e-3, p[] = {5.0, 2.0, 37.3, 0.4};
  const Spectrum s = amplitude_spectrum(sampled(1000, dt, cosine, p), dt);
  EXPECT_DOUBLE_EQ(s.resolution, 1.0);
  EXPECT_DOUBLE_EQ(s.frequency[37], 37.0);
  const auto peaks = dominant_frequencies(s, 3);
  ASSERT_FALSE(peaks.empty());
  EXPECT_NEAR(peaks[0].frequency, 37.3, 0.02 * s.resolution);
  // Scalloping at 0.3 bin is 5.7 % for Hann; the interpolated amplitude is biased by +1.45 %
  // there (at most 3.8 %, at half a bin): tolerance 2 %.
  EXPECT_NEAR(peaks[0].amplitude, 2.0, 0.02 * 2.0);
}

TEST(SpectrumPeaks, TwoSinusoidsRankedByAmplitude) {
  // Two tones 83 bins apart (no lobe overlap beyond Hann's 1/k³ sidelobes), both 0.3 bin off
  // a bin centre: the biases of the test above, 0.016 bin and 1.45 %.
  const double dt = 1e-3;
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 0.5 * std::sin(2 * kPi * 120.7 * i * dt) + 2.0 * std::cos(2 * kPi * 37.3 * i * dt);
  const auto peaks = dominant_frequencies(amplitude_spectrum(x, dt), 2);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].frequency, 37.3, 0.02);
  EXPECT_NEAR(peaks[1].frequency, 120.7, 0.02);
  EXPECT_NEAR(peaks[1].amplitude, 0.5, 0.02 * 0.5);
}

TEST(SpectrumAmplitude, CoherentGainCorrectionGivesTheSinusoidAmplitude) {
  // A tone exactly on bin 50 has all its energy in that bin for every periodic window; the
  // amplitude divided by Σw is exact to round-off. The coherent gains are the known ones.
  const double dt = 1e-3, p[] = {0.0, 3.0, 50.0, 1.1};
  const std::vector<double> x = sampled(1000, dt, cosine, p);
  struct W {
    SpectralWindow w;
    double gain, enbw;
  };
  for (const W& w :
       {W{SpectralWindow::rectangular, 1.0, 1.0}, W{SpectralWindow::hann, 0.5, 1.5},
        W{SpectralWindow::hamming, 0.54, 1.3628}, W{SpectralWindow::blackman, 0.42, 1.7268}}) {
    SpectrumOptions o;
    o.window = w.w;
    const Spectrum s = amplitude_spectrum(x, dt, o);
    EXPECT_NEAR(s.amplitude[50], 3.0, 1e-10);
    EXPECT_NEAR(s.coherent_gain, w.gain, 1e-12);
    EXPECT_NEAR(s.noise_bandwidth, w.enbw, 1e-4);  // ENBW table values to 4 decimals
  }
}

TEST(SpectrumAmplitude, ParsevalForTheRectangularWindow) {
  // With no window and no baseline removed, mean(x²) = A_0² + Σ A_k²/2 + A_Nyq² (one-sided
  // amplitudes): Parseval's theorem, exact to round-off; odd and even lengths.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.3, 1.0);
  for (std::size_t n : {512u, 513u}) {
    std::vector<double> x(n);
    double mean_square = 0.0;
    for (double& v : x) {
      v = g(rng);
      mean_square += v * v / n;
    }
    SpectrumOptions o;
    o.window = SpectralWindow::rectangular;
    o.baseline = SpectralBaseline::none;
    const Spectrum s = amplitude_spectrum(x, 1.0, o);
    double sum = 0.0;
    for (std::size_t k = 0; k < s.amplitude.size(); ++k) {
      const bool single = k == 0 || (n % 2 == 0 && k == n / 2);
      sum += single ? s.amplitude[k] * s.amplitude[k] : 0.5 * s.amplitude[k] * s.amplitude[k];
    }
    EXPECT_NEAR(sum, mean_square, 1e-12 * mean_square) << n;
  }
}

TEST(SpectrumAmplitude, BaselineAndZeroPadding) {
  // A decaying oscillation around a static value 7: subtracting the final value leaves a DC
  // bin equal to the mean of the oscillation only; zero-padding refines the frequency axis
  // without changing a bin-centred amplitude.
  const double dt = 1e-3;
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 7.0 + std::exp(-double(i) / 100.0) * std::cos(2 * kPi * 50.0 * i * dt);
  SpectrumOptions o;
  o.window = SpectralWindow::rectangular;
  o.baseline = SpectralBaseline::final_value;
  o.static_value = 7.0;
  double mean = 0.0;
  for (double v : x) mean += (v - 7.0) / x.size();
  EXPECT_NEAR(amplitude_spectrum(x, dt, o).amplitude[0], std::abs(mean), 1e-12);
  o.static_value = std::nan("");  // from the last 10 %, where the oscillation is < e^-9
  EXPECT_NEAR(amplitude_spectrum(x, dt, o).amplitude[0], std::abs(mean), 1e-3);

  const double p[] = {0.0, 1.0, 50.0, 0.0};
  const std::vector<double> tone = sampled(1000, dt, cosine, p);
  SpectrumOptions padded;
  padded.fft_size = 4000;
  const Spectrum s = amplitude_spectrum(tone, dt, padded);
  EXPECT_DOUBLE_EQ(s.resolution, 0.25);
  EXPECT_NEAR(s.amplitude[200], 1.0, 1e-10);
  EXPECT_THROW(
      amplitude_spectrum(
          tone, dt, SpectrumOptions{SpectralWindow::hann, SpectralBaseline::mean, 0.0, 0.1, 10}),
      InputError);
}

// ---- Envelope ----------------------------------------------------------------------------------

TEST(Envelope, GaussianModulatedCosineHasTheGaussianAsEnvelope) {
  // g(t) cos(ω t) with g narrow-band relative to ω: H[g cos] = g sin (Bedrosian) up to the part
  // of g's spectrum above ω, ~ exp(−(ωσ)²/2) ≈ e^-790 here; the pulse is ~0 at the edges so
  // the circular transform adds nothing: agreement to 1e-9 of the peak.
  const std::size_t n = 2000;
  const double dt = 1e-3, tc = 1.0, sigma = 0.1, f = 40.0;
  std::vector<double> x(n), g(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * dt;
    g[i] = std::exp(-0.5 * std::pow((t - tc) / sigma, 2));
    x[i] = g[i] * std::cos(2 * kPi * f * t + 0.3);
  }
  const std::vector<double> e = envelope(x);
  double worst = 0.0;
  for (std::size_t i = 200; i < n - 200; ++i) worst = std::max(worst, std::abs(e[i] - g[i]));
  EXPECT_LT(worst, 1e-9);
}

TEST(Envelope, ArrivalTimeOfADelayedPulseIsShiftedByTheDelay) {
  // Envelope of a Gaussian pulse (σ = 20 dt) centred at tc reaches half its maximum at
  // tc − σ√(2 ln 2). Linear interpolation between samples errs by ≈ (dt²/8)|e''|/|e'| ≈ 0.002 dt
  // there: tolerance 0.01 dt. Delays by a fractional number of samples shift it exactly.
  const double dt = 1e-4, sigma = 20 * dt, t_start = 0.5;
  auto pulse = [&](double delay) {
    std::vector<double> x(1000);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double t = i * dt;
      x[i] =
          std::exp(-0.5 * std::pow((t - 0.03 - delay) / sigma, 2)) * std::cos(2 * kPi * 2000 * t);
    }
    return x;
  };
  const double half = 0.03 - sigma * std::sqrt(2 * std::log(2.0));
  for (double tau : {0.0, 12.37 * dt, 250.6 * dt}) {
    EXPECT_NEAR(envelope_arrival_time(pulse(tau), dt, t_start), t_start + half + tau, 0.01 * dt)
        << tau;
  }
  // Other fractions of the maximum: tc − σ√(−2 ln f).
  EXPECT_NEAR(envelope_arrival_time(pulse(0.0), dt, 0.0, 0.1),
              0.03 - sigma * std::sqrt(-2 * std::log(0.1)), 0.01 * dt);
  EXPECT_TRUE(std::isnan(envelope_arrival_time(std::vector<double>(10, 0.0), dt)));
}

// ---- Cross-correlation -------------------------------------------------------------------------

std::vector<double> gaussian_pulse(std::size_t n, double centre, double width) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::exp(-0.5 * std::pow((i - centre) / width, 2));
  return x;
}

TEST(Correlation, MatchesTheDirectSum) {
  // c[m + Nx − 1] = Σ x[n] y[n + m] by brute force, different lengths: round-off only.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(37), y(52);
  for (double& v : x) v = g(rng);
  for (double& v : y) v = g(rng);
  const std::vector<double> c = cross_correlation(x, y);
  ASSERT_EQ(c.size(), x.size() + y.size() - 1);
  for (long m = -36; m <= 51; ++m) {
    double direct = 0.0;
    for (long i = 0; i < 37; ++i)
      if (i + m >= 0 && i + m < 52) direct += x[i] * y[i + m];
    EXPECT_NEAR(c[m + 36], direct, 1e-12);
  }
}

TEST(Correlation, RecoversAFractionalShiftWithSign) {
  // y = x delayed by 5.3 samples (Gaussian of 8 samples: the correlation is a Gaussian of
  // 8√2 samples whose top a parabola fits to ≈ 0.005 sample): lag +5.3 dt; swapping gives −5.3.
  const double dt = 2e-6;
  const std::vector<double> x = gaussian_pulse(256, 100.0, 8.0),
                            y = gaussian_pulse(256, 105.3, 8.0);
  const CorrelationLag r = correlation_lag(x, y, dt);
  EXPECT_EQ(r.lag_samples, 5);
  EXPECT_NEAR(r.lag, 5.3 * dt, 0.02 * dt);
  EXPECT_NEAR(correlation_lag(y, x, dt).lag, -5.3 * dt, 0.02 * dt);
  EXPECT_GT(r.coefficient, 0.99);
  EXPECT_LE(r.coefficient, 1.0);
}

TEST(Correlation, NoCircularWrapForLongLags) {
  // A lag of 230 samples in 300-sample series: a circular correlation of length 300 would put
  // it at −70. The search can also be limited to |lag| ≤ max_lag.
  const double dt = 1.0;
  const std::vector<double> x = gaussian_pulse(200, 20.0, 5.0), y = gaussian_pulse(300, 250.4, 5.0);
  EXPECT_NEAR(correlation_lag(x, y, dt).lag, 230.4, 0.02);
  std::vector<double> two = gaussian_pulse(300, 250.4, 5.0), near = gaussian_pulse(300, 30.0, 5.0);
  for (std::size_t i = 0; i < two.size(); ++i) two[i] += 0.5 * near[i];
  EXPECT_NEAR(correlation_lag(x, two, dt).lag, 230.4, 0.05);       // the larger copy
  EXPECT_NEAR(correlation_lag(x, two, dt, 50.0).lag, 10.0, 0.05);  // the one within 50 s
}

// ---- Line fit and wave speed --------------------------------------------------------------------

TEST(LineFit, ExactDataGivesExactSlopeAndZeroErrors) {
  std::vector<double> x, y;
  for (int i = 0; i < 10; ++i) {
    x.push_back(0.5 * i);
    y.push_back(3.0 - 2.0 * x.back());
  }
  const LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.slope, -2.0, 1e-14);
  EXPECT_NEAR(f.intercept, 3.0, 1e-14);
  EXPECT_NEAR(f.slope_error, 0.0, 1e-14);
  EXPECT_NEAR(f.intercept_error, 0.0, 1e-14);
  EXPECT_EQ(f.points, 10);
  const LineFit two = fit_line({0.0, 1.0}, {1.0, 2.0});  // n = 2: no degrees of freedom left
  EXPECT_NEAR(two.slope, 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(two.slope_error));
  EXPECT_THROW(fit_line({1.0, 1.0, 1.0}, {0.0, 1.0, 2.0}), InputError);
  EXPECT_THROW(fit_line({1.0}, {0.0}), InputError);
}

TEST(LineFit, StandardErrorsMatchTheAnalyticFormulaOnNoisyData) {
  // y = a + b x + N(0, σ²) at n = 20 fixed x. Analytic: var b = σ²/Sxx, var a = σ²(1/n + x̄²/Sxx).
  // Over M = 4000 fits (fixed seed): the mean of the reported s_b² is unbiased for var b, and
  // the spread of the fitted slopes is √(var b). Relative sampling errors ≈ √(2/((n−2)M)) = 0.5 %
  // and 1/√(2M) = 1.1 %: tolerances 2 % and 4 % (≈ 4σ).
  const int n = 20, M = 4000;
  const double sigma = 0.3, a = 1.0, b = 2.5;
  std::vector<double> x(n);
  double xm = 0.0;
  for (int i = 0; i < n; ++i) xm += (x[i] = 0.1 * i * i) / n;  // uneven spacing
  double sxx = 0.0;
  for (double v : x) sxx += (v - xm) * (v - xm);
  const double var_b = sigma * sigma / sxx, var_a = sigma * sigma * (1.0 / n + xm * xm / sxx);
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> g(0.0, sigma);
  double mean_sb2 = 0.0, mean_sa2 = 0.0, sum_b = 0.0, sum_b2 = 0.0;
  std::vector<double> y(n), w(n, 4.0);
  for (int k = 0; k < M; ++k) {
    for (int i = 0; i < n; ++i) y[i] = a + b * x[i] + g(rng);
    const LineFit f = fit_line(x, y);
    mean_sb2 += f.slope_error * f.slope_error / M;
    mean_sa2 += f.intercept_error * f.intercept_error / M;
    sum_b += f.slope;
    sum_b2 += f.slope * f.slope;
    if (k == 0) {  // equal weights are the unweighted fit, whatever their scale
      const LineFit fw = fit_line(x, y, w);
      EXPECT_NEAR(fw.slope, f.slope, 1e-12);
      EXPECT_NEAR(fw.slope_error, f.slope_error, 1e-12);
      EXPECT_NEAR(fw.intercept_error, f.intercept_error, 1e-12);
    }
  }
  const double spread = std::sqrt(sum_b2 / M - std::pow(sum_b / M, 2));
  EXPECT_NEAR(mean_sb2 / var_b, 1.0, 0.02);
  EXPECT_NEAR(mean_sa2 / var_a, 1.0, 0.02);
  EXPECT_NEAR(spread / std::sqrt(var_b), 1.0, 0.04);
  EXPECT_NEAR(sum_b / M, b, 4 * std::sqrt(var_b / M));
}

TEST(LineFit, WeightedFitFollowsThePreciseData) {
  // Hand computation: points (0,0), (1,1), (2,0) with weights 1, 1, 100 give x̄ = 201/102,
  // slope = Σw(x−x̄)(y−ȳ)/Σw(x−x̄)² and the middle point pulls little.
  const LineFit f = fit_line({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0}, {1.0, 1.0, 100.0});
  const double W = 102.0, xm = 201.0 / W, ym = 1.0 / W;
  const double sxx = xm * xm + (1 - xm) * (1 - xm) + 100 * (2 - xm) * (2 - xm);
  const double sxy = (0 - xm) * (0 - ym) + (1 - xm) * (1 - ym) + 100 * (2 - xm) * (0 - ym);
  EXPECT_NEAR(f.slope, sxy / sxx, 1e-14);
  EXPECT_NEAR(f.intercept, ym - sxy / sxx * xm, 1e-14);
}

TEST(LineFit, WaveSpeedFromArrivalTimes) {
  // t = t0 + d/c exactly: c and t0 recovered to round-off with zero error. With noise σ_t on
  // each time: σ_c = c² σ_slope (first order), and c within 4 σ_c of the truth.
  const double c = 180.0, t0 = 3e-6;  // [m/s], [s]
  std::vector<double> d, t;
  for (int i = 1; i <= 8; ++i) {
    d.push_back(1e-3 * i);
    t.push_back(t0 + d.back() / c);
  }
  const WaveSpeed exact = wave_speed_from_arrivals(d, t);
  EXPECT_NEAR(exact.speed, c, 1e-9 * c);
  EXPECT_NEAR(exact.delay, t0, 1e-15);
  EXPECT_NEAR(exact.speed_error, 0.0, 1e-6);

  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.2e-6);
  std::vector<double> noisy = t, errors(t.size(), 0.2e-6);
  for (double& v : noisy) v += g(rng);
  const WaveSpeed w = wave_speed_from_arrivals(d, noisy);
  EXPECT_NEAR(w.speed_error, w.speed * w.speed * w.fit.slope_error, 1e-9 * w.speed_error);
  EXPECT_NEAR(w.speed, c, 4 * w.speed_error);
  EXPECT_GT(w.speed_error, 0.0);
  const WaveSpeed we = wave_speed_from_arrivals(d, noisy, errors);  // equal errors: same fit
  EXPECT_NEAR(we.speed, w.speed, 1e-9 * c);
  EXPECT_TRUE(std::isnan(wave_speed_from_arrivals({1.0, 2.0, 3.0}, {3.0, 2.0, 1.0}).speed));
}

}  // namespace
}  // namespace granwave::analysis

// The analysis of a run (analysis/analysis.h) on synthetic run.h5 files of known content: /static is
// an elastic strip solution, the probe series have a known arrival-time/distance slope, the stored
// events are those of the online detector.
#include "tests/scratch_dir.h"
#include "analysis/analysis.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "analysis/analysis_file.h"
#include "analysis/report.h"
#include "analysis/summary.h"
#include "io/h5.h"
#include "core/errors.h"
#include "io/elastic_file.h"
#include "tests/analysis/synthetic_run.h"
#include "tests/h5_contents.h"

namespace ga = granwave::analysis;
namespace gt = granwave::test;
namespace fs = std::filesystem;

namespace {

[[maybe_unused]] ::testing::Environment* const remove_scratch = granwave::test::remove_scratch_at_exit("analysis");

fs::path temp_dir(const std::string& name) { return granwave::test::fresh_dir("analysis", name); }

/// The paths of all object keys of a JSON document ("a.b", arrays as "a[]").
void key_paths(const nlohmann::json& j, const std::string& path, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      const std::string p = path.empty() ? k : path + "." + k;
      out.insert(p);
      key_paths(v, p, out);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) key_paths(v, path + "[]", out);
  }
}

ga::AnalysisOptions options() { return ga::AnalysisOptions{}; }

}  // namespace

// --- summary.json -------------------------------------------------------------------------------

// JSON has no NaN: numbers that could not be computed are null. Text that is not UTF-8 (a file
// name) is replaced, not passed on, so the file stays JSON; keys stay in the order written.
TEST(Summary, NonFiniteNumbersAreNullAndTheTextIsAlwaysJson) {
  ga::Analysis a;
  a.info.path = "run \"quoted\" \\ tab\t bell\x07 latin-1 \xe9.h5";
  a.info.scene_name = "µ scene";
  a.info.mean_force = std::nan("");
  a.info.friction = HUGE_VAL;
  const std::string text = ga::summary_text(a);
  const nlohmann::json j = nlohmann::json::parse(text);  // throws if it is not JSON
  EXPECT_TRUE(j.at("geometry").at("mean_force_N").is_null()) << text;
  EXPECT_TRUE(j.at("geometry").at("friction").is_null()) << text;
  EXPECT_EQ(j.at("scene_name"), "µ scene");
  EXPECT_EQ(j.at("source"), "run \"quoted\" \\ tab\t bell\x07 latin-1 \xef\xbf\xbd.h5");
  EXPECT_NE(text.find("\\u0007"), std::string::npos);
  EXPECT_LT(text.find("\"format\""), text.find("\"kind\""));
  EXPECT_LT(text.find("\"kind\""), text.find("\"geometry\""));
  EXPECT_EQ(text.back(), '\n');
}

// --- reading run.h5 -----------------------------------------------------------------------------

TEST(ReadRun, SyntheticRunGeometryFieldAndEvents) {
  const fs::path dir = temp_dir("read");
  gt::SyntheticRun spec;
  const ga::ResponseField truth = gt::write_synthetic_run((dir / "run.h5").string(), spec);
  ASSERT_FALSE(granwave::test::has_temporary_of((dir / "run.h5").string()));
  const ga::RunData run = ga::read_run((dir / "run.h5").string());
  EXPECT_EQ(run.info.status, "complete");
  EXPECT_NEAR(run.info.lx, 41 * spec.cell, 1e-12);
  EXPECT_EQ(run.info.lx_source, "/box");
  EXPECT_NEAR(run.info.wall_bottom, -20.0, 1e-9);
  EXPECT_NEAR(run.info.wall_top, 20.0, 1e-9);
  EXPECT_NEAR(run.info.force(), spec.force, 1e-18);
  ASSERT_EQ(run.field.nx, truth.nx);
  ASSERT_EQ(run.field.ny, truth.ny);
  for (std::size_t k = 0; k < truth.yy.size(); ++k) ASSERT_NEAR(run.field.yy[k], truth.yy[k], 1e-12 * (1 + std::abs(truth.yy[k])));
  EXPECT_EQ(run.probe_x.size(), 4u);
  EXPECT_EQ(run.time.size(), static_cast<std::size_t>(spec.samples));
  ASSERT_GE(run.events.size(), 2u + 4u * 4u);  // perturb, A B A' B' per probe, equilibrium
  EXPECT_EQ(run.events.front().kind, "perturb");
  EXPECT_EQ(run.events.back().kind, "equilibrium");
  const ga::Geometry g = ga::geometry_of(run.info, 0.28);
  EXPECT_NEAR(g.lx, 41.0, 1e-9);
  EXPECT_NEAR(g.force_height, 20.0, 1e-9);
  EXPECT_NEAR(g.strip_height, 40.0, 1e-9);
  EXPECT_TRUE(g.rough);
}

TEST(ReadRun, PeriodFromTheSeamWhenCellsDoNotTile) {
  // L_x = 40.4 l: the grid still has 41 columns (two clipped at the seam), nx·l would be 1.5 % off.
  const fs::path dir = temp_dir("seam");
  gt::SyntheticRun spec;
  spec.lx = 40.4;
  spec.samples = 64;
  gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::RunData run = ga::read_run((dir / "run.h5").string());
  EXPECT_EQ(run.field.nx, 41);
  EXPECT_NEAR(run.info.lx / spec.cell, 40.4, 1e-9);
  EXPECT_LT(std::abs(run.field.x.front()), 20.0);  // the clipped seam column's centroid moved inwards
  EXPECT_DOUBLE_EQ(run.field.x.front(), -run.field.x.back());
}

TEST(ReadRun, MissingOrGarbledFilesAreInputErrors) {
  const fs::path dir = temp_dir("bad");
  EXPECT_THROW(ga::read_run((dir / "nope.h5").string()), granwave::InputError);
  {
    std::ofstream(dir / "garbled.h5") << "this is not HDF5\n";
  }
  EXPECT_THROW(ga::read_run((dir / "garbled.h5").string()), granwave::InputError);
  // A run file of the earlier layout (no layout_version), and one of this layout with nothing in it.
  for (const auto& [name, version, message] : {std::tuple{"old.h5", 0L, "layout version 1"},
                                                std::tuple{"empty.h5", 2L, "no /reference/x"}}) {
    {
      auto f = granwave::h5::File::create((dir / name).string());
      f.attr("/", "scene", std::string("name = \"x\"\n"));
      if (version) f.attr("/", "layout_version", version);
      else f.write("/reference/x", std::vector<double>{0.0, 1e-3}, "m", "x");  // a run's, of layout 1
      f.commit();
    }
    try {
      ga::read_run((dir / name).string());
      ADD_FAILURE() << "expected InputError for " << name;
    } catch (const granwave::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

// --- statics ------------------------------------------------------------------------------------

TEST(AnalyzeStatic, ExactElasticStripIsRecognised) {
  const fs::path dir = temp_dir("exact");
  gt::SyntheticRun spec;
  spec.samples = 64;
  gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::RunData run = ga::read_run((dir / "run.h5").string());
  const ga::StaticAnalysis s = ga::analyze_static(run.field, ga::geometry_of(run.info, spec.nu), options());
  ASSERT_EQ(s.rows.size(), 38u);  // y = −19 … 19 without 0
  ASSERT_EQ(s.references.size(), 4u);
  const ga::ReferenceComparison& strip = s.references[2];
  ASSERT_EQ(strip.name, "strip_rough");
  // The same field analysed the same way: identical widths and slopes.
  EXPECT_NEAR(s.slope_below.slope_origin, strip.slope_below.slope_origin, 1e-9);
  EXPECT_NEAR(s.slope_above.slope_origin, strip.slope_above.slope_origin, 1e-9);
  EXPECT_LT(strip.rms_yy, 1e-9);
  EXPECT_LT(strip.rms_xx, 1e-9);
  EXPECT_LT(strip.rms_xy, 1e-9);
  EXPECT_EQ(s.follows, "strip");
  EXPECT_EQ(s.closest, "strip_rough");
  EXPECT_TRUE(s.single_peak);
  // A point force midway between identical walls: the dilatation above mirrors the compression below.
  ASSERT_EQ(s.symmetry.size(), 19u);
  EXPECT_LT(s.symmetry_yy.mean, 1e-6);
  EXPECT_LT(s.symmetry_xx.mean, 1e-6);
  EXPECT_LT(s.symmetry_xy.mean, 1e-6);
  // The layer carries the whole force below it, the strip about half: they differ, and the layer
  // is clearly not what this field is.
  const ga::ReferenceComparison& layer = s.references[0];
  ASSERT_EQ(layer.name, "layer_rough");
  EXPECT_GT(layer.rms_yy, 0.2);
  EXPECT_GT(std::abs(layer.slope_below.slope_origin - strip.slope_below.slope_origin), 0.01);
}

TEST(AnalyzeStatic, NoisyElasticStripFitsElasticWithOnePeak) {
  const fs::path dir = temp_dir("noisy");
  gt::SyntheticRun spec;
  spec.samples = 64;
  spec.noise = 5e-4;  // [1]; σ_yy·l/f is 0.3 at |y| = 1 and ≈ 0.02 near the walls
  const ga::ResponseField clean = gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::RunData run = ga::read_run((dir / "run.h5").string());
  const ga::Geometry g = ga::geometry_of(run.info, spec.nu);
  const ga::StaticAnalysis s = ga::analyze_static(run.field, g, options());
  const ga::ReferenceComparison& strip = s.references[2];
  // W/|y| of the simulation matches the elastic reference's within its error.
  const double k = s.slope_below.slope_origin, ke = s.slope_below.slope_origin_error;
  EXPECT_NEAR(k, strip.slope_below.slope_origin, std::max(3 * ke, 0.01 * k)) << "± " << ke;
  EXPECT_NEAR(s.slope_above.slope_origin, strip.slope_above.slope_origin, std::max(3 * s.slope_above.slope_origin_error, 0.01 * k));
  for (const ga::RowProfile& r : s.rows) EXPECT_EQ(r.peaks, 1) << "y = " << r.y;
  EXPECT_TRUE(s.single_peak);
  ASSERT_TRUE(s.has_fits_below);
  ASSERT_TRUE(s.has_fits_above);
  EXPECT_EQ(s.fits_below.best, ga::Model::elastic);
  EXPECT_EQ(s.fits_above.best, ga::Model::elastic);
  EXPECT_NEAR(s.fits_below.elastic.amplitude, 1.0, 0.01);
  int elastic_rows = 0;
  for (const auto& h : s.fits_below.heights) elastic_rows += h.best == ga::Model::elastic;
  EXPECT_GE(elastic_rows, static_cast<int>(s.fits_below.heights.size()) * 3 / 4);
  EXPECT_EQ(s.follows, "strip");
  (void)clean;
}

TEST(AnalyzeStatic, EnsembleErrorsAreFitWeights) {
  // 20 noisy copies of the strip field, averaged: the standard errors become absolute weights, so
  // the elastic joint fit's reduced χ² is ≈ 1 (errors estimated from 20 samples: E ≈ 19/17).
  const fs::path dir = temp_dir("ensemble");
  gt::SyntheticRun spec;
  spec.samples = 64;
  const ga::ResponseField clean = gt::write_synthetic_run((dir / "run.h5").string(), spec);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 2e-3);
  std::vector<ga::ResponseField> fields;
  for (int k = 0; k < 20; ++k) {
    ga::ResponseField f = clean;
    for (auto* v : {&f.xx, &f.yy, &f.xy})
      for (double& x : *v) x += n(rng);
    fields.push_back(f);
  }
  const ga::ResponseField mean = ga::average_fields(fields);
  ASSERT_TRUE(mean.has_errors());
  ga::Geometry g;
  g.lx = 41;
  g.force_height = 20;
  g.strip_height = 40;
  g.nu = spec.nu;
  const ga::StaticAnalysis s = ga::analyze_static(mean, g, options());
  ASSERT_TRUE(s.has_fits_below);
  ASSERT_FALSE(s.rows.front().yy_error.empty());
  EXPECT_EQ(s.fits_below.best, ga::Model::elastic);
  EXPECT_GT(s.fits_below.elastic.reduced_chi2, 0.8);
  EXPECT_LT(s.fits_below.elastic.reduced_chi2, 1.6);
  EXPECT_GT(s.fits_below.parabolic.reduced_chi2, 3.0);
}

// --- waves --------------------------------------------------------------------------------------

TEST(AnalyzeWaves, SpeedFrequencyAndEventsOfASyntheticFront) {
  const fs::path dir = temp_dir("waves");
  gt::SyntheticRun spec;
  gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::RunData run = ga::read_run((dir / "run.h5").string());
  const ga::WaveAnalysis w = ga::analyze_waves(run, options());
  ASSERT_EQ(w.probes.size(), 4u);
  EXPECT_FALSE(w.resampled);
  EXPECT_NEAR(w.dt, spec.dt, 1e-15);
  EXPECT_EQ(w.reference_probe, 0);
  // Arrival time against distance has slope 1/c: all three arrival sets recover c.
  for (const ga::WaveSpeed* c : {&w.envelope, &w.correlation, &w.front}) {
    EXPECT_NEAR(c->speed, spec.wave_speed, 0.01 * spec.wave_speed);
    EXPECT_TRUE(std::isfinite(c->speed_error));
    EXPECT_LT(c->speed_error, 0.01 * spec.wave_speed);
    EXPECT_EQ(c->fit.points, 4);
  }
  EXPECT_NEAR(w.front.delay, spec.delay, 0.5e-6);
  for (const ga::ProbeWaves& p : w.probes) {
    // The damped oscillation is among the dominant frequencies.
    bool found = false;
    for (const ga::SpectralPeak& pk : p.dominant)
      found = found || std::abs(pk.frequency - spec.oscillation_frequency) < 3 * p.spectrum.resolution;
    EXPECT_TRUE(found) << "probe at y = " << p.y;
    EXPECT_GT(p.correlation_coefficient, 0.9);
    // Offline events: all four found, and the same as the online detector's.
    ASSERT_EQ(p.checks.size(), 4u);
    for (const ga::EventCheck& c : p.checks) {
      EXPECT_TRUE(c.offline_found) << c.kind;
      EXPECT_TRUE(c.stored_found) << c.kind;
      EXPECT_TRUE(c.match) << c.kind << " dt = " << c.delta;
    }
    EXPECT_TRUE(p.events_match);
  }
  EXPECT_TRUE(w.has_stored_events);
  EXPECT_TRUE(w.events_match);
}

TEST(AnalyzeWaves, ShiftedStoredEventsAreReportedAsMismatch) {
  const fs::path dir = temp_dir("shift");
  gt::SyntheticRun spec;
  spec.event_shift = 1e-6;  // 20 samples
  gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::WaveAnalysis w = ga::analyze_waves(ga::read_run((dir / "run.h5").string()), options());
  EXPECT_TRUE(w.has_stored_events);
  EXPECT_FALSE(w.events_match);
  for (const ga::ProbeWaves& p : w.probes) {
    EXPECT_FALSE(p.checks[0].match);
    EXPECT_NEAR(p.checks[0].delta, -1e-6, 1e-12);
    EXPECT_TRUE(p.checks[1].match);  // B was stored unshifted
  }
}

TEST(AnalyzeWaves, NonUniformTimesAreResampled) {
  ga::RunData run;
  run.info.cell = 0.5e-3;
  run.info.wall_bottom = -20;
  run.info.wall_top = 20;
  run.info.force_y = -1e-6;
  run.probe_x = {0, 0};
  run.probe_y = {-2, -6};
  const double c = 250.0, dt = 4e-8;
  for (int i = 0; i < 3000; ++i) run.time.push_back(i * dt + (i % 2 ? 0.3 * dt : 0.0));
  run.sigma_yy.resize(2);
  for (int p = 0; p < 2; ++p)
    for (double t : run.time) {
      const double ta = 1e-6 + 0.5e-3 * std::abs(run.probe_y[p]) / c;
      run.sigma_yy[p].push_back(0.5 * (1 + std::tanh((t - ta) / 3e-7)) * (1 + std::exp(-std::max(t - ta, 0.0) / 5e-6)));
    }
  run.sigma_xx = run.sigma_xy = run.sigma_yy;
  const ga::WaveAnalysis w = ga::analyze_waves(run, options());
  EXPECT_TRUE(w.resampled);
  EXPECT_NEAR(w.envelope.speed, c, 0.02 * c);
  EXPECT_NEAR(w.correlation.speed, c, 0.02 * c);
  EXPECT_TRUE(std::isnan(w.envelope.speed_error));  // two probes: no degree of freedom
  EXPECT_FALSE(w.has_stored_events);
}

// A hybrid run's record stops at B', mid-ringing, and its final state comes from the static solve
// (/static). A tone a·cos(2π k₀ t / T) on bin k₀ = 8 of the record about that final value S: the
// Hann-windowed spectrum of σ − S has amplitude a at k₀ and nothing at DC (the window's transform of
// an on-bin tone reaches only bins k₀ ± 1). The sample at t = 0 (σ = 0, the force just on) has
// window weight 0. The last tenth's mean, the old baseline, is S plus part of a period of the tone,
// which shows up at DC.
TEST(AnalyzeWaves, SpectrumOfARecordCutBeforeEquilibriumIsAboutTheStaticFinalValue) {
  ga::RunData run;
  run.info.cell = 0.5e-3;
  run.info.wall_bottom = -20;
  run.info.wall_top = 20;
  run.info.force_y = -1e-6;
  run.probe_x = {0};
  run.probe_y = {-2};
  const double S = 3e-4, a = 1e-4, dt = 4e-8;  // [N/m], [N/m], [s]
  const int n = 256, k0 = 8;
  run.field.ix_min = 0;
  run.field.iy_min = -2;
  run.field.nx = run.field.ny = 1;
  run.field.x = {0.0};
  run.field.yy = {S * run.info.cell / run.info.force()};  // σ·l/f
  run.field.xx = run.field.xy = {0.0};
  run.sigma_yy.resize(1);
  for (int i = 0; i < n; ++i) {
    run.time.push_back(i * dt);
    run.sigma_yy[0].push_back(i == 0 ? 0.0 : S + a * std::cos(2 * M_PI * k0 * i / n));
  }
  run.sigma_xx = run.sigma_xy = run.sigma_yy;
  const ga::WaveAnalysis w = ga::analyze_waves(run, options());
  ASSERT_EQ(w.probes.size(), 1u);
  const ga::ProbeWaves& p = w.probes[0];
  EXPECT_TRUE(p.final_from_static);
  EXPECT_NEAR(p.final_value, S, 1e-12 * S);
  ASSERT_EQ(p.spectrum.amplitude.size(), std::size_t(n / 2 + 1));
  EXPECT_NEAR(p.spectrum.frequency[k0], k0 / (n * dt), 1e-9 * k0 / (n * dt));
  EXPECT_NEAR(p.spectrum.amplitude[k0], a, 1e-9 * a);
  EXPECT_LT(p.spectrum.amplitude[0], 1e-9 * a);
  for (int k = k0 + 2; k <= n / 2; ++k) EXPECT_LT(p.spectrum.amplitude[k], 1e-9 * a) << "bin " << k;

  // Without a static field the last tenth's mean is all there is, and is said to be.
  run.field = {};
  const ga::ProbeWaves q = ga::analyze_waves(run, options()).probes[0];
  EXPECT_FALSE(q.final_from_static);
  EXPECT_GT(std::abs(q.final_value - S), 0.1 * a);
}

// --- the whole analysis and its files -----------------------------------------------------------

TEST(WriteAnalysis, ThreeFilesWithValidJsonAndDocumentedKeys) {
  const fs::path dir = temp_dir("files");
  gt::SyntheticRun spec;
  spec.noise = 5e-4;
  gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::Analysis a = ga::analyze_run(ga::read_run((dir / "run.h5").string()), 0.28, options());
  const auto paths = ga::write_analysis(a, (dir / "out").string());
  ASSERT_EQ(paths.size(), 3u);
  for (const auto& p : paths) EXPECT_TRUE(fs::exists(p)) << p;
  for (const auto& e : fs::directory_iterator(dir / "out")) EXPECT_NE(e.path().extension(), ".tmp") << e.path();

  std::ifstream in(dir / "out" / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  std::set<std::string> keys;
  key_paths(nlohmann::json::parse(text.str()), "", keys);  // throws if it is not JSON
  for (const char* key :
       {"kind", "source", "geometry.lx_l", "geometry.force_height_l", "geometry.strip_height_l", "geometry.nu",
        "waves.dt_s", "waves.probes[].arrival_envelope_s", "waves.probes[].arrival_correlation_s",
        "waves.probes[].dominant_frequencies_Hz", "waves.probes[].events[].match", "waves.speed_envelope_m_per_s",
        "waves.speed_envelope_error_m_per_s", "waves.speed_correlation_m_per_s", "waves.speed_front_m_per_s",
        "waves.events_match", "statics.rows_y_l", "statics.fwhm_l", "statics.peaks", "statics.width_slope_below",
        "statics.width_slope_below_error", "statics.width_slope_above", "statics.single_peak",
        "statics.symmetry.mean_yy", "elastic.follows", "elastic.references.layer_rough.width_slope_below",
        "elastic.references.strip_rough.width_slope_below", "elastic.references.strip_smooth.rms_yy",
        "fits.below.best", "fits.below.joint.elastic.reduced_chi2", "fits.below.joint.parabolic.D_l",
        "fits.below.joint.hyperbolic.c", "fits.above.best", "fits.below.per_row.best", "statics.width_l",
        "estimates.width_slope_below.value", "estimates.width_slope_below.error", "estimates.misfit.strip_rough.yy.value",
        "estimates.wall_shear.value", "estimates.rows.width_l"})
    EXPECT_TRUE(keys.count(key)) << key;
  // Every documented key prefix exists (the docs table names them in backticks).
  const std::string docs = ga::summary_docs();
  EXPECT_NE(docs.find("`waves.speed_{envelope,correlation,front}_m_per_s`"), std::string::npos);
  // docs/formats.md's table of the keys is this one, not a copy that went stale.
  std::ifstream formats_in(std::string(GRANWAVE_SOURCE_DIR) + "/docs/formats.md");
  std::stringstream formats;
  formats << formats_in.rdbuf();
  EXPECT_NE(formats.str().find(docs.substr(docs.find('\n') + 1)), std::string::npos)
      << "docs/formats.md's summary.json section differs from analysis/summary.cpp summary_docs()";
  EXPECT_NE(text.str().find("\"follows\": \"strip\""), std::string::npos);
  EXPECT_NE(text.str().find("\"events_match\": true"), std::string::npos);

  std::ifstream rin(dir / "out" / "report.md");
  std::stringstream report;
  report << rin.rdbuf();
  EXPECT_NE(report.str().find("follows the strip"), std::string::npos);
  EXPECT_NE(report.str().find("The offline events match the stored ones"), std::string::npos);
  EXPECT_NE(report.str().find("## summary.json"), std::string::npos);
  EXPECT_NE(report.str().find(ga::wave_speed_guidance()), std::string::npos);  // which speed to quote
  EXPECT_NE(report.str().find("m/s"), std::string::npos);
  // Each figure's link carries its caption below it: what the figure shows is said here, not in
  // its titles (scripts/figures*.py draw a few words per panel).
  for (const std::string stem : {"fig3a_probes", "fig4a_profiles", "fig4b_width", "spectra"}) {
    const std::string caption = ga::figure_caption(stem);
    EXPECT_GT(caption.size(), 80u) << stem << ": no caption";
    EXPECT_NE(report.str().find("](figures/" + stem + ".png)\n\n*" + caption + "*"), std::string::npos) << stem;
  }

  const auto h5 = granwave::h5::File::open((dir / "out" / "analysis.h5").string());
  EXPECT_EQ(h5.read_attr_string("/statics/fwhm", "unit"), "l");
  EXPECT_EQ(h5.read_attr_string("/waves/spectrum/frequency", "unit"), "Hz");
  EXPECT_NEAR(h5.read_scalar("/waves/speed/envelope/speed"), spec.wave_speed, 0.01 * spec.wave_speed);
  EXPECT_EQ(h5.read_strings("/fits/below/best").size(), 19u);
}

// --- one unit for the response per unit force ---------------------------------------------------

namespace {

/// The `unit` attributes of every dataset of an HDF5 file, by dataset path (trailing NULs of a
/// fixed-length string dropped).
std::map<std::string, std::string> unit_attributes(const std::string& path) {
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : gt::h5_contents(path, {})) {
    const std::size_t at = key.rfind("@unit");
    if (at == std::string::npos || at + 5 != key.size()) continue;
    out[key.substr(0, at)] = value.substr(0, value.find('\0'));
  }
  return out;
}

/// A dataset that holds σ·l/f (a stress per unit force): sigma_* fields and their errors, the
/// rows' fitted peaks, the wall shear estimate.
bool holds_response_per_unit_force(const std::string& name) {
  const std::string leaf = name.substr(name.rfind('/') + 1);
  return leaf.rfind("sigma_", 0) == 0 || name.find("/estimates/rows/peak") == 0 ||
         name.find("/estimates/wall_shear/") == 0;
}

}  // namespace

// σ·l/f is a 2D stress [N/m] times a length [m] over a force [N]: dimensionless, unit "1" in
// analysis.h5 and elastic.h5, no "_per_l" (or any other unit suffix) in summary.json, and "[1]"
// after it in report.md.
TEST(UnitLanguage, ResponsePerUnitForceIsDimensionlessInEveryFile) {
  const fs::path dir = temp_dir("units");
  gt::SyntheticRun spec;
  spec.noise = 5e-4;
  gt::write_synthetic_run((dir / "run.h5").string(), spec);
  const ga::Analysis a = ga::analyze_run(ga::read_run((dir / "run.h5").string()), 0.28, options());
  ga::write_analysis(a, (dir / "out").string());

  granwave::io::ElasticField e;
  e.x = {-1.0, 0.0, 1.0};
  e.depth = {1.0, 2.0};
  e.sigma_xx = e.sigma_yy = e.sigma_xy = std::vector<double>(6, 0.1);
  e.problem = "layer";
  e.walls = "rough";
  granwave::io::write_elastic((dir / "elastic.h5").string(), e);

  for (const fs::path& file : {dir / "out" / "analysis.h5", dir / "elastic.h5"}) {
    const auto units = unit_attributes(file.string());
    int stresses = 0;
    for (const auto& [name, unit] : units) {
      EXPECT_NE(unit, "1/l") << file << " " << name;
      if (!holds_response_per_unit_force(name)) continue;
      EXPECT_EQ(unit, "1") << file << " " << name << " holds sigma * l / f";
      ++stresses;
    }
    EXPECT_GE(stresses, 3) << file << ": sigma_xx, sigma_yy, sigma_xy at least";
  }
  EXPECT_EQ(unit_attributes((dir / "out" / "analysis.h5").string()).at("/estimates/wall_shear/value"), "1");

  std::ifstream in(dir / "out" / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  std::set<std::string> keys;
  key_paths(nlohmann::json::parse(text.str()), "", keys);
  for (const std::string& k : keys) EXPECT_EQ(k.find("per_l"), std::string::npos) << k;
  for (const char* k : {"statics.peak_sigma_yy", "estimates.rows.peak", "estimates.rows.peak_error",
                        "estimates.wall_shear.value", "fits.below.joint.parabolic.rms"})
    EXPECT_TRUE(keys.count(k)) << k;
  EXPECT_EQ(ga::summary_docs().find("1/l"), std::string::npos);

  std::ifstream rin(dir / "out" / "report.md");
  std::stringstream report;
  report << rin.rdbuf();
  EXPECT_EQ(report.str().find("1/l"), std::string::npos) << "report.md still says 1/l";
  EXPECT_NE(report.str().find("σ·l/f [1]"), std::string::npos);
}

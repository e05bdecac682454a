// The wave field's analysis end to end (`granwave run` with probes.wave_every, then `analyze`):
// the wave groups of analysis.h5 with their units, the same dispersion from the linearised and
// the full dynamics at f = 1e-6 <f>, the long-wavelength speeds against the packing's moduli,
// and a row source analysed for its waves only.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "../scratch_dir.h"
#include "../shared_folder.h"
#include "io/h5.h"

namespace granwave {
namespace {

namespace fs = std::filesystem;
const auto* kScratch = test::remove_scratch_at_exit("dispersion_cli");

/// A 1 200-grain packing with walls (L_x ≈ 7 mm ≈ 35 grains), prepared once per ctest run.
fs::path packing_dir() {
  static const fs::path d = test::shared_packing(
      "name = \"waves\"\nseed = 3\n[packing]\nn_grains = 1200\n[run]\nfriction = 0.3\n[probes]\npositions = \"1,-2;1,-4\"\n");
  return d;
}

/// A run of the packing with `sets` (a wave field every 4 steps to 40 µs), analysed; its folder.
fs::path analysed(const std::string& name, const std::string& sets, int expect_analyze = 0) {
  const fs::path d = test::fresh_dir("dispersion_cli", name);
  fs::copy_file(packing_dir() / "packing.h5", d / "packing.h5");
  const std::string scene = (packing_dir() / "scene.toml").string();
  auto r = test::run_granwave(d, "run " + scene + " --out " + d.string() + " --quiet " + sets, "OMP_NUM_THREADS=1");
  EXPECT_EQ(r.code, 0) << r.err;
  r = test::run_granwave(d, "analyze " + (d / "run.h5").string() + " --quiet", "OMP_NUM_THREADS=1");
  EXPECT_EQ(r.code, expect_analyze) << r.err;
  return d;
}

const std::string kWaves = "--set probes.wave_every=4 --set probes.wave_until=4e-5 ";

nlohmann::json summary(const fs::path& d) { return nlohmann::json::parse(test::slurp(d / "summary.json")); }

// The wave groups are there, every dataset with its unit, and the report and summary say them.
TEST(DispersionCli, PointForceRunHasTheWaveGroupsWithUnits) {
  const fs::path d = analysed("point", kWaves + "--set 'run.method=\"linear\"' --set run.record_time=4e-5");
  const h5::File f = h5::File::open((d / "analysis.h5").string());
  for (const char* name : {"/dispersion/longitudinal/omega", "/dispersion/transverse/omega", "/dispersion/power_l",
                           "/dispersion/k", "/coherence/fraction", "/depth_decay/amplitude", "/statics/sigma_yy"})
    ASSERT_TRUE(f.exists(name)) << name;
  EXPECT_EQ(f.read_attr_string("/dispersion/transverse/omega", "unit"), "rad/s");
  EXPECT_EQ(f.read_attr_string("/dispersion/power_t", "unit"), "m^2/s^2");
  EXPECT_EQ(f.read_attr_string("/coherence/fraction", "unit"), "1");
  EXPECT_EQ(f.read_attr_string("/depth_decay/depth", "unit"), "m");
  // k = 2π m / L_x, L_x of the moduli's packing.
  const std::vector<double> k = f.read_doubles("/dispersion/transverse/k"),
                            mode = f.read_doubles("/dispersion/transverse/mode");
  const double lx = f.read_attr_double("/dispersion", "lx_m");
  for (std::size_t i = 0; i < k.size(); ++i) EXPECT_NEAR(k[i], 2 * M_PI * mode[i] / lx, 1e-9 * k[i]);
  const auto j = summary(d);
  EXPECT_TRUE(j["has_statics"].get<bool>());
  EXPECT_GT(j["dispersion"]["moduli"]["c_l_m_per_s"].get<double>(), j["dispersion"]["moduli"]["c_t_m_per_s"].get<double>());
  EXPECT_GE(j["dispersion"]["transverse"]["last_resolved_mode"].get<int>(), 3);
  const std::string report = test::slurp(d / "report.md");
  EXPECT_NE(report.find("## Dispersion and attenuation"), std::string::npos);
  EXPECT_NE(report.find("## Static response"), std::string::npos);
}

// Reference: at f = 1e-6 <f> the full contact law is linear in the response, so the linearised
// dynamics (run.method = "linear") and the full ones ("dynamic") give the same ω(k): every mode
// resolved by both agrees to 1e-4 of ω and to 5 % of its stated error (measured: ≤ 2e-5 of ω and
// ≤ 0.2 % of the error; the velocity fields differ by ≤ 8e-4 of their maximum), and the modes
// resolved are the same but for at most one at the threshold.
TEST(DispersionCli, LinearAndFullDynamicsGiveTheSameDispersion) {
  const fs::path lin = analysed("linear", kWaves + "--set 'run.method=\"linear\"' --set run.record_time=4e-5");
  const fs::path dyn = analysed("dynamic", kWaves + "--set run.max_time=4e-5");
  const h5::File a = h5::File::open((lin / "analysis.h5").string()), b = h5::File::open((dyn / "analysis.h5").string());
  for (const char* branch : {"longitudinal", "transverse"}) {
    const std::string g = std::string("/dispersion/") + branch;
    const std::vector<double> wa = a.read_doubles(g + "/omega"), wb = b.read_doubles(g + "/omega");
    const std::vector<double> ea = a.read_doubles(g + "/omega_error"), eb = b.read_doubles(g + "/omega_error");
    ASSERT_EQ(wa.size(), wb.size());
    int both = 0, one = 0;
    for (std::size_t m = 0; m < wa.size(); ++m) {
      if (std::isfinite(wa[m]) && std::isfinite(wb[m])) {
        ++both;
        EXPECT_NEAR(wa[m], wb[m], 1e-4 * wa[m]) << branch << " mode " << m + 1;
        EXPECT_LT(std::abs(wa[m] - wb[m]), 0.05 * std::max(ea[m], eb[m])) << branch << " mode " << m + 1;
      } else if (std::isfinite(wa[m]) != std::isfinite(wb[m])) {
        ++one;
      }
    }
    EXPECT_GE(both, 5) << branch;
    EXPECT_LE(one, 1) << branch;
  }
}

// Reference: the effective moduli of the same packing from its stiffness matrix (sim/modes.h).
// On a paper cell (N = 10⁴, 2·10³ N/m, L_x ≈ 19 mm ≈ 96 grains) the long-wavelength fit of a
// point-force run's ω(k) (k w/π ≤ 1/8, the slab's cut-off fitted out) gives c_L = √((B+G)/ρ) and
// c_T = √(G/ρ) within 3 combined errors: the fit's and 1 % for what the moduli leave out (their
// O(d/H) bias between walls, sim/modes.h, ~0.2 % here; the prestress term −p/2 of the transverse
// speed, docs/validation.md, 0.25 %). Measured: c_L 1330 ± 25 against 1298 m/s, c_T 854.9 ± 3.1
// against 855.2 m/s. (In the default scene's box, half as wide, c_T comes out 3 % low: the
// lowest mode there is at k w/π = 0.04 and the slab's cut-off is twice as large.)
TEST(DispersionCli, LongWavelengthSpeedsOfAPaperCellAreThoseOfItsModuli) {
  static const fs::path paper = test::shared_packing(
      "name = \"paper_waves\"\nseed = 1\n[packing]\nn_grains = 10000\n[run]\nfriction = 0.3\n");
  const fs::path d = test::fresh_dir("dispersion_cli", "paper");
  fs::copy_file(paper / "packing.h5", d / "packing.h5");
  auto r = test::run_granwave(d, "run " + (paper / "scene.toml").string() + " --out " + d.string() + " --quiet " +
                                     "--set probes.wave_every=4 --set 'run.method=\"linear\"' --set run.record_time=5e-5");
  ASSERT_EQ(r.code, 0) << r.err;
  r = test::run_granwave(d, "analyze " + (d / "run.h5").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = summary(d)["dispersion"];
  for (const auto& [branch, key] : {std::pair{"longitudinal", "c_l_m_per_s"}, {"transverse", "c_t_m_per_s"}}) {
    const double c = j[branch]["long_wavelength_speed_m_per_s"].get<double>();
    const double e = j[branch]["long_wavelength_speed_error_m_per_s"].get<double>();
    const double moduli = j["moduli"][key].get<double>();
    EXPECT_GE(j[branch]["fit_points"].get<int>(), 4) << branch;
    EXPECT_LT(e, 0.05 * c) << branch;
    EXPECT_NEAR(c, moduli, 3.0 * std::hypot(e, 0.01 * moduli)) << branch << ": fit " << c << " +- " << e;
  }
}

// A row source (here uniform, a step) has no Green function: analyze analyses its wave field
// alone (no /statics, no analysis.xdmf) and says so; without a wave field it is refused (exit 2,
// naming the key to set) and writes nothing.
TEST(DispersionCli, RowSourceRunIsAnalysedForItsWavesOnly) {
  const std::string row = "--set 'run.source=\"row\"' --set run.source_row=-2 --set run.max_time=4e-5 ";
  const fs::path d = analysed("row", kWaves + row);
  const h5::File f = h5::File::open((d / "analysis.h5").string());
  EXPECT_TRUE(f.exists("/dispersion/transverse/omega"));
  EXPECT_FALSE(f.exists("/statics"));
  EXPECT_FALSE(fs::exists(d / "analysis.xdmf"));
  const auto j = summary(d);
  EXPECT_FALSE(j["has_statics"].get<bool>());
  EXPECT_FALSE(j.contains("statics"));
  EXPECT_EQ(j["dispersion"]["source"], "row");
  EXPECT_EQ(j["dispersion"]["depth_decay"]["geometry"], "plane");
  const std::string report = test::slurp(d / "report.md");
  EXPECT_NE(report.find("## Dispersion and attenuation"), std::string::npos);
  EXPECT_EQ(report.find("## Static response"), std::string::npos);
  // A uniform row launches a plane wave: along x its field is mostly coherent. Reference: with
  // |y − y_row| > l the band's x-average holds the plane wave, the rest is scattering; over the
  // record the coherent fraction of the band 2 l below the row exceeds 1/2 at its peak.
  const std::vector<double> y = f.read_doubles("/coherence/y"), frac = f.read_doubles("/coherence/fraction");
  const std::size_t nt = f.read_doubles("/coherence/time").size();
  const double cell = 5e-4;  // probes.cell [m], the default
  double best = 0.0;
  for (std::size_t b = 0; b < y.size(); ++b)
    if (std::abs(y[b] - (-4 * cell)) < 0.5 * cell)
      for (std::size_t t = 0; t < nt; ++t)
        if (std::isfinite(frac[b * nt + t])) best = std::max(best, frac[b * nt + t]);
  EXPECT_GT(best, 0.5);

  const fs::path bare = analysed("row_bare", row, 2);
  EXPECT_NE(test::slurp(bare / "stderr.txt").find("probes.wave_every"), std::string::npos);
  EXPECT_FALSE(fs::exists(bare / "analysis.h5"));
}

}  // namespace
}  // namespace granwave

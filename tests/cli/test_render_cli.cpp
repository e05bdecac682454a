// `granwave render` and `granwave figures` run as the real executable on a synthetic run.h5
// (tests/render/synthetic_run.h): the pictures exist with the requested size, frames are
// identical byte for byte between two runs, nothing needs a display, bad input exits 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "render/field_map.h"
#include "render/png_io.h"
#include "tests/render/render_test_util.h"
#include "tests/render/synthetic_run.h"

namespace granwave::render {
namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs the shell command `command` with its stdout and stderr in dir/stdout.txt, dir/stderr.txt.
Result shell(const std::string& command, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = command + " >" + quote(out.string()) + " 2>" + quote(err.string());
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Runs granwave with `args` (already quoted where needed) without a display; `env` is put in front.
Result granwave(const std::string& args, const fs::path& dir, const std::string& env = "") {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  return shell(env + (env.empty() ? "" : " ") + quote(GRANWAVE_BINARY) + " " + args, dir);
}

// Runs a Python script with Debian's python3 and the Agg backend.
Result granwave_python(const std::string& script, const fs::path& dir) {
  return shell("MPLBACKEND=Agg TMPDIR=" + quote(dir.string()) + " /usr/bin/python3 " + quote(script), dir);
}

// A temporary folder holding the synthetic run.h5; removed after a test that passed.
struct Fixture {
  test::TempFolder tmp;
  fs::path dir = tmp.path, run = dir / "run.h5";
  Fixture() { test::write_synthetic_run(run.string()); }
};

const char* pictures[] = {"force_chains.png", "force_changes.png", "static_sigma_xx.png", "static_sigma_yy.png",
                          "static_sigma_xy.png"};

TEST(RenderCli, WritesEveryPictureAtTheRequestedSizeWithoutADisplay) {
  Fixture fx;
  const fs::path out = fx.dir / "a";
  const Result r = granwave(
      "render " + quote(fx.run.string()) + " --frames --size 320x240 --quiet --out " + quote(out.string()), fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (const char* name : pictures) {
    const fs::path p = out / "pictures" / name;
    ASSERT_TRUE(fs::exists(p)) << p;
    const Image image = read_png(p.string());
    EXPECT_EQ(image.width, 320) << name;
    EXPECT_EQ(image.height, 240) << name;
    EXPECT_NE(r.out.find(p.string()), std::string::npos) << "not listed: " << p << "\n" << r.out;
  }
  for (int k = 0; k < 3; ++k) {
    const fs::path p = out / "frames" / ("frame_0000" + std::to_string(k) + ".png");
    ASSERT_TRUE(fs::exists(p)) << p;
    const Image image = read_png(p.string());
    EXPECT_EQ(image.width, 320);
    EXPECT_EQ(image.height, 240);
  }
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_00003.png"));
  EXPECT_NE(r.out.find("frames/s"), std::string::npos) << r.out;
  // The three frames share one colour scale, so the film's frames differ (the field grows).
  EXPECT_NE(read_png((out / "frames" / "frame_00000.png").string()),
            read_png((out / "frames" / "frame_00002.png").string()));
}

TEST(RenderCli, FramesAreIdenticalBetweenTwoRuns) {
  Fixture fx;
  for (const char* sub : {"one", "two"}) {
    const Result r = granwave("render " + quote(fx.run.string()) +
                                  " --frames --field sigma_xx --size 160x128 --quiet"
                                  " --out " +
                                  quote((fx.dir / sub).string()),
                              fx.dir);
    ASSERT_EQ(r.status, 0) << r.out << r.err;
  }
  for (int k = 0; k < 3; ++k) {
    const std::string name = "frames/frame_0000" + std::to_string(k) + ".png";
    const auto a = test::read_bytes(fx.dir / "one" / name), b = test::read_bytes(fx.dir / "two" / name);
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name << " differs between two runs";
  }
  // --field picks the one static component.
  EXPECT_TRUE(fs::exists(fx.dir / "one" / "pictures" / "static_sigma_xx.png"));
  EXPECT_FALSE(fs::exists(fx.dir / "one" / "pictures" / "static_sigma_yy.png"));
  EXPECT_EQ(test::read_bytes(fx.dir / "one" / "pictures" / "force_changes.png"),
            test::read_bytes(fx.dir / "two" / "pictures" / "force_changes.png"));
}

TEST(RenderCli, DefaultsToTheStoredSceneSizeAndTheInputFolder) {
  Fixture fx;
  const Result r = granwave("render " + quote(fx.run.string()) + " --quiet", fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const Image image = read_png((fx.dir / "pictures" / "force_chains.png").string());
  EXPECT_EQ(image.width, 200);  // the synthetic scene's render.width x render.height
  EXPECT_EQ(image.height, 160);
  EXPECT_FALSE(fs::exists(fx.dir / "frames"));  // no --frames, no film
}

TEST(RenderCli, DrawsTheForceChainsOfAPacking) {
  Fixture fx;
  const fs::path packing = fx.dir / "packing" / "packing.h5";
  fs::create_directories(packing.parent_path());
  test::write_synthetic_packing(packing.string());
  const Result r = granwave("render " + quote(packing.string()) + " --size 128x128 --quiet", fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(packing.parent_path() / "pictures" / "force_chains.png"));
  EXPECT_FALSE(fs::exists(packing.parent_path() / "pictures" / "force_changes.png"));
}

TEST(RenderCli, MovieWithoutFfmpegSaysSoAndSucceeds) {
  Fixture fx;
  const Result r = granwave(
      "render " + quote(fx.run.string()) + " --movie --size 128x128 --quiet --out " + quote((fx.dir / "m").string()),
      fx.dir, "PATH=/nonexistent");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ffmpeg is not installed"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(fx.dir / "m" / "frames" / "frame_00002.png"));
}

// The synthetic lattice's top and bottom rows are walls: the analysis leaves those rows out, and the
// static picture masks them (render/field_map.h mask_colour) instead of drawing them as zero.
TEST(RenderCli, StaticFieldMasksTheWallRows) {
  Fixture fx;
  const fs::path out = fx.dir / "a";
  const Result r = granwave("render " + quote(fx.run.string()) + " --field sigma_yy --size 320x240 --quiet --out " +
                                quote(out.string()),
                            fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const Image image = read_png((out / "pictures" / "static_sigma_yy.png").string());
  long masked = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) masked += image.at(x, y) == mask_colour;
  // Two of the five rows of the plot (about half of the 320 x 240 image) are walls: well over 5 %.
  EXPECT_GT(masked, image.width * image.height / 20) << "no wall rows masked";
}

TEST(RenderCli, GrainsUnderTheFieldChangeTheFrames) {
  Fixture fx;
  const Result plain = granwave(
      "render " + quote(fx.run.string()) + " --frames --size 200x160 --quiet --out " + quote((fx.dir / "a").string()),
      fx.dir);
  const Result grains = granwave("render " + quote(fx.run.string()) + " --frames --grains --size 200x160 --quiet --out " +
                                     quote((fx.dir / "b").string()),
                                 fx.dir);
  ASSERT_EQ(plain.status, 0) << plain.out << plain.err;
  ASSERT_EQ(grains.status, 0) << grains.out << grains.err;
  for (const char* name : {"frames/frame_00000.png", "pictures/static_sigma_yy.png"}) {
    const Image a = read_png((fx.dir / "a" / name).string()), b = read_png((fx.dir / "b" / name).string());
    long differ = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) differ += a.at(x, y) != b.at(x, y);
    EXPECT_GT(differ, a.width * a.height / 10) << name << ": the grains do not show";
  }
}

// ffmpeg is in setup.sh; where it is missing the test says so instead of passing silently.
TEST(RenderCli, MovieIsAValidH264VideoWithOneFramePerSnapshot) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg/ffprobe not installed (scripts/setup.sh installs them)";
  Fixture fx;
  const fs::path out = fx.dir / "m";
  // An odd height: the encoder needs even sizes, so the movie is padded by one row.
  const Result r = granwave("render " + quote(fx.run.string()) + " --movie --fps 10 --size 160x121 --quiet --out " +
                                quote(out.string()),
                            fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const fs::path movie = out / "pictures" / "movie.mp4";
  ASSERT_TRUE(fs::exists(movie)) << r.out;
  EXPECT_NE(r.out.find(movie.string()), std::string::npos) << r.out;
  // ffprobe decodes every frame (-count_frames): a truncated or corrupt file fails here.
  const fs::path probe = fx.dir / "probe.txt";
  const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                          "stream=codec_name,width,height,nb_read_frames,avg_frame_rate -of default=noprint_wrappers=1 " +
                          quote(movie.string()) + " >" + quote(probe.string());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "ffprobe rejects " << movie;
  const std::string info = slurp(probe);
  EXPECT_NE(info.find("codec_name=h264"), std::string::npos) << info;
  EXPECT_NE(info.find("width=160"), std::string::npos) << info;
  EXPECT_NE(info.find("height=122"), std::string::npos) << info;
  EXPECT_NE(info.find("nb_read_frames=" + std::to_string(test::SyntheticLattice::snapshots)), std::string::npos)
      << info;
  EXPECT_NE(info.find("avg_frame_rate=10/1"), std::string::npos) << info;
}

TEST(RenderCli, BadInputExitsTwoNamingTheProblem) {
  Fixture fx;
  const std::string run = quote(fx.run.string());
  struct Case {
    std::string args, expect;
  };
  {
    std::ofstream(fx.dir / "notes.h5") << "plain text\n";
    auto f = h5::File::create((fx.dir / "other.h5").string());
    f.write("/x", std::vector<double>{1.0}, "1", "unrelated");
    f.commit();
  }
  const fs::path packing = fx.dir / "p" / "packing.h5";
  fs::create_directories(packing.parent_path());
  test::write_synthetic_packing(packing.string());
  const Case cases[] = {
      {"render " + run + " --field sigma_zz", "sigma_zz"},
      {"render " + run + " --size 1024", "--size"},
      {"render " + run + " --size 8x8", "--size"},
      {"render " + run + " --size 1024xabc", "--size"},
      {"render " + quote((fx.dir / "missing.h5").string()), "no such file"},
      {"render " + quote((fx.dir / "notes.h5").string()), "not an HDF5 file"},
      {"render " + quote((fx.dir / "other.h5").string()), "not a granwave"},
      {"render " + quote(packing.string()) + " --frames", "packing.h5"},
      {"figures " + quote((fx.dir / "missing.h5").string()), "no such file"},
  };
  for (const Case& c : cases) {
    const Result r = granwave(c.args, fx.dir);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": stderr does not name '" << c.expect << "':\n"
                                                       << r.err;
  }
}

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib, h5py, numpy' >/dev/null 2>&1") == 0;
}

TEST(FiguresCli, DrawsTheProbeFigureOfARun) {
  // scripts/setup.sh installs python3-matplotlib and python3-h5py: their absence is a failure.
  ASSERT_TRUE(have_matplotlib()) << "/usr/bin/python3 has no matplotlib/h5py/numpy; run scripts/setup.sh";
  Fixture fx;
  const fs::path out = fx.dir / "figs";
  const Result r = granwave("figures " + quote(fx.run.string()) + " --out " + quote(out.string()), fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (const char* name : {"fig3a_probes.png", "fig4a_profiles.png"}) {
    const fs::path p = out / name;
    ASSERT_TRUE(fs::exists(p)) << p << "\n" << r.out << r.err;
    const Image image = read_png(p.string());
    EXPECT_GT(image.width, 400) << name;
  }
  EXPECT_NE(r.out.find("skipped Fig. 4b"), std::string::npos) << r.out;  // nothing to draw it from: said
  // Vector versions for a paper beside each PNG: a PDF (its magic bytes) and an SVG (its root element).
  for (const char* base : {"fig3a_probes", "fig4a_profiles"}) {
    const std::string pdf = slurp(out / (std::string(base) + ".pdf")), svg = slurp(out / (std::string(base) + ".svg"));
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u) << base << ".pdf is not a PDF";
    EXPECT_NE(svg.find("<svg"), std::string::npos) << base << ".svg is not an SVG";
  }
}

TEST(FiguresCli, FormatsChoosesTheFilesWritten) {
  ASSERT_TRUE(have_matplotlib()) << "/usr/bin/python3 has no matplotlib/h5py/numpy; run scripts/setup.sh";
  Fixture fx;
  const fs::path out = fx.dir / "figs";
  const Result r =
      granwave("figures " + quote(fx.run.string()) + " --formats svg --quiet --out " + quote(out.string()), fx.dir);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "fig3a_probes.svg"));
  EXPECT_FALSE(fs::exists(out / "fig3a_probes.png"));
  const Result bad = granwave("figures " + quote(fx.run.string()) + " --formats png,jpeg", fx.dir);
  EXPECT_EQ(bad.status, 2) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("jpeg"), std::string::npos) << bad.err;
}

// scripts/figures.py's rules (labels that do not overlap, the paper's line under the fit, W errors),
// checked on figures built with its modules' own functions by tests/scripts/figures_checks.py.
TEST(FiguresPy, LabelsPaperLineAndWidthErrors) {
  ASSERT_TRUE(have_matplotlib()) << "/usr/bin/python3 has no matplotlib/h5py/numpy; run scripts/setup.sh";
  test::TempFolder tmp;
  const Result r = granwave_python(std::string(GRANWAVE_SOURCE_DIR) + "/tests/scripts/figures_checks.py", tmp.path);
  EXPECT_EQ(r.status, 0) << r.out << r.err;
}

TEST(FiguresCli, MissingPythonIsAClearError) {
  Fixture fx;
  const Result r = granwave("figures " + quote(fx.run.string()) + " --python /nonexistent/python3", fx.dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("/nonexistent/python3"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace granwave::render

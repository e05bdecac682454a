// OSMesa and EGL (render/gl) draw the same pictures: tests/render/backend_sample.cpp, built once
// per backend, writes them, and every pixel must agree. Both backends run Mesa's llvmpipe on the
// same triangles with blending, dithering and multisampling off, so the rasterisation — and the
// bytes — are the same; a tolerance would only hide a backend that set up GL differently.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/png_io.h"
#include "synthetic_run.h"

namespace granwave::render {
namespace {

namespace fs = std::filesystem;

#if defined(GRANWAVE_RENDER_SAMPLE_OSMESA) && defined(GRANWAVE_RENDER_SAMPLE_EGL)

int run_sample(const char* program, const fs::path& out) {
  fs::create_directories(out);
  const std::string cmd = std::string("'") + program + "' '" + out.string() + "' >/dev/null";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(RenderBackends, OsmesaAndEglDrawTheSamePixels) {
  test::TempFolder tmp;
  ASSERT_EQ(run_sample(GRANWAVE_RENDER_SAMPLE_OSMESA, tmp.path / "osmesa"), 0);
  ASSERT_EQ(run_sample(GRANWAVE_RENDER_SAMPLE_EGL, tmp.path / "egl"), 0) << "EGL surfaceless (libegl-mesa0) failed";
  for (const char* name : {"field.png", "field_plain.png", "chains.png", "changes.png"}) {
    const Image a = read_png((tmp.path / "osmesa" / name).string());
    const Image b = read_png((tmp.path / "egl" / name).string());
    ASSERT_EQ(a.width, b.width) << name;
    ASSERT_EQ(a.height, b.height) << name;
    long differing = 0;
    int first_x = -1, first_y = -1;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x)
        if (a.at(x, y) != b.at(x, y) && differing++ == 0) first_x = x, first_y = y;
    EXPECT_EQ(differing, 0) << name << ": " << differing << " pixels differ, the first at (" << first_x << ", "
                            << first_y << ")";
    // The picture is not blank: the comparison means something.
    long ink = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) ink += a.at(x, y) != Rgb{255, 255, 255};
    EXPECT_GT(ink, a.width * a.height / 4) << name;
  }
}

#else

TEST(RenderBackends, OsmesaAndEglDrawTheSamePixels) {
  GTEST_SKIP() << "only one GL backend can be built here (pkg-config osmesa, egl, opengl)";
}

#endif

}  // namespace
}  // namespace granwave::render

// Inputs found by the libFuzzer harness tests/fuzz/fuzz_scene.cpp, kept in its corpus
// (tests/fuzz/corpus/fuzz_scene/crash-*): each now parses, or fails with an InputError, and a
// scene that parses survives the round trip through the resolved TOML stored in every file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "run/scene.h"
#include "core/errors.h"

namespace {

std::string corpus_file(const std::string& name) {
  const std::string path = std::string(GRANWAVE_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_scene/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace

// A subnormal value passes the range check (> 0) but std::stod, which resolved_scene_toml used to
// find the shortest exact text, throws out_of_range on it: every command died with an internal
// error. The resolved text must read back to the same double.
TEST(SceneFuzzInputs, SubnormalValueRoundTrips) {
  const auto s = granwave::parse_scene(corpus_file("crash-subnormal-pressure.toml"), "crash.toml");
  ASSERT_EQ(s.packing.pressure, 1e-310);
  const auto r = granwave::parse_scene(granwave::resolved_scene_toml(s), "resolved.toml");
  EXPECT_EQ(r.packing.pressure, s.packing.pressure);
}

// Scene parsing (run/scene.h): every bad input is an InputError naming the key and, for scene
// text, the line; --set overrides; the resolved scene reads back to the same scene.
#include "run/scene.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/errors.h"

namespace {

using granwave::InputError;
using granwave::Scene;
using granwave::parse_scene;
using granwave::resolved_scene_toml;
using granwave::scene_key_markdown;

/// The message of the InputError that parsing throws, or "" (and a test failure) if none.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scene(text, "scene.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

bool has(const std::string& message, const std::string& part) { return message.find(part) != std::string::npos; }

}  // namespace

// Reference: the defaults of run/scene.h. An empty scene is valid and is the defaults.
TEST(Scene, EmptySceneIsTheDefaults) {
  const Scene s = parse_scene("", "empty.toml");
  const Scene d;
  EXPECT_EQ(s.packing.pressure, d.packing.pressure);
  EXPECT_EQ(s.packing.n_grains, d.packing.n_grains);
  EXPECT_EQ(s.material.shear_modulus, d.material.shear_modulus);
  EXPECT_EQ(s.run.friction, d.run.friction);
  EXPECT_EQ(s.name, d.name);
}

TEST(Scene, ReadsValuesWithTheirSections) {
  const Scene s = parse_scene(
      "name = \"small\"\nseed = 42\n[material]\nshear_modulus = 3e10\n[packing]\nn_grains = 300\n"
      "pressure = 2e2\nwalls = false\n[run]\nfriction = 0.5\n",
      "scene.toml");
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.material.shear_modulus, 3e10);
  EXPECT_EQ(s.packing.n_grains, 300);
  EXPECT_EQ(s.packing.pressure, 2e2);
  EXPECT_FALSE(s.packing.walls);
  EXPECT_EQ(s.run.friction, 0.5);
  // An integer where a real is expected is that real.
  EXPECT_EQ(parse_scene("[packing]\npressure = 20\n", "s").packing.pressure, 20.0);
}

// Unknown key on line 4: the message names the dotted key and the file:line.
TEST(Scene, UnknownKeyNamesKeyAndLine) {
  const std::string m = error_of("name = \"a\"\n[packing]\npressure = 2e3\npresure = 2e3\n");
  EXPECT_TRUE(has(m, "packing.presure")) << m;
  EXPECT_TRUE(has(m, "scene.toml:4")) << m;
  const std::string top = error_of("\n\nsede = 3\n");
  EXPECT_TRUE(has(top, "'sede'")) << top;
  EXPECT_TRUE(has(top, "scene.toml:3")) << top;
  const std::string sec = error_of("[packin]\npressure = 2e3\n");
  EXPECT_TRUE(has(sec, "packin")) << sec;
  EXPECT_TRUE(has(sec, "scene.toml:1")) << sec;
}

// Wrong types name the key (and line): a string for a number, a real for an integer, a number
// for a boolean, a number for a string.
TEST(Scene, WrongTypeNamesKeyAndLine) {
  const std::string m = error_of("[packing]\n\npressure = \"high\"\n");
  EXPECT_TRUE(has(m, "packing.pressure")) << m;
  EXPECT_TRUE(has(m, "scene.toml:3")) << m;
  EXPECT_TRUE(has(m, "number")) << m;
  const std::string i = error_of("[packing]\nn_grains = 100.5\n");
  EXPECT_TRUE(has(i, "packing.n_grains")) << i;
  EXPECT_TRUE(has(i, "scene.toml:2")) << i;
  const std::string b = error_of("[packing]\nwalls = 1\n");
  EXPECT_TRUE(has(b, "packing.walls")) << b;
  const std::string s = error_of("name = 5\n");
  EXPECT_TRUE(has(s, "'name'")) << s;
}

// Out-of-range values name the key and line: negative pressure, ν beyond 1/2, zero modulus
// (strictly positive), a negative seed, and non-finite numbers.
TEST(Scene, OutOfRangeNamesKeyAndLine) {
  const std::string m = error_of("[packing]\npressure = -5\n");
  EXPECT_TRUE(has(m, "packing.pressure")) << m;
  EXPECT_TRUE(has(m, "scene.toml:2")) << m;
  EXPECT_TRUE(has(m, "range")) << m;
  EXPECT_TRUE(has(error_of("[material]\npoisson_ratio = 0.6\n"), "material.poisson_ratio"));
  EXPECT_TRUE(has(error_of("[material]\nshear_modulus = 0.0\n"), "material.shear_modulus"));
  EXPECT_TRUE(has(error_of("seed = -1\n"), "'seed'"));
  EXPECT_TRUE(has(error_of("[packing]\npressure = inf\n"), "packing.pressure"));
  EXPECT_TRUE(has(error_of("[packing]\npressure = nan\n"), "packing.pressure"));
  EXPECT_TRUE(has(error_of("[packing]\nn_grains = 1\n"), "packing.n_grains"));
}

// Cross-key rules name both keys.
TEST(Scene, InconsistentKeysAreNamed) {
  const std::string m = error_of("[packing]\nradius_small = 0.2e-3\nradius_large = 0.1e-3\n");
  EXPECT_TRUE(has(m, "packing.radius_small")) << m;
  EXPECT_TRUE(has(m, "packing.radius_large")) << m;
}

// TOML syntax errors are InputErrors with the line.
TEST(Scene, SyntaxErrorNamesTheLine) {
  const std::string m = error_of("name = \"a\"\n[packing\n");
  EXPECT_TRUE(has(m, "scene.toml:2")) << m;
}

// --set overrides the file, is validated like the file, and an unknown key fails naming it.
TEST(Scene, SetOverridesAndValidates) {
  const std::string text = "[packing]\npressure = 2e3\n";
  EXPECT_EQ(parse_scene(text, "s", {"packing.pressure=2e2"}).packing.pressure, 2e2);
  EXPECT_EQ(parse_scene(text, "s", {"packing.n_grains=64", "run.friction=0"}).packing.n_grains, 64);
  EXPECT_EQ(parse_scene(text, "s", {"name=bare_word"}).name, "bare_word");
  EXPECT_EQ(parse_scene(text, "s", {"packing.walls=false"}).packing.walls, false);
  EXPECT_EQ(parse_scene(text, "s", {"seed=9", "seed=10"}).seed, 10u);  // the last one wins
  const std::string unknown = error_of(text, {"packing.presure=2"});
  EXPECT_TRUE(has(unknown, "packing.presure")) << unknown;
  const std::string negative = error_of(text, {"packing.pressure=-5"});
  EXPECT_TRUE(has(negative, "packing.pressure")) << negative;
  const std::string type = error_of(text, {"packing.n_grains=many"});
  EXPECT_TRUE(has(type, "packing.n_grains")) << type;
  const std::string no_eq = error_of(text, {"packing.pressure"});
  EXPECT_TRUE(has(no_eq, "packing.pressure")) << no_eq;
}

// A misspelt key is answered with the nearest key of the table (within 3 edits), in the file
// and in --set; a word far from every key gets no guess.
TEST(Scene, UnknownKeySuggestsTheNearestOne) {
  const std::string file = error_of("[run]\ndampng = 0.1\n", {});
  EXPECT_TRUE(has(file, "unknown key 'run.dampng'; did you mean 'run.damping'?")) << file;
  const std::string set = error_of("", {"packing.presure=2"});
  EXPECT_TRUE(has(set, "did you mean 'packing.pressure'?")) << set;
  const std::string far = error_of("", {"packing.colour_of_the_sky=2"});
  EXPECT_FALSE(has(far, "did you mean")) << far;
}

// Reference: the scene itself. resolved_scene_toml writes every key; reading it back gives the
// same scene (doubles written as the shortest text that reads back exactly, so == holds), and
// resolving again gives the same text.
TEST(Scene, ResolvedSceneRoundTrips) {
  const Scene s = parse_scene(
      "name = \"round-trip_1.0\"\nseed = 9007199254740993\nthreads = 2\n"
      "[material]\nshear_modulus = 29.5e9\npoisson_ratio = 0.1234567890123\ndensity = 2500\n"
      "[packing]\nn_grains = 321\npressure = 0.1\nforce_tolerance = 1e-13\naspect = 1.0000000000000002\n"
      "walls = false\ntile_x = 3\n[run]\nfriction = 0.0\ntimestep = 1.234e-9\nforce_angle = -90\n"
      "[probes]\npositions = \"1,-2;\\\"1,-4\\\" \\\\ \"\nevery = 7\n",
      "scene.toml");
  const std::string text = resolved_scene_toml(s);
  const Scene r = parse_scene(text, "resolved.toml");
  EXPECT_EQ(r.name, s.name);
  EXPECT_EQ(r.seed, s.seed);
  EXPECT_EQ(r.threads, s.threads);
  EXPECT_EQ(r.material.shear_modulus, s.material.shear_modulus);
  EXPECT_EQ(r.material.poisson_ratio, s.material.poisson_ratio);
  EXPECT_EQ(r.material.density, s.material.density);
  EXPECT_EQ(r.packing.n_grains, s.packing.n_grains);
  EXPECT_EQ(r.packing.pressure, s.packing.pressure);
  EXPECT_EQ(r.packing.force_tolerance, s.packing.force_tolerance);
  EXPECT_EQ(r.packing.aspect, s.packing.aspect);
  EXPECT_EQ(r.packing.walls, s.packing.walls);
  EXPECT_EQ(r.packing.tile_x, s.packing.tile_x);
  EXPECT_EQ(r.run.friction, s.run.friction);
  EXPECT_EQ(r.run.timestep, s.run.timestep);
  EXPECT_EQ(r.run.force_angle, s.run.force_angle);
  EXPECT_EQ(r.probes.positions, s.probes.positions);
  EXPECT_EQ(r.probes.every, s.probes.every);
  EXPECT_EQ(resolved_scene_toml(r), text);  // every other key too
  // The defaults round-trip as well.
  const Scene d;
  EXPECT_EQ(resolved_scene_toml(parse_scene(resolved_scene_toml(d), "d")), resolved_scene_toml(d));
}

// The one language of units: in the key table every number has an SI unit, "1" when it is
// dimensionless (never "-"), and names, choices and flags have none ("–"; the probe cells are a
// list in l); the resolved scene
// writes the same units beside the values.
TEST(Scene, EveryKeysUnitIsSiOrOneOrNone) {
  const std::string table = scene_key_markdown();
  std::size_t rows = 0;
  for (std::size_t at = table.find("\n| `"); at != std::string::npos; at = table.find("\n| `", at + 1)) {
    const std::size_t end = table.find('\n', at + 1);
    const std::string row = table.substr(at + 1, end - at - 1);
    // | `key` | `default` | unit | range | meaning |
    std::vector<std::string> cells;
    for (std::size_t p = 1, q; (q = row.find(" | ", p)) != std::string::npos && cells.size() < 3; p = q + 3)
      cells.push_back(row.substr(p, q - p));
    ASSERT_EQ(cells.size(), 3u) << row;
    const std::string& value = cells[1];
    const std::string& unit = cells[2];
    const bool text = value.find('"') != std::string::npos || value == "`true`" || value == "`false`";
    EXPECT_NE(unit, "-") << row;
    EXPECT_NE(unit, "") << row;
    if (!text) EXPECT_NE(unit, "–") << "a number without a unit: " << row;
    if (text && unit != "l") EXPECT_EQ(unit, "–") << "a name or flag with a unit: " << row;  // l: probe cells
    ++rows;
  }
  EXPECT_GT(rows, 40u);
  const std::string toml = resolved_scene_toml(Scene{});
  EXPECT_EQ(toml.find("[-]"), std::string::npos);
  EXPECT_NE(toml.find("poisson_ratio = 0.2  # [1]"), std::string::npos) << toml.substr(0, 400);
}

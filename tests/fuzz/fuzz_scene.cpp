// libFuzzer harness: scene text (run/scene.cpp parse_scene, the path load_scene takes after
// reading the file). A scene that parses must also survive the round trip through the
// resolved TOML that every output file stores and `analyze` reads back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "run/scene.h"
#include "core/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  granwave::Scene scene;
  try {
    scene = granwave::parse_scene(text, "fuzz.toml");
  } catch (const granwave::InputError&) {
    return 0;
  }
  granwave::parse_scene(granwave::resolved_scene_toml(scene), "resolved");  // must not throw
  return 0;
}

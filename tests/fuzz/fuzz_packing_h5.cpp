// libFuzzer harness: the readers of packing.h5 — io/packing_io.cpp read_packing_h5 (what
// `run --packing` loads) and render/run_reader.cpp read_packing_picture / detect_file_kind
// (what `render` loads).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "io/packing_io.h"
#include "render/run_reader.h"
#include "core/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = granwave::fuzz::write_input(data, size, ".h5");
  try {
    granwave::render::detect_file_kind(path);
  } catch (const granwave::InputError&) {
  }
  try {
    granwave::read_packing_h5(path);
  } catch (const granwave::InputError&) {
  }
  try {
    granwave::render::read_packing_picture(path);
  } catch (const granwave::InputError&) {
  }
  return 0;
}

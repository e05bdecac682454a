// libFuzzer harness: the CSV packing reader (io/packing_io.cpp read_packing_csv).
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "io/packing_io.h"
#include "core/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = granwave::fuzz::write_input(data, size, ".csv");
  try {
    granwave::read_packing_csv(path, 2500.0);
  } catch (const granwave::InputError&) {
  }
  return 0;
}

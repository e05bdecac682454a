// libFuzzer harness: the readers of run.h5 — analysis/run_data.cpp read_run (`analyze`, `green`),
// render/run_reader.cpp RunReader (`render`: grid, reference packing, static field, force
// changes, every snapshot) and what else io/run_file.h's RunFile reads (grain snapshots).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_input.h"
#include "analysis/run_data.h"
#include "render/run_reader.h"
#include "core/errors.h"

namespace {
void read_for_render(const std::string& path) {
  using namespace granwave::render;
  const RunReader run(path);
  run.scene_name();
  run.scene_text();
  run.status();
  run.force_grain();
  run.reference();
  if (run.has_static_field())
    for (auto c : {StressComponent::xx, StressComponent::yy, StressComponent::xy}) run.static_field(c);
  if (run.has_force_changes()) run.force_changes();
  std::vector<double> row;
  for (std::size_t k = 0; k < run.snapshot_count(); ++k)
    for (auto c : {StressComponent::xx, StressComponent::yy, StressComponent::xy}) run.read_snapshot_values(k, c, row);
  const granwave::io::RunFile file(path);
  for (std::size_t k = 0; k < file.grain_snapshot_times().size(); ++k) file.grain_snapshot(k);
  if (file.has_reference_stress()) file.reference_stress();
  if (file.has_probes()) file.probes();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = granwave::fuzz::write_input(data, size, ".h5");
  try {
    granwave::analysis::read_run(path);
  } catch (const granwave::InputError&) {
  }
  try {
    read_for_render(path);
  } catch (const granwave::InputError&) {
  }
  return 0;
}

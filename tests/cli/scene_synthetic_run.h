#pragma once
// A synthetic run.h5 (tests/analysis/synthetic_run.h) made as `granwave run` would make it for a
// scene: for the CLI tests of analyze and green, which run no simulation.
#include <cstdint>
#include <filesystem>

#include "run/scene.h"
#include "tests/analysis/synthetic_run.h"

namespace granwave::test {

/// Writes `path` with `scene`'s resolved text, seed and event rules, so the offline events can
/// match the stored ones; noise of `noise` [1] on σ·l/f from `noise_seed`.
inline void synthetic_run(const std::filesystem::path& path, const Scene& scene, double noise,
                          std::uint64_t noise_seed) {
  SyntheticRun spec;
  spec.scene_text = resolved_scene_toml(scene);
  spec.seed = static_cast<long>(scene.seed);
  spec.noise = noise;
  spec.noise_seed = noise_seed;
  spec.samples = 2000;
  spec.rules = probes::event_rules(scene.events, spec.force, spec.cell);
  write_synthetic_run(path.string(), spec);
}

}  // namespace granwave::test

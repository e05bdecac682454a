#pragma once
/// The packings the benchmarks run on: GRANWAVE_BENCH_PACKING=a.csv,b.h5 (CSV read with
/// ρ = 2500 kg/m³), else packings prepared in-process with prepare_packing at p = 2e3 N/m for each
/// N in GRANWAVE_BENCH_N (default "2000"; "2000,10000" adds the paper's size, ~1.5 min more).
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "io/packing_io.h"
#include "sim/prepare.h"

namespace granwave::bench {

struct Fixture {
  std::string label;
  Packing packing;
};

inline std::vector<Fixture>& fixtures() {
  static std::vector<Fixture> f;
  return f;
}

inline std::vector<std::string> split(const char* s, const char* def) {
  std::vector<std::string> out;
  std::stringstream ss(s && *s ? s : def);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

inline void load_fixtures() {
  const Material mat;
  if (const char* files = std::getenv("GRANWAVE_BENCH_PACKING"); files && *files) {
    for (const auto& path : split(files, "")) {
      Packing pk = read_packing(path, mat.density);
      fixtures().push_back({"N" + std::to_string(pk.grains.size()), std::move(pk)});
    }
    return;
  }
  for (const auto& n : split(std::getenv("GRANWAVE_BENCH_N"), "2000")) {
    PackingSpec spec;
    spec.n_grains = std::stoi(n);
    std::fprintf(stderr, "preparing N = %d at p = %g N/m ...\n", spec.n_grains, spec.pressure);
    Packing pk = prepare_packing(spec, mat);
    std::fprintf(stderr, "  done in %.1f s: phi %.4f, Z %.3f\n", pk.stats.wall_seconds, pk.stats.phi, pk.stats.z);
    fixtures().push_back({"N" + n, std::move(pk)});
  }
}

}  // namespace granwave::bench

// The plan of `granwave paper` and its cost model.
#include "studies/paper_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/paper_values.h"
#include "run/scene.h"
#include "core/errors.h"

namespace granwave::studies::paper {

namespace fs = std::filesystem;

Scale scale_of(const std::string& name) {
  // full: the paper's N = 10⁴ cell (L = 40 l) and its realisations (scenes/paper/paper_values.json),
  // L = 80 l for Fig. 5 (N = 4·10⁴ by tiling: the paper's N = 20 000 there would be L ≈ 57 l; we
  // keep L).
  if (name == "full") {
    auto paper = [](const char* key) { return static_cast<int>(std::lround(analysis::paper_value(key).measured.value)); };
    return {name, paper("grains_main"), "1,-2;1,-4;1,-6;1,-8", paper("realizations_main"), 5,
            paper("realizations_rough"), paper("realizations_smooth"), 20};
  }
  if (name == "quick") return {name, 2500, "1,-2;1,-3;1,-4;1,-6", 6, 2, 4, 6, 4};
  if (name == "test") return {name, 600, "1,-1;1,-2;1,-3", 2, 1, 2, 2, 2};
  throw InputError("--scale " + name + ": use quick or full");
}

namespace {

std::string case_id(int p, int tile, double friction, const std::string& method) {
  return kPressureNames[p] + "_L" + std::to_string(tile) + "cell_mu" + (friction > 0 ? "0.3" : "0") + "_" + method;
}

}  // namespace

Plan make_plan(const Scale& s, const std::string& dir, const std::string& scenes, int cap) {
  Plan plan{s, dir, scenes, 1, {}, std::vector<int>(kPressures.size(), 0)};
  plan.seed = load_scene(plan.scene_path(kMain)).seed;
  auto add = [&](int p, int tile, double friction, const std::string& method, int n) {
    if (cap > 0) n = std::min(n, cap);
    plan.cases.push_back({case_id(p, tile, friction, method), p, tile, friction, method, n});
    plan.cells[p] = std::max(plan.cells[p], n);
  };
  for (int p = 0; p < static_cast<int>(kPressures.size()); ++p) {
    add(p, 1, 0.3, "hybrid", p == kMain ? s.transient : s.speed);  // Fig. 3, 4 (and c(p))
    add(p, 2, 0.3, "static", s.rough);                              // Fig. 5a
    add(p, 2, 0.0, "static", s.smooth);                             // Fig. 5b
  }
  add(kMain, 3, 0.3, "static", s.size);  // finite size: L = 3 cells (1 and 2 are above)
  return plan;
}

std::vector<std::string> case_sets(const Plan& plan, const Case& c) {
  char mu[32];
  std::snprintf(mu, sizeof mu, "%g", c.friction);
  return {"packing.n_grains=" + std::to_string(plan.scale.n_cell),
          "packing.tile_x=" + std::to_string(c.tile),
          "packing.tile_y=" + std::to_string(c.tile),
          "packing.walls=true",
          std::string("run.friction=") + mu,
          "run.method=\"" + c.method + "\"",
          "probes.positions=\"" + plan.scale.probes + "\"",
          "probes.snapshot_every=0"};
}

std::vector<std::string> cell_sets(const Plan& plan, int k) {
  return {"packing.n_grains=" + std::to_string(plan.scale.n_cell), "packing.tile_x=1", "packing.tile_y=1",
          "packing.walls=false", "seed=" + std::to_string(plan.seed + static_cast<std::uint64_t>(k))};
}

// ---------------------------------------------------------------------------------------------
// The cost, before starting: CPU seconds of one thread from measurements on this machine
// (bench/results/2026-12-22.md; N = 2 500 measured for this command), to say honestly what a
// scale costs. Preparation: 18 s at 2·10¹ N/m and 9.3 s at 2·10³ for N = 10⁴ (22 Dec, seeds
// 1-2 and 1-4, one thread, quiet machine), log-linear in between and flat above, growing as
// N^1.7 (2 500 → 10⁴ at 2·10³ N/m: 1.6 s → 17 s before the FIRE kernel was made cheaper). A hybrid
// realisation (transient to B', one solve, analysis): 0.4 s at N = 2 500, as N^1.5 (steps ∝ L,
// work per step ∝ N). A static one: 0.15 s at N = 2 500, as N^1.2.

namespace {

double prepare_cost(double p, int n) {
  const double lp = std::clamp(std::log10(p / 2e1) / 2.0, 0.0, 1.0);  // 0 at 2e1, 1 from 2e3
  const double at_1e4 = std::exp(std::log(18.0) + lp * (std::log(9.3) - std::log(18.0)));
  return at_1e4 * std::pow(n / 1e4, 1.7);
}

double realisation_cost(const std::string& method, double n) {
  return method == "hybrid" ? 0.4 * std::pow(n / 2500.0, 1.5) : 0.15 * std::pow(n / 2500.0, 1.2);
}

}  // namespace

Cost estimate(const Plan& plan) {
  Cost cost;
  for (std::size_t p = 0; p < kPressures.size(); ++p)
    for (int k = 0; k < plan.cells[p]; ++k)
      if (!fs::exists(plan.cell_path(static_cast<int>(p), k))) {
        cost.cells += prepare_cost(kPressures[p], plan.scale.n_cell);
        ++cost.cells_left;
      }
  for (const Case& c : plan.cases)
    for (int k = 0; k < c.realizations; ++k)
      if (!fs::exists(plan.case_dir(c) + "/realization_" + std::to_string(k) + "/run.h5")) {
        cost.cases += realisation_cost(c.method, static_cast<double>(plan.scale.n_cell) * c.tile * c.tile);
        ++cost.realisations_left;
      }
  return cost;
}

}  // namespace granwave::studies::paper

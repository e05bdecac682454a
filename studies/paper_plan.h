#pragma once
/// `granwave paper`'s plan: the scales, the cases (ensembles) and cells (periodic packings) they
/// need, the scene overrides of each, and the CPU cost of what is left to make.
#include <cstdint>
#include <string>
#include <vector>

namespace granwave::studies::paper {

/// The paper's pressures [N/m] and their scene files (scenes/paper/p2e1.toml ...).
inline const std::vector<double> kPressures{2e1, 2e2, 2e3, 2e4, 2e5};
inline const std::vector<std::string> kPressureNames{"p2e1", "p2e2", "p2e3", "p2e4", "p2e5"};
constexpr int kMain = 2;  // index of 2·10³ N/m, the paper's main case (Figs. 3, 4)

/// How big and how many: the paper's sizes at `full`.
struct Scale {
  std::string name;
  int n_cell = 0;             // grains of a periodic cell (L ≈ 40 l at 10⁴)
  std::string probes;         // probe cells [l] of the transients
  int transient = 0;          // realisations of Fig. 3/4 at 2·10³ N/m (hybrid, the cell)
  int speed = 0;              // realisations of the transients at the other pressures (wave speed)
  int rough = 0;              // Fig. 5a: frictional, rough walls, L = 2 cells (static)
  int smooth = 0;             // Fig. 5b: frictionless (static)
  int size = 0;               // finite size: L = 3 cells (static); 1 and 2 cells are the cases above
};

/// The scale of a name (test, quick, full); InputError otherwise.
Scale scale_of(const std::string& name);

/// One ensemble of the plan: a pressure, a tiling of the cell, the friction of the run, a method.
struct Case {
  std::string id;  // folder name under <out>/cases/
  int pressure = 0;
  int tile = 1;
  double friction = 0.3;
  std::string method = "static";
  int realizations = 1;
};

struct Plan {
  Scale scale;
  std::string dir, scenes;
  std::uint64_t seed = 1;  // the scenes' seed: realisation k uses seed + k
  std::vector<Case> cases;
  std::vector<int> cells;  // cells per pressure
  std::string scene_path(int p) const { return scenes + "/" + kPressureNames[p] + ".toml"; }
  std::string cell_path(int p, int k) const {
    return dir + "/cells/" + kPressureNames[p] + "/seed_" + std::to_string(seed + k) + "/packing.h5";
  }
  std::string case_dir(const Case& c) const { return dir + "/cases/" + c.id; }
  const Case* find(int p, int tile, double friction, const std::string& method) const {
    for (const Case& c : cases)
      if (c.pressure == p && c.tile == tile && c.friction == friction && c.method == method) return &c;
    return nullptr;
  }
};

/// Every case of a scale into `dir`, the scenes from `scenes`; `cap` > 0 caps every case's
/// realisations (and so the cells per pressure).
Plan make_plan(const Scale& s, const std::string& dir, const std::string& scenes, int cap);

/// The scene overrides of a case (the scene file gives the pressure and the rest).
std::vector<std::string> case_sets(const Plan& plan, const Case& c);
/// The scene overrides of cell k: the periodic cell of seed + k.
std::vector<std::string> cell_sets(const Plan& plan, int k);

/// What is left to make, in CPU seconds of one thread.
struct Cost {
  double cells = 0, cases = 0;  // [s] CPU of what is left
  int cells_left = 0, realisations_left = 0;
};
Cost estimate(const Plan& plan);

}  // namespace granwave::studies::paper

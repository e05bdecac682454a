#pragma once
// What the stage tests of tests/run share: a scene prepared and run in a fresh scratch folder, and
// the largest magnitude of a series.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "run/scene.h"
#include "run/stages.h"
#include "../scratch_dir.h"

namespace granwave::test {

/// Prepares and runs `scene` (quietly) in the fresh folder `name` of the scratch area `area`;
/// returns the folder.
inline std::string prepare_and_run(const Scene& scene, const std::string& area, const std::string& name) {
  const std::string dir = fresh_dir(area, name).string();
  stage_prepare(scene, dir, true);
  stage_run(scene, dir + "/packing.h5", dir, true);
  return dir;
}

/// max |v_i| (0 for an empty series).
inline double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace granwave::test

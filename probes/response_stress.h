#pragma once
/// Coarse-grained response stress σ = σ^per − σ^ref of a response engine (DESIGN §4).
///
/// σ^per is coarse-grained on the displaced branch segments and σ^ref on the reference ones. The
/// change of every contact's dyad Δ(f⊗b) is known to full precision (sim/response.h); what remains
/// is the "convective" part, the reference dyads seen through displaced segments minus through
/// their own, which is computed by difference (it is O(σ_ref·u/l), and exactly zero for u = 0).
/// With it, the integral of σ_yy over a row of cells is exactly the force transmitted across it.
/// For a linear response (ResponseEngine::linear) every part is first order in u.
#include <memory>
#include <vector>

#include "probes/coarse_grain.h"
#include "sim/response.h"

namespace granwave::probes {

/// Δ(f⊗b) of every force-carrying pair, on the displaced segments (on the reference ones for a
/// linear response, whose changes are first order).
std::vector<ContactDyad> change_dyads(const ResponseEngine& e);
/// f_ref⊗b_ref of every reference contact, on the displaced (or the reference) segments.
std::vector<ContactDyad> reference_dyads(const ResponseEngine& e, bool displaced);

/// Precomputes the reference field on a grid and at probes, then evaluates responses.
class ResponseStress {
 public:
  ResponseStress(const CellGrid& grid, const std::vector<Probe>& probes, const ResponseEngine& e);
  /// The whole response field now [N/m].
  StressField field(const ResponseEngine& e) const;
  /// The probes' response now [N/m].
  std::vector<Stress> probes(const ResponseEngine& e) const;
  const CellGrid& grid() const { return grid_; }

 private:
  /// The reference dyads on the segments displaced by factor·u: the dyads are fixed, only the
  /// segments move.
  std::vector<ContactDyad> displaced(const ResponseEngine& e, double factor) const;

  CellGrid grid_;
  std::vector<ContactDyad> ref_;           // reference dyads on the reference segments
  std::vector<std::pair<int, int>> ends_;  // their grains (a, b)
  std::unique_ptr<ProbeSampler> sampler_;
  StressField ref_field_;
  std::vector<Stress> ref_probes_;
};

}  // namespace granwave::probes

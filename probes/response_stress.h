#pragma once
/// Coarse-grained response stress σ = σ^per − σ^ref of a response engine (DESIGN §4).
///
/// σ^per is coarse-grained on the displaced branch segments and σ^ref on the reference ones. The
/// change of every contact's dyad Δ(f⊗b) is known to full precision (sim/response.h); what remains
/// is the "convective" part, the reference dyads seen through displaced segments minus through
/// their own, which is computed by difference (it is O(σ_ref·u/l), and exactly zero for u = 0).
/// With it, the integral of σ_yy over a row of cells is exactly the force transmitted across it.
/// For a linear response (ResponseEngine::linear) every part is first order in u.
#include <cstdint>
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
  /// The probes' response now [N/m], the same numbers as field() at the probe cells (to the
  /// round-off of another summation order), in a buffer the next call overwrites. It walks only
  /// the contacts that can reach a probe cell and allocates nothing once warm: cheap enough to
  /// call every few steps.
  const std::vector<Stress>& probes(const ResponseEngine& e);
  /// Contacts the last probes() call looked at (the changed pairs of grains near a probe and the
  /// reference contacts near one), for the benchmarks.
  std::size_t walked() const { return near_changes_.size() + near_ref_.size(); }
  const CellGrid& grid() const { return grid_; }
  /// The reference stress σ^ref on the grid [N/m], compression positive.
  const StressField& reference_field() const { return ref_field_; }
  /// The reference contacts it is made of (the engine's reference network's, in its order): their
  /// grains (a, b) and normal forces f_ref [N].
  const std::vector<std::pair<int, int>>& reference_ends() const { return ends_; }
  const std::vector<double>& reference_forces() const { return ref_fn_; }

 private:
  /// The reference dyads on the segments displaced by factor·u: the dyads are fixed, only the
  /// segments move.
  std::vector<ContactDyad> displaced(const ResponseEngine& e, double factor) const;
  /// Finds the contacts whose segment can reach a probe cell while no grain moves more than
  /// margin_ from where it is now.
  void find_near(const ResponseEngine& e);

  CellGrid grid_;
  std::vector<ContactDyad> ref_;           // reference dyads on the reference segments
  std::vector<std::pair<int, int>> ends_;  // their grains (a, b)
  std::vector<double> ref_fn_;             // their normal forces [N]
  std::unique_ptr<ProbeSampler> sampler_;
  StressField ref_field_;
  std::vector<Stress> ref_probes_;
  // The probes' neighbourhood (find_near), valid while every grain stays within margin_ of
  // (near_ux_, near_uy_): reference contacts by index into ref_, and the grains a whose pairs
  // (a, b) of the engine's list can reach a probe cell, as a list.
  double margin_ = 0.0;                          // [m]
  std::vector<double> near_ux_, near_uy_;        // u when found [m]
  std::vector<std::size_t> near_ref_;
  std::vector<int> near_grain_;                  // increasing
  // Scratch of probes(), kept so a sample allocates nothing.
  std::vector<DyadChange> changes_;
  std::vector<ContactDyad> near_changes_, moved_;
  std::vector<Stress> sums_, change_, out_;
};

}  // namespace granwave::probes

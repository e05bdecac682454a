#pragma once
/// The one pair loop, after HOOMD-blue's PotentialPair<evaluator>: the loop owns the
/// iteration over a pair list, its share-out among the threads, the per-thread tallies and their
/// reduction; an evaluator owns the physics of one contact; a sink writes the contact's result
/// into the caller's per-pair storage (arrays, or the stiffness matrix's triplets).
///
/// Evaluator contract (see sim/contacts.h for the ones granwave has):
///   using Result = ...;                      // what one contact yields
///   using Tally = ...;                       // per-thread counters: default-constructible, with
///                                            // void merge(const Tally&) that is order-free
///                                            // (integer sums, maxima), so the total does not
///                                            // depend on the thread count
///   Result operator()(int p, Tally& t) const; // contact p; reads the state, writes only t
/// Sink contract: void operator()(int p, const Result& r), writing pair p's slots only.
///
/// The scene's physics (friction, rotation, dashpot) is a template parameter of the evaluator,
/// chosen once outside the loop: no branch on a scene flag per contact (STYLE practice 4).

#include <algorithm>

namespace granwave {

/// A tally for evaluators that count nothing.
struct NoTally {
  void merge(const NoTally&) {}
};

/// What the linear law would miss over the response's contact evaluations (ResponseContact's
/// tally, ResponseEngine::nonlinear_count): counts above a floor and the largest excess.
struct NonlinearTally {
  long opened = 0, slid = 0, closed = 0;
  double max_excess = 0.0;  ///< [N]
  void merge(const NonlinearTally& o) {
    opened += o.opened;
    slid += o.slid;
    closed += o.closed;
    max_excess = std::max(max_excess, o.max_excess);
  }
  long total() const { return opened + slid + closed; }
};

/// Adds this thread's tally to the team's shared `total`, one thread at a time (the merge is
/// order-free, so the total is the same for any thread count or order). No barrier.
template <class Tally>
void merge_tally(Tally& total, const Tally& local) {
#pragma omp critical(granwave_pair_tally)
  total.merge(local);
}

/// This thread's share of pair_loop, counted into its own `local` tally, without any barrier:
/// for a caller that synchronises (and merges the tallies) itself, e.g. once over many steps.
template <class Eval, class Sink>
void pair_share(int np, const Eval& eval, Sink&& sink, typename Eval::Tally& local) {
#pragma omp for schedule(static) nowait
  for (int p = 0; p < np; ++p) sink(p, eval(p, local));
}

/// Runs `eval` over pairs [0, np) and hands each result to `sink`. Called by every thread of an
/// enclosing `omp parallel` region it is a worksharing loop (static schedule: the same pairs per
/// thread every step), ending in a barrier, after which `total` holds every thread's tally; called
/// outside a parallel region it runs serially. `total` must be shared by the threads.
template <class Eval, class Sink>
void pair_loop(int np, const Eval& eval, Sink&& sink, typename Eval::Tally& total) {
  typename Eval::Tally local{};
  pair_share(np, eval, sink, local);
  merge_tally(total, local);
#pragma omp barrier
}

/// The force (on b of each pair: a receives its opposite) and torques summed over grain a's pairs
/// [N], [N·m], in a fixed order: its pairs as j through the adjacency (adj_first, adj_pair), then
/// its own pairs as i, contiguous in the list (first; NeighborList's order). The same sum, term by
/// term, as over the adjacency with signs, and the same for any thread count.
template <bool Rotation>
inline void grain_sum(const int* adj_first, const int* adj_pair, const int* first, int a, const double* pfx,
                      const double* pfy, const double* tq_i, const double* tq_j, double& fx, double& fy,
                      double& tq) {
  fx = fy = tq = 0.0;
  const int own_first = first[a], own_end = first[a + 1];
  for (int k = adj_first[a], k_end = adj_first[a + 1] - (own_end - own_first); k < k_end; ++k) {
    const int p = adj_pair[k];
    fx += pfx[p];
    fy += pfy[p];
    if constexpr (Rotation) tq += tq_j[p];
  }
  for (int p = own_first; p < own_end; ++p) {
    fx -= pfx[p];
    fy -= pfy[p];
    if constexpr (Rotation) tq += tq_i[p];
  }
}

/// One contact's force and torques: the force on b (a receives its opposite) [N], its normal and
/// tangential components [N] (the tangential one along t = ẑ × n, on b), the torques on a and b
/// [N·m].
struct ContactForce {
  double fx = 0.0, fy = 0.0;
  double fn = 0.0, ft = 0.0;
  double tqa = 0.0, tqb = 0.0;
};

}  // namespace granwave

#pragma once
/// The one pair loop (issue 9), after HOOMD-blue's PotentialPair<evaluator>: the loop owns the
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

namespace granwave {

/// A tally for evaluators that count nothing.
struct NoTally {
  void merge(const NoTally&) {}
};

/// Runs `eval` over pairs [0, np) and hands each result to `sink`. Called by every thread of an
/// enclosing `omp parallel` region it is a worksharing loop (static schedule: the same pairs per
/// thread every step), ending in a barrier, after which `total` holds every thread's tally; called
/// outside a parallel region it runs serially. `total` must be shared by the threads.
template <class Eval, class Sink>
void pair_loop(int np, const Eval& eval, Sink&& sink, typename Eval::Tally& total) {
  typename Eval::Tally local{};
#pragma omp for schedule(static) nowait
  for (int p = 0; p < np; ++p) sink(p, eval(p, local));
#pragma omp critical(granwave_pair_tally)
  total.merge(local);
#pragma omp barrier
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

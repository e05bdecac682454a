#pragma once
/// The contacts of a packing as a value (STYLE practices 3 and 5; CabanaPD's neighbour data, LAMMPS
/// GRANULAR's geometry computed once): the candidate pairs within the skin, each pair's geometry
/// and its forces, as a structure of arrays aligned with the pair list. Built by a pure function
/// of the grains, the box, the law and the skin (contact_network), with no timestep; the Engine
/// keeps its own current, the response engine holds the reference one. Everything that wants the
/// contacts of a packing (stiffness, static solve, timestep bound, statistics, writers, probes)
/// takes one of these.
#include <vector>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/contacts.h"
#include "sim/grains.h"
#include "sim/neighbor_list.h"
#include "sim/pair_loop.h"
#include "sim/spring_state.h"

namespace granwave {

/// Pairs, geometry and forces, one slot per pair of `pairs` (open pairs included: w ≤ 0 and every
/// force 0). A contact is a pair with fn > 0.
struct ContactNetwork {
  NeighborList pairs;          ///< candidate pairs (i < j, CSR by i) and their tangential history
  std::vector<double> nx, ny;  ///< unit normal i → j [1]
  std::vector<double> r;       ///< centre distance [m]
  std::vector<double> w;       ///< half overlap ½(R_i + R_j − r) [m], ≤ 0 if not touching
  std::vector<double> reff;    ///< R = 2 R_i R_j / (R_i + R_j) [m] (effective_radius)
  std::vector<double> fn;      ///< normal force [N], 0 if not touching
  std::vector<double> ft;      ///< tangential force on j along t = ẑ × n [N]
  std::vector<double> fx, fy;  ///< force on j [N] (i receives its opposite)
  std::vector<double> tqi, tqj;  ///< torques on i and j [N·m] (0 without friction)

  std::size_t size() const { return pairs.size(); }
  bool touching(std::size_t p) const { return fn[p] > 0.0; }
};

/// The neighbour-list skin a scene leaves at 0: 0.3 R_min [m] (0.3e-4 m for no grains).
double default_skin(const Grains& g);

/// Rebuilds the pair list of `net` (carrying the tangential history of pairs that survive, as
/// build_neighbor_list does), sets each pair's effective radius and zeroes its geometry and
/// forces until the next evaluation. `stoppable` as for build_neighbor_list.
void rebuild_pairs(ContactNetwork& net, const Grains& g, const Box& box, double skin, bool stoppable = false);

/// Stores evaluator result `c` of pair p, the one sink of the engines' contact loop.
template <bool Friction>
inline void store_contact(ContactNetwork& net, int p, const EngineContactResult& c) {
  net.fn[p] = c.f.fn;
  net.ft[p] = c.f.ft;
  net.nx[p] = c.nx;
  net.ny[p] = c.ny;
  net.r[p] = c.r;
  net.w[p] = c.w;
  net.fx[p] = c.f.fx;
  net.fy[p] = c.f.fy;
  if constexpr (Friction) {
    net.tqi[p] = c.f.tqa;
    net.tqj[p] = c.f.tqb;
  }
}

/// Evaluates every pair of `net` with `eval` (sim/contacts.h EngineContact) and stores the
/// results; with `commit` the tangential forces become the pairs' history (Engine::step). Called
/// by every thread of an enclosing parallel region, a worksharing loop ending in a barrier;
/// outside one, serial.
template <bool Friction, bool Dashpot>
void evaluate_contacts(ContactNetwork& net, const EngineContact<Friction, Dashpot>& eval, bool commit) {
  double* spring = commit ? net.pairs.ft.data() : nullptr;
  NoTally none;
  pair_loop(static_cast<int>(net.size()), eval,
            [&](int p, const EngineContactResult& c) {
              store_contact<Friction>(net, p, c);
              if constexpr (Friction)
                if (spring) spring[p] = c.f.ft;
            },
            none);
}

/// The contacts of `g` in `box` under `law` (sim/contact_law.h), listed within `skin` [m]: Hertz
/// normal forces at the grains' positions, no dashpot; with `springs` (a frictional packing's,
/// sorted by pair) the tangential forces are those springs under the law's Coulomb cap, with the
/// torques they exert, else zero. A pure function: no timestep, the grains untouched.
ContactNetwork contact_network(const Grains& g, const Box& box, const HertzMindlin& law, double skin,
                               const std::vector<TangentialSpring>* springs = nullptr);
/// The same over `pairs`, a list built for these grains and box (its history replaced).
ContactNetwork contact_network(const Grains& g, const Box& box, const HertzMindlin& law, NeighborList pairs,
                               const std::vector<TangentialSpring>* springs = nullptr);

/// The net force [N] and torque [N·m] on each grain from its contacts (Engine's sum: its pairs in
/// a fixed order, grain_sum), torques only `with_torque`. Sized to the grains.
void contact_forces_on_grains(const ContactNetwork& net, std::size_t grains, bool with_torque, std::vector<double>& fx,
                              std::vector<double>& fy, std::vector<double>& torque);
/// Virial stress of the contacts in `box`, compression positive [N/m]: σ = (1/A) Σ f ⊗ b.
void box_stress(const ContactNetwork& net, const Box& box, double& sxx, double& syy, double& sxy);
/// (σ_xx + σ_yy) / 2 of box_stress [N/m].
double pressure(const ContactNetwork& net, const Box& box);
/// Mean normal force over the contacts [N] (0 without any).
double mean_contact_force(const ContactNetwork& net);

}  // namespace granwave

#pragma once
/// The static response by a direct sparse solve K u = f of the contact network's stiffness
/// (DESIGN §3, method 3): walls fixed, rattlers and grains without contacts removed with their
/// contacts, sticking tangential springs and rotations when friction is on. Fastest; valid in the
/// linear regime only. Load the solution with ResponseEngine::set_linear_response, which
/// evaluates the forces to first order over the same network, so they balance f to round-off.
#include <cstdint>
#include <vector>

#include "sim/contact_network.h"
#include "sim/engine.h"

namespace granwave {

struct DofMap;  // sim/stiffness.h

/// CPU time of each part of a static solve on the calling thread [s] (OpenMP threads' work in the
/// network part not counted; bench/bench_static_solve.cpp prints them).
struct StaticTiming {
  double network = 0.0;   ///< the grains that leave the network (rattlers, no contact) from its contacts
  double assemble = 0.0;  ///< numbering of the unknowns and assembly of K
  double order = 0.0;     ///< fill-reducing ordering and symbolic analysis
  double factor = 0.0;    ///< numerical factorisation
  double solve = 0.0;     ///< the first solve and its residual
  double refine = 0.0;    ///< iterative refinement
};

struct StaticSolution {
  std::vector<double> ux, uy, theta;  ///< displacement [m] and rotation [rad] per grain
  std::vector<std::uint8_t> dropped;  ///< 1 = grain out of the network (rattler, or no contact)
  double residual = 0.0;              ///< ‖K u − f‖ / ‖f‖ of the linear system [1]
  int refinements = 0;                ///< iterative-refinement steps taken [1]
  const char* solver = "";            ///< the factorisation used (by size, sim/static_solve.cpp)
  StaticTiming seconds;               ///< where the time went
};

/// The grains that leave the network of a static solve: those with no force-bearing contact and
/// the rattlers flagged in `rattlers` (may be empty), never a wall grain (1 = out).
std::vector<std::uint8_t> out_of_network(const ContactNetwork& net, const Grains& g,
                                         const std::vector<std::uint8_t>& rattlers);

/// How the unknowns are numbered for the factorisation: by grain index, or in a fill-reducing
/// order of the contact graph of the grains (one vertex per grain, not per unknown: 4 (9) times
/// fewer edges to order than K has entries, and each grain's unknowns stay together, the dense
/// blocks a supernodal factorisation works on): approximate minimum degree (Eigen's AMD) or
/// METIS's nested dissection (through CHOLMOD); `automatic` is the measured best
/// (bench/results/2026-12-16.md, `granwave run` at N = 10⁴): AMD; METIS's ordering costs more than it saves.
enum class GrainOrdering { index, amd, metis, automatic };

/// All grains: the unknowns of `map` in the order `how`, then the grains out of the map (the
/// `order` argument of make_dof_map). Deterministic (METIS runs with its fixed seed).
std::vector<int> grain_order(const ContactNetwork& net, const DofMap& map, GrainOrdering how);

/// Solves for the response of `reference` (at rest, in equilibrium, with the contact network
/// `net` under `law`) to the point force; the grains flagged in `rattlers` (may be empty) leave
/// the network. Throws InputError if the forced grain is not in the network, NumericalError if K
/// is singular. The unknowns are numbered in the grain `ordering`; the factorisation is chosen by
/// their number: CHOLMOD's supernodal one from `supernodal_from` on (when granwave is built with
/// it; −1 = the measured crossover, sim/static_solve.cpp), Eigen's simplicial below.
StaticSolution solve_static_response(const ContactNetwork& net, const Grains& reference, const HertzMindlin& law,
                                     bool friction, const PointForce& force,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from = -1,
                                     GrainOrdering ordering = GrainOrdering::automatic);
/// The same for an external load on several grains (a line source): the right-hand side holds
/// each loaded grain's force; InputError if one of them is not in the network.
StaticSolution solve_static_response(const ContactNetwork& net, const Grains& reference, const HertzMindlin& law,
                                     bool friction, const ExternalLoad& load,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from = -1,
                                     GrainOrdering ordering = GrainOrdering::automatic);
/// The same for a reference of which no network is at hand: its contact_network in `box` under
/// the law of `material`, with the default skin.
StaticSolution solve_static_response(const Grains& reference, const Box& box, const Material& material,
                                     bool friction, const PointForce& force,
                                     const std::vector<std::uint8_t>& rattlers, long supernodal_from = -1,
                                     GrainOrdering ordering = GrainOrdering::automatic);

}  // namespace granwave

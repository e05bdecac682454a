#pragma once
/// The contact evaluators of the one pair loop (sim/pair_loop.h): the physics of one contact,
/// for the engine (absolute positions), the response engine (the change from the reference,
/// nonlinear) and the linear response and stiffness (first order about a state). Each reads the
/// state through pointers it is given and writes nothing but its result and its tally.
///
/// Writing the next one: a struct with `Result`, `Tally` and `Result operator()(int p, Tally&)
/// const`; geometry first (contact_geometry, sim/contact_law.h), then the normal force, the
/// dashpot, the Coulomb-capped tangential spring, the torques (LAMMPS GRANULAR's order).
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "sim/box.h"
#include "sim/contact_law.h"
#include "sim/pair_loop.h"

namespace granwave {

/// Per-pair reference of the response engine, computed once per pair-list build from x_ref.
struct ReferencePairs {
  const double* bx;    ///< branch vector a → b [m]
  const double* by;
  const double* r;     ///< its length [m]
  const double* inv_r; ///< 1 / r [1/m]
  const double* w;     ///< half overlap ½(R_a + R_b − r) [m] (≤ 0: a gap)
  const double* inv_w; ///< 1 / w [1/m], 0 for a gap
  const double* fn;    ///< Hertz normal force f_n(w) [N], 0 for a gap
  const double* kt;    ///< Mindlin stiffness C_t (R w)^{1/2} [N/m], 0 for a gap
  const double* inv_reff;  ///< 1 / R, R the effective radius [1/m]
  const double* ft;    ///< prepared tangential spring f_t,ref on b along t_ref [N] (0: frictionless prep)
};

/// The pair list and the grains' radii, masses and inertia-free kinematics an evaluator reads.
struct PairSet {
  const int* i;
  const int* j;
  const double* radius;  ///< [m]
  const double* mass;    ///< [kg]
};

// ---- Engine: forces at absolute positions ----

/// Result of the engine's evaluator: the force and the contact's geometry (kept by the engine).
struct EngineContactResult {
  ContactForce f;
  double nx, ny, r;  ///< unit normal a → b [1], centre distance [m]
  double w;          ///< half overlap [m]
};

/// Hertz–Mindlin at the current positions x, y; with Friction, the tangential spring advanced by
/// the slip over `slip_dt` from the committed `spring` (0: evaluated, not advanced); with Dashpot,
/// a normal dashpot of `dashpot` × critical for the pair (the total normal force stays ≥ 0).
template <bool Friction, bool Dashpot>
struct EngineContact {
  using Result = EngineContactResult;
  using Tally = NoTally;
  PairSet pairs;
  const double *x, *y, *vx, *vy, *omega;
  const double* spring;  ///< committed tangential force per pair [N]
  Box box;
  HertzMindlin law;
  double dashpot;  ///< fraction of critical [1]
  double slip_dt;  ///< [s]

  Result operator()(int p, Tally&) const {
    const int a = pairs.i[p], b = pairs.j[p];
    const double ra = pairs.radius[a], rb = pairs.radius[b];
    const ContactGeometry geo = contact_geometry(box.dx(x[a], x[b]), box.dy(y[a], y[b]), ra, rb);
    Result out{ContactForce{}, geo.nx, geo.ny, geo.r, geo.w};
    if (geo.w <= 0.0) return out;  // open: no force, history dropped
    const double tx = -geo.ny, ty = geo.nx;  // t = ẑ × n
    double fn = law.normal_force(geo.w, geo.reff);
    if constexpr (Dashpot) {
      // On the normal relative velocity, a fraction of critical for the pair.
      const double vn = (vx[b] - vx[a]) * geo.nx + (vy[b] - vy[a]) * geo.ny;
      const double mred = pairs.mass[a] * pairs.mass[b] / (pairs.mass[a] + pairs.mass[b]);
      const double k = law.normal_stiffness_r(geo.w, geo.reff);
      fn = std::max(0.0, fn - dashpot * 2.0 * std::sqrt(k * mred) * vn);
    }
    double ft = 0.0;
    if constexpr (Friction) {
      // Relative tangential velocity of b's contact point w.r.t. a's; with the half-step
      // velocities of velocity Verlet, vt·dt is the tangential displacement over the drift.
      // Lever arms to the contact point at mid-overlap: ℓ_a + ℓ_b = r, so the pair exerts no
      // net moment and angular momentum is conserved.
      const double la = ra - geo.w, lb = rb - geo.w;
      const double vt = (vx[b] - vx[a]) * tx + (vy[b] - vy[a]) * ty - (omega[a] * la + omega[b] * lb);
      ft = law.tangential_force(spring[p], vt * slip_dt, geo.w, geo.reff, fn);
      out.f.tqa = -la * ft;
      out.f.tqb = -lb * ft;
    }
    out.f.fn = fn;
    out.f.ft = ft;
    out.f.fx = fn * geo.nx + ft * tx;
    out.f.fy = fn * geo.ny + ft * ty;
    return out;
  }
};

/// Frictionless Hertz, the force on b alone (the minimisers' inner loop, Engine::compute_net_forces):
/// EngineContact<false, false>'s force to round-off, with one division instead of three (the
/// prefactor per pair comes with the list) and a pair clearly apart (r² beyond (R_a + R_b)² by
/// more than round-off) costing a compare instead of the square roots.
struct NetForceContact {
  struct Result {
    double fx, fy;  ///< [N]
  };
  using Tally = NoTally;
  PairSet pairs;
  const double *x, *y;
  const double* prefactor;  ///< per pair, HertzMindlin::normal_prefactor of its R [N/m^{3/2}]
  Box box;

  Result operator()(int p, Tally&) const {
    const int a = pairs.i[p], b = pairs.j[p];
    const double ra = pairs.radius[a], rb = pairs.radius[b];
    const double bx = box.dx(x[a], x[b]), by = box.dy(y[a], y[b]);
    const double s = ra + rb;
    const double r2 = bx * bx + by * by;
    if (r2 > s * s * (1.0 + 1e-12)) return {0.0, 0.0};
    const double r = std::sqrt(r2);
    const double w = half_overlap(r, ra, rb);
    if (w <= 0.0) return {0.0, 0.0};
    const double fn_r = prefactor[p] * w * std::sqrt(w) / r;  // f_n / r: one division, not two [N/m]
    return {fn_r * bx, fn_r * by};
  }
};

// ---- Response engine: the change of the forces from the reference, nonlinear ----

/// The full nonlinear contact at x_ref + u, evaluated as its change from the reference with
/// formulas that never subtract two large numbers (sim/response.h): the exact change of the
/// branch length (r'² − r²)/(r' + r), the Hertz increment f_ref·((1+x)^{3/2} − 1) with
/// x = δw / w_ref (hertz_growth), the exact change of the normal (δb·r − b·δr)/(r r'). The
/// current contact's √w comes from the same square root, √w_n = √w_ref·√(1+x), so the Mindlin
/// stiffness is k_t,ref·√(1+x). With Count, counts what the linear law would be off by above
/// `floor` [N] (the hybrid method's check).
template <bool Friction, bool Dashpot, bool Count = true>
struct ResponseContact {
  using Result = ContactForce;
  using Tally = std::conditional_t<Count, NonlinearTally, NoTally>;
  PairSet pairs;
  ReferencePairs ref;
  const double *ux, *uy, *vx, *vy, *omega;
  const double* spring;  ///< committed tangential force per pair [N]
  HertzMindlin law;
  double dashpot;  ///< fraction of critical [1]
  double slip_dt;  ///< [s]
  double floor;    ///< [N]

  Result operator()(int p, [[maybe_unused]] Tally& t) const {
    const int a = pairs.i[p], b = pairs.j[p];
    const double bx = ref.bx[p], by = ref.by[p], r = ref.r[p];
    const double dbx = ux[b] - ux[a], dby = uy[b] - uy[a];
    const double nbx = bx + dbx, nby = by + dby;
    const double rn = std::sqrt(nbx * nbx + nby * nby);
    // 1/r' and 1/(r' + r) from one division (the divider is the kernel's slowest unit).
    const double d = 1.0 / (rn * (rn + r));
    const double inv_rn = (rn + r) * d;
    // Exact change of the branch length without cancellation: (r'² − r²)/(r' + r).
    const double dr = (2.0 * (bx * dbx + by * dby) + dbx * dbx + dby * dby) * (rn * d);
    const double wref = ref.w[p];
    const double wn = wref - 0.5 * dr;
    const double fref = ref.fn[p];
    Result out;
    double dfn, kt = 0.0;
    if (wref > 0.0 && wn > 0.0) {
      const double x = -0.5 * dr * ref.inv_w[p];  // δw / w_ref > −1
      const double s = std::sqrt(1.0 + x);
      dfn = fref * hertz_growth(x, s);  // f(w+δw) − f(w), all digits
      if constexpr (Friction) kt = ref.kt[p] * s;
    } else if (wn > 0.0) {
      dfn = law.normal_force(wn, 1.0 / ref.inv_reff[p]);
      if constexpr (Friction) kt = law.tangential_stiffness(wn, 1.0 / ref.inv_reff[p]);
    } else {
      dfn = -fref;
    }
    const double nx = nbx * inv_rn, ny = nby * inv_rn;
    if constexpr (Dashpot) {
      // The same dashpot as Engine's: a fraction of critical for the pair at its current overlap,
      // on the normal relative velocity (the reference is at rest); the total force stays repulsive.
      if (wn > 0.0) {
        const double vn = (vx[b] - vx[a]) * nx + (vy[b] - vy[a]) * ny;
        const double mred = pairs.mass[a] * pairs.mass[b] / (pairs.mass[a] + pairs.mass[b]);
        dfn = std::max(-fref, dfn - dashpot * 2.0 * std::sqrt(law.normal_stiffness_r(wn, 1.0 / ref.inv_reff[p]) * mred) * vn);
      }
    }
    const double fn = fref + dfn;
    // How far the linear law would be off: the tension it would keep on an opened contact, the
    // force of a new one.
    if constexpr (Count) {
      if (fref > 0.0 && wn <= 0.0) {
        const double tension = law.normal_stiffness_r(wref, 1.0 / ref.inv_reff[p]) * dr - fref;
        t.max_excess = std::max(t.max_excess, tension);
        t.opened += tension > floor;
      }
      if (wref <= 0.0 && fn > 0.0) {
        t.max_excess = std::max(t.max_excess, fn);
        t.closed += fn > floor;
      }
    }
    // Change of the unit normal: (δb·r − b·δr) / (r·r').
    const double q = inv_rn * ref.inv_r[p];
    const double dnx = (dbx * r - bx * dr) * q, dny = (dby * r - by * dr) * q;
    out.fx = dfn * nx + fref * dnx;
    out.fy = dfn * ny + fref * dny;
    out.fn = dfn;
    if constexpr (Friction) {
      // The committed spring is the change δ from the prepared spring f_t,ref (zero after a
      // frictionless preparation), so the response force is the change δ t + f_t,ref (t − t_ref)
      // and no two large numbers are subtracted while the contact sticks.
      const double ra = pairs.radius[a], rb = pairs.radius[b];
      const double ftr = ref.ft[p];
      double dft = 0.0, la = ra, lb = rb;
      if (wn > 0.0) {
        const double tx = -ny, ty = nx;
        // Lever arms to the contact point at mid-overlap (ℓ_a + ℓ_b = r: no net moment).
        la = ra - wn;
        lb = rb - wn;
        const double vt = (vx[b] - vx[a]) * tx + (vy[b] - vy[a]) * ty - (omega[a] * la + omega[b] * lb);
        const double trial = spring[p] - kt * (vt * slip_dt);  // the Mindlin increment
        double ft = trial;
        if (ftr == 0.0) {
          ft = law.coulomb_cap(trial, fn);
        } else {
          ft = law.coulomb_cap(ftr + trial, fn);
          dft = ft - ftr;
        }
        if constexpr (Count) {
          // The force the Coulomb cap took off (what the linear law would keep).
          const double over = std::abs(ftr + trial) - std::abs(ft);
          t.max_excess = std::max(t.max_excess, over);
          t.slid += over > floor;
        }
        if (ftr == 0.0) {
          dft = ft;
          out.fx += ft * tx;
          out.fy += ft * ty;
        } else {
          out.fx += dft * tx - ftr * dny;
          out.fy += dft * ty + ftr * dnx;
        }
      } else if (ftr != 0.0) {  // opened: the prepared tangential force is gone
        dft = -ftr;
        out.fx += ftr * by * ref.inv_r[p];
        out.fy -= ftr * bx * ref.inv_r[p];
      }
      out.ft = dft;
      out.tqa = -la * dft;
      out.tqb = -lb * dft;
      if (ftr != 0.0) {
        // The lever arms' change ℓ − ℓ_ref = w_ref − w_now (= δr/2 while in contact, w_ref once open).
        const double dl = wn > 0.0 ? 0.5 * dr : wref;
        out.tqa -= dl * ftr;
        out.tqb -= dl * ftr;
      }
    }
    return out;
  }
};

// ---- First order about a state: the linear response and the stiffness matrix ----

/// A contact's forces to first order in the displacements (u_a, θ_a, u_b, θ_b) about a state with
/// geometry `geo` and normal force fn (DESIGN §3): on b,
///   δF_b = −k_n (n·δb) n + (f_n/r)(δb − (n·δb) n) − k_t s t,   s = δb·t − (θ_a ℓ_a + θ_b ℓ_b),
/// δb = u_b − u_a, ℓ the lever arms at mid-overlap. Its Jacobian rows are what the stiffness
/// matrix is assembled from (sim/stiffness.cpp), so K u and these forces are the same sums.
struct LinearContact {
  double nx, ny;  ///< unit normal a → b [1]
  double kn;      ///< −df_n/dr [N/m]
  double fr;      ///< f_n / r [N/m], the turning normal's geometric stiffness
  double kt;      ///< Mindlin stiffness [N/m] (0: no tangential spring)
  double la, lb;  ///< lever arms [m]

  /// Forces and torques for relative displacement (dbx, dby) [m] and rotations [rad].
  template <bool Friction>
  ContactForce force(double dbx, double dby, double tha, double thb) const {
    ContactForce out;
    const double dr = nx * dbx + ny * dby;
    const double dfn = -kn * dr;
    out.fx = dfn * nx + fr * (dbx - dr * nx);
    out.fy = dfn * ny + fr * (dby - dr * ny);
    out.fn = dfn;
    if constexpr (Friction) {
      const double tx = -ny, ty = nx;
      const double slip = dbx * tx + dby * ty - (tha * la + thb * lb);
      const double ft = -kt * slip;
      out.fx += ft * tx;
      out.fy += ft * ty;
      out.ft = ft;
      out.tqa = -la * ft;
      out.tqb = -lb * ft;
    }
    return out;
  }
};

inline LinearContact linear_contact(const ContactGeometry& geo, double fn, double ra, double rb,
                                    const HertzMindlin& law) {
  return {geo.nx, geo.ny, law.normal_stiffness_r(geo.w, geo.reff), fn / geo.r,
          law.tangential_stiffness(geo.w, geo.reff), ra - geo.w, rb - geo.w};
}

/// The linear response over a network: the reference contacts `in_network` keeps (1 per pair).
template <bool Friction>
struct LinearResponseContact {
  using Result = ContactForce;
  using Tally = NoTally;
  PairSet pairs;
  ReferencePairs ref;
  const unsigned char* in_network;
  const double *ux, *uy, *theta;
  HertzMindlin law;

  Result operator()(int p, Tally&) const {
    if (!in_network[p]) return {};
    const int a = pairs.i[p], b = pairs.j[p];
    const double r = ref.r[p];
    const ContactGeometry geo{ref.bx[p] / r, ref.by[p] / r, r, ref.w[p], 1.0 / ref.inv_reff[p]};
    const LinearContact lc = linear_contact(geo, ref.fn[p], pairs.radius[a], pairs.radius[b], law);
    return lc.force<Friction>(ux[b] - ux[a], uy[b] - uy[a], theta[a], theta[b]);
  }
};

}  // namespace granwave

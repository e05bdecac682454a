#include "sim/response.h"

#include "sim/errors.h"
#include "sim/stiffness.h"

#include <algorithm>
#include <cmath>

namespace granwave {

ResponseEngine::ResponseEngine(const Grains& reference, const Box& box, const Material& material, EngineOptions options)
    : ref_(reference), box_(box), material_(material), law_(material), opt_(options) {
  if (!opt_.friction) material_.friction = 0.0;
  law_ = HertzMindlin(material_);
  const std::size_t n = ref_.size();
  for (auto* v : {&ux, &uy, &theta, &vx, &vy, &omega, &fx, &fy, &torque}) v->assign(n, 0.0);
  if (opt_.skin <= 0.0) {
    double rmin = 1e300;
    for (double r : ref_.radius) rmin = std::min(rmin, r);
    opt_.skin = 0.3 * rmin;
  }
  rebuild();
  if (opt_.dt <= 0.0) {
    Grains g = ref_;
    EngineOptions o = opt_;
    o.dt = 1.0;
    o.friction = opt_.friction;
    Engine e(g, box_, material_, o);
    opt_.dt = safe_timestep(e, opt_.dt_safety);
  }
  compute_forces();
}

void ResponseEngine::rebuild() {
  // Pairs from the current positions x_ref + u; reference quantities always from x_ref.
  Grains cur = ref_;
  for (std::size_t a = 0; a < cur.size(); ++a) {
    cur.x[a] = box_.wrap_x(ref_.x[a] + ux[a]);
    cur.y[a] = ref_.y[a] + uy[a];
  }
  NeighborList old = std::move(nl_);
  nl_ = NeighborList{};
  nl_.first = old.first;
  nl_.j = old.j;
  nl_.ft = old.ft;  // carries the tangential history over the rebuild
  build_neighbor_list(cur, box_, opt_.skin, nl_);
  const std::size_t np = nl_.size();
  for (auto* v : {&bx_, &by_, &r_, &fnref_, &reff_, &dfx_, &dfy_, &tqa_, &tqb_, &dfn_}) v->assign(np, 0.0);
  ft_ = nl_.ft;
  for (std::size_t p = 0; p < np; ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    bx_[p] = box_.dx(ref_.x[a], ref_.x[b]);
    by_[p] = box_.dy(ref_.y[a], ref_.y[b]);
    r_[p] = std::hypot(bx_[p], by_[p]);
    const double ra = ref_.radius[a], rb = ref_.radius[b];
    reff_[p] = 2.0 * ra * rb / (ra + rb);
    const double w = 0.5 * (ra + rb - r_[p]);
    fnref_[p] = w > 0.0 ? law_.normal_force(w, reff_[p]) : 0.0;
  }
  ux_built_ = ux;
  uy_built_ = uy;
}

template <bool Friction, bool Dashpot>
void ResponseEngine::pair_forces(double slip_dt) {
  const int np = static_cast<int>(nl_.size());
  const double dt = slip_dt;
  const HertzMindlin law = law_;
  const double dash = opt_.normal_dashpot;
  const double floor = nonlinear_floor_;
  long opened = 0, slid = 0, closed = 0;
  double excess = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : opened, slid, closed) reduction(max : excess)
  for (int p = 0; p < np; ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    const double ra = ref_.radius[a], rb = ref_.radius[b];
    const double bx = bx_[p], by = by_[p], r = r_[p];
    const double dbx = ux[b] - ux[a], dby = uy[b] - uy[a];
    const double nbx = bx + dbx, nby = by + dby;
    const double rn = std::sqrt(nbx * nbx + nby * nby);
    // Exact change of the branch length without cancellation: (r'² − r²)/(r' + r).
    const double dr = (2.0 * (bx * dbx + by * dby) + dbx * dbx + dby * dby) / (rn + r);
    const double wref = 0.5 * (ra + rb - r);
    const double wn = wref - 0.5 * dr;
    const double fref = fnref_[p];
    double dfn;
    if (wref > 0.0 && wn > 0.0)
      dfn = fref * std::expm1(1.5 * std::log1p(-0.5 * dr / wref));  // f(w+δw) − f(w), all digits
    else if (wn > 0.0)
      dfn = law.normal_force(wn, reff_[p]);
    else
      dfn = -fref;
    const double nx = nbx / rn, ny = nby / rn;
    if constexpr (Dashpot) {
      // The same dashpot as Engine's: a fraction of critical for the pair at its current overlap,
      // on the normal relative velocity (the reference is at rest); the total force stays repulsive.
      if (wn > 0.0) {
        const double vn = (vx[b] - vx[a]) * nx + (vy[b] - vy[a]) * ny;
        const double mred = ref_.mass[a] * ref_.mass[b] / (ref_.mass[a] + ref_.mass[b]);
        dfn = std::max(-fref, dfn - dash * 2.0 * std::sqrt(law.normal_stiffness_r(wn, reff_[p]) * mred) * vn);
      }
    }
    const double fn = fref + dfn;
    // How far the linear law would be off: the tension it would keep on an opened contact, the
    // force of a new one.
    if (fref > 0.0 && wn <= 0.0) {
      const double tension = law.normal_stiffness_r(wref, reff_[p]) * dr - fref;
      excess = std::max(excess, tension);
      opened += tension > floor;
    }
    if (wref <= 0.0 && fn > 0.0) {
      excess = std::max(excess, fn);
      closed += fn > floor;
    }
    // Change of the unit normal: (δb·r − b·δr) / (r·r').
    const double dnx = (dbx * r - bx * dr) / (r * rn), dny = (dby * r - by * dr) / (r * rn);
    double fx_b = dfn * nx + fref * dnx;
    double fy_b = dfn * ny + fref * dny;
    dfn_[p] = dfn;
    if constexpr (Friction) {
      double ft = 0.0, la = ra, lb = rb;
      if (wn > 0.0) {
        const double tx = -ny, ty = nx;
        // Lever arms to the contact point at mid-overlap (ℓ_a + ℓ_b = r: no net moment).
        la = ra - wn;
        lb = rb - wn;
        const double vt = (vx[b] - vx[a]) * tx + (vy[b] - vy[a]) * ty - (omega[a] * la + omega[b] * lb);
        const double trial = law.tangential_spring(nl_.ft[p], vt * dt, wn, reff_[p]);
        ft = law.coulomb_cap(trial, fn);
        // The force the Coulomb cap took off (what the linear law would keep).
        const double over = std::abs(trial) - std::abs(ft);
        excess = std::max(excess, over);
        slid += over > floor;
        fx_b += ft * tx;
        fy_b += ft * ty;
      }
      ft_[p] = ft;
      tqa_[p] = -la * ft;
      tqb_[p] = -lb * ft;
    }
    dfx_[p] = fx_b;
    dfy_[p] = fy_b;
  }
  nonlinear_.opened += opened;
  nonlinear_.slid += slid;
  nonlinear_.closed += closed;
  nonlinear_.max_excess = std::max(nonlinear_.max_excess, excess);
}

void ResponseEngine::compute_forces() { evaluate(0.0); }

void ResponseEngine::evaluate(double slip_dt) {
  if (linear_) {
    if (opt_.friction)
      linear_pair_forces<true>();
    else
      linear_pair_forces<false>();
  } else {
    using Kernel = void (ResponseEngine::*)(double);
    static constexpr Kernel table[2][2] = {
        {&ResponseEngine::pair_forces<false, false>, &ResponseEngine::pair_forces<false, true>},
        {&ResponseEngine::pair_forces<true, false>, &ResponseEngine::pair_forces<true, true>}};
    (this->*table[opt_.friction ? 1 : 0][opt_.normal_dashpot > 0.0 ? 1 : 0])(slip_dt);
  }
  const int n = static_cast<int>(ref_.size());
  const bool rot = opt_.friction;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    double sx = 0.0, sy = 0.0, tq = 0.0;
    for (int k = nl_.adj_first[a]; k < nl_.adj_first[a + 1]; ++k) {
      const int p = nl_.adj_pair[k];
      const double s = nl_.adj_sign[k];
      sx += s * dfx_[p];
      sy += s * dfy_[p];
      if (rot) tq += s > 0 ? tqb_[p] : tqa_[p];
    }
    fx[a] = sx;
    fy[a] = sy;
    torque[a] = tq;
  }
  if (force_.grain >= 0) {
    fx[force_.grain] += force_.fx;
    fy[force_.grain] += force_.fy;
  }
}

void ResponseEngine::step() {
  const int n = static_cast<int>(ref_.size());
  const double dt = opt_.dt;
  const double damp = std::exp(-0.5 * opt_.damping * dt);
  const double damp_r = std::exp(-0.5 * opt_.damping_rot * dt);
  const bool rot = opt_.friction;
  double umax2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax2)
  for (int a = 0; a < n; ++a) {
    if (ref_.is_wall[a]) continue;
    const double im = 1.0 / ref_.mass[a];
    vx[a] = vx[a] * damp + 0.5 * dt * fx[a] * im;
    vy[a] = vy[a] * damp + 0.5 * dt * fy[a] * im;
    ux[a] += dt * vx[a];
    uy[a] += dt * vy[a];
    if (rot) {
      omega[a] = omega[a] * damp_r + 0.5 * dt * torque[a] / ref_.inertia[a];
      theta[a] += dt * omega[a];
    }
    const double ddx = ux[a] - ux_built_[a], ddy = uy[a] - uy_built_[a];
    umax2 = std::max(umax2, ddx * ddx + ddy * ddy);
  }
  if (umax2 > 0.25 * opt_.skin * opt_.skin) rebuild();
  evaluate(dt);
  if (opt_.friction) nl_.ft = ft_;  // commit the springs advanced over this drift
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    if (ref_.is_wall[a]) continue;
    const double im = 1.0 / ref_.mass[a];
    vx[a] = (vx[a] + 0.5 * dt * fx[a] * im) * damp;
    vy[a] = (vy[a] + 0.5 * dt * fy[a] * im) * damp;
    if (rot) omega[a] = (omega[a] + 0.5 * dt * torque[a] / ref_.inertia[a]) * damp_r;
  }
  ++steps_;
  time_ += dt;
}

bool ResponseEngine::in_network(std::size_t p) const {
  return fnref_[p] > 0.0 && !dropped_[nl_.i[p]] && !dropped_[nl_.j[p]];
}

// Forces to first order in (u, θ) about the reference, pair by pair the same terms as
// assemble_stiffness (sim/stiffness.h): δF_b = −k_n (n·δb) n + (f/r)(δb − (n·δb) n) − k_t s t,
// s the slip of the contact points at mid-overlap. No history, no Coulomb cap, no new contacts.
template <bool Friction>
void ResponseEngine::linear_pair_forces() {
  const int np = static_cast<int>(nl_.size());
  const HertzMindlin law = law_;
#pragma omp parallel for schedule(static)
  for (int p = 0; p < np; ++p) {
    dfx_[p] = dfy_[p] = dfn_[p] = 0.0;
    if constexpr (Friction) ft_[p] = tqa_[p] = tqb_[p] = 0.0;
    if (!in_network(p)) continue;
    const int a = nl_.i[p], b = nl_.j[p];
    const double ra = ref_.radius[a], rb = ref_.radius[b];
    const double r = r_[p], nx = bx_[p] / r, ny = by_[p] / r;
    const double w = 0.5 * (ra + rb - r);
    const double dbx = ux[b] - ux[a], dby = uy[b] - uy[a];
    const double dr = nx * dbx + ny * dby;
    const double dfn = -law.normal_stiffness_r(w, reff_[p]) * dr;
    const double fr = fnref_[p] / r;
    double fx_b = dfn * nx + fr * (dbx - dr * nx);
    double fy_b = dfn * ny + fr * (dby - dr * ny);
    dfn_[p] = dfn;
    if constexpr (Friction) {
      const double tx = -ny, ty = nx, la = ra - w, lb = rb - w;
      const double slip = dbx * tx + dby * ty - (theta[a] * la + theta[b] * lb);
      const double ft = -law.tangential_stiffness(w, reff_[p]) * slip;
      fx_b += ft * tx;
      fy_b += ft * ty;
      ft_[p] = ft;
      tqa_[p] = -la * ft;
      tqb_[p] = -lb * ft;
    }
    dfx_[p] = fx_b;
    dfy_[p] = fy_b;
  }
}

void ResponseEngine::set_linear_response(const StaticSolution& s) {
  ux = s.ux;
  uy = s.uy;
  theta = s.theta.empty() ? std::vector<double>(ref_.size(), 0.0) : s.theta;
  std::fill(vx.begin(), vx.end(), 0.0);
  std::fill(vy.begin(), vy.end(), 0.0);
  std::fill(omega.begin(), omega.end(), 0.0);
  dropped_ = s.dropped;
  dropped_.resize(ref_.size(), 0);
  linear_ = true;
  // The pair list holds every reference contact (built at u = 0 with a skin): no rebuild, since
  // the linear network is the reference contacts.
  if (opt_.friction) std::fill(nl_.ft.begin(), nl_.ft.end(), 0.0);
  compute_forces();
}

ResponseEngine::LinearValidity ResponseEngine::linear_validity() const {
  LinearValidity v;
  for (std::size_t p = 0; p < nl_.size(); ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    if (linear_ && !in_network(p)) {
      // A gap of the reference the displacement would close.
      const double rn = std::hypot(bx_[p] + ux[b] - ux[a], by_[p] + uy[b] - uy[a]);
      if (fnref_[p] == 0.0 && rn < ref_.radius[a] + ref_.radius[b]) ++v.closed;
      continue;
    }
    const double fn = fnref_[p] + dfn_[p];
    if (fnref_[p] > 0.0 && fn <= 0.0) ++v.opened;
    if (opt_.friction && fnref_[p] > 0.0 && fn > 0.0 && std::abs(ft_[p]) > law_.mu() * fn) ++v.sliding;
  }
  return v;
}

double ResponseEngine::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t a = 0; a < ref_.size(); ++a) {
    if (ref_.is_wall[a]) continue;
    e += 0.5 * ref_.mass[a] * (vx[a] * vx[a] + vy[a] * vy[a]) + 0.5 * ref_.inertia[a] * omega[a] * omega[a];
  }
  return e;
}

double ResponseEngine::max_residual_force() const {
  double m = 0.0;
  for (std::size_t a = 0; a < ref_.size(); ++a)
    if (!ref_.is_wall[a]) m = std::max(m, std::hypot(fx[a], fy[a]));
  return m;
}

double ResponseEngine::work_done() const {
  if (force_.grain < 0) return 0.0;
  return force_.fx * ux[force_.grain] + force_.fy * uy[force_.grain];
}

double ResponseEngine::max_overlap_ratio() const {
  double m = 0.0;
  for (std::size_t p = 0; p < nl_.size(); ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    const double dbx = ux[b] - ux[a], dby = uy[b] - uy[a];
    const double rn = std::hypot(bx_[p] + dbx, by_[p] + dby);
    const double wn = 0.5 * (ref_.radius[a] + ref_.radius[b] - rn);
    m = std::max(m, wn / reff_[p]);
  }
  return m;
}

void ResponseEngine::wall_forces(double& bfx, double& bfy, double& tfx, double& tfy) const {
  bfx = bfy = tfx = tfy = 0.0;
  const double mid = 0.5 * box_.ly;
  for (std::size_t a = 0; a < ref_.size(); ++a) {
    if (!ref_.is_wall[a]) continue;
    if (ref_.y[a] < mid) {
      bfx += fx[a];
      bfy += fy[a];
    } else {
      tfx += fx[a];
      tfy += fy[a];
    }
  }
}

void ResponseEngine::dyad_changes(std::vector<DyadChange>& out) const {
  out.clear();
  for (std::size_t p = 0; p < nl_.size(); ++p) {
    if (fnref_[p] == 0.0 && dfx_[p] == 0.0 && dfy_[p] == 0.0) continue;
    if (linear_ && !in_network(p)) continue;
    const int a = nl_.i[p], b = nl_.j[p];
    const double dbx = ux[b] - ux[a], dby = uy[b] - uy[a];
    // Linear: Δf ⊗ b + f_ref ⊗ Δb, first order; else the exact change with the displaced branch.
    const double nbx = linear_ ? bx_[p] : bx_[p] + dbx, nby = linear_ ? by_[p] : by_[p] + dby;
    const double frx = fnref_[p] * bx_[p] / r_[p], fry = fnref_[p] * by_[p] / r_[p];
    // Δ(f⊗b) = Δf ⊗ b' + f_ref ⊗ Δb: no difference of two large dyads.
    DyadChange d;
    d.a = a;
    d.b = b;
    d.txx = dfx_[p] * nbx + frx * dbx;
    d.tyy = dfy_[p] * nby + fry * dby;
    d.txy = 0.5 * (dfx_[p] * nby + dfy_[p] * nbx + frx * dby + fry * dbx);
    out.push_back(d);
  }
}

// ---- Save and restore (granwave run --resume) ----

ResponseEngine::State ResponseEngine::save_state() const {
  State s;
  s.steps = steps_;
  s.time = time_;
  s.ux = ux, s.uy = uy, s.theta = theta, s.vx = vx, s.vy = vy, s.omega = omega;
  s.fx = fx, s.fy = fy, s.torque = torque;
  s.ux_built = ux_built_, s.uy_built = uy_built_;
  s.pair_i = nl_.i, s.pair_j = nl_.j;
  s.spring = nl_.ft;
  s.dfx = dfx_, s.dfy = dfy_, s.tqa = tqa_, s.tqb = tqb_, s.dfn = dfn_, s.ft = ft_;
  s.nonlinear = nonlinear_;
  return s;
}

void ResponseEngine::restore_state(const State& s) {
  const std::size_t n = ref_.size();
  for (const auto* v : {&s.ux, &s.uy, &s.theta, &s.vx, &s.vy, &s.omega, &s.fx, &s.fy, &s.torque, &s.ux_built, &s.uy_built})
    if (v->size() != n)
      throw InputError("resume state: " + std::to_string(v->size()) + " values per grain for " + std::to_string(n) +
                       " grains");
  ux = s.ux_built;
  uy = s.uy_built;
  rebuild();
  if (nl_.i != s.pair_i || nl_.j != s.pair_j)
    throw InputError("resume state: the pair list rebuilt at the saved positions differs from the saved one (" +
                     std::to_string(nl_.size()) + " vs " + std::to_string(s.pair_i.size()) + " pairs)");
  const std::size_t np = nl_.size();
  for (const auto* v : {&s.dfx, &s.dfy, &s.tqa, &s.tqb, &s.dfn})
    if (v->size() != np) throw InputError("resume state: pair forces do not match the pair list");
  if (s.spring.size() != nl_.ft.size() || s.ft.size() != ft_.size())
    throw InputError("resume state: tangential springs do not match the pair list");
  ux = s.ux, uy = s.uy, theta = s.theta, vx = s.vx, vy = s.vy, omega = s.omega;
  fx = s.fx, fy = s.fy, torque = s.torque;
  nl_.ft = s.spring;
  dfx_ = s.dfx, dfy_ = s.dfy, tqa_ = s.tqa, tqb_ = s.tqb, dfn_ = s.dfn, ft_ = s.ft;
  steps_ = s.steps;
  time_ = s.time;
  nonlinear_ = s.nonlinear;
}

}  // namespace granwave

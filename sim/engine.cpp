#include "sim/engine.h"

#include "sim/stiffness.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granwave {

Engine::Engine(Grains& grains, Box box, const Material& material, EngineOptions options)
    : g_(grains), box_(box), material_(material), law_(material), opt_(options) {
  if (opt_.skin <= 0.0) {
    double rmin = std::numeric_limits<double>::max();
    for (double r : g_.radius) rmin = std::min(rmin, r);
    opt_.skin = 0.3 * (g_.size() ? rmin : 1e-4);
  }
  if (!opt_.friction) material_.friction = 0.0;
  law_ = HertzMindlin(material_);
  rebuild_neighbors();
  const bool derive_dt = opt_.dt <= 0.0;
  compute_forces();  // evaluates without advancing the springs: dt is not needed yet
  // The collective modes (and with friction the rotations) are stiffer than one pair: bound the
  // whole network's highest frequency, so dt_safety up to 1/π (ω·dt = 2) stays stable.
  if (derive_dt) opt_.dt = safe_timestep(*this, opt_.dt_safety);
}

void Engine::set_box(const Box& b) {
  box_ = b;
  rebuild_neighbors();
}

void Engine::set_friction(double mu) {
  material_.friction = mu;
  opt_.friction = mu > 0.0;
  law_ = HertzMindlin(material_);
}

void Engine::rebuild_neighbors() {
  build_neighbor_list(g_, box_, opt_.skin, nl_);
  const std::size_t np = nl_.size();
  for (auto* v : {&pf_.fn, &pf_.ft, &pf_.nx, &pf_.ny, &pf_.r, &pfx_, &pfy_, &ptq_i_, &ptq_j_}) v->assign(np, 0.0);
}

// The per-pair kernel, specialised at compile time: a frictionless scene carries no tangential
// history and no rotations; no branch on a scene flag per contact (STYLE practice 4).
template <bool Friction, bool Dashpot>
void Engine::compute_pair_forces(double slip_dt) {
  const int np = static_cast<int>(nl_.size());
  const double dt = slip_dt;
  const HertzMindlin law = law_;
  const double dash = opt_.normal_dashpot;
#pragma omp parallel for schedule(static)
  for (int p = 0; p < np; ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    const double bx = box_.dx(g_.x[a], g_.x[b]);
    const double by = box_.dy(g_.y[a], g_.y[b]);
    const double r = std::sqrt(bx * bx + by * by);
    const double ra = g_.radius[a], rb = g_.radius[b];
    const double w = 0.5 * (ra + rb - r);
    pf_.r[p] = r;
    if (w <= 0.0) {  // open: no force, history dropped
      pf_.fn[p] = pf_.ft[p] = 0.0;
      pf_.nx[p] = bx / r;
      pf_.ny[p] = by / r;
      pfx_[p] = pfy_[p] = ptq_i_[p] = ptq_j_[p] = 0.0;
      continue;
    }
    const ContactGeometry geo{bx / r, by / r, r, w, 2.0 * ra * rb / (ra + rb)};
    const double tx = -geo.ny, ty = geo.nx;  // t = ẑ × n
    double fn = law.normal_force(geo.w, geo.reff);
    if constexpr (Dashpot) {
      // Dashpot on the normal relative velocity, a fraction of critical for the pair.
      const double vn = (g_.vx[b] - g_.vx[a]) * geo.nx + (g_.vy[b] - g_.vy[a]) * geo.ny;
      const double mred = g_.mass[a] * g_.mass[b] / (g_.mass[a] + g_.mass[b]);
      const double k = law.normal_stiffness_r(geo.w, geo.reff);
      fn = std::max(0.0, fn - dash * 2.0 * std::sqrt(k * mred) * vn);
    }
    double ft = 0.0;
    if constexpr (Friction) {
      // Relative tangential velocity of b's contact point w.r.t. a's; with the half-step
      // velocities of velocity Verlet, vt·dt is the tangential displacement over the drift.
      // Lever arms to the contact point at mid-overlap: ℓ_a + ℓ_b = r, so the pair exerts no
      // net moment and angular momentum is conserved.
      const double la = ra - geo.w, lb = rb - geo.w;
      const double vt = (g_.vx[b] - g_.vx[a]) * tx + (g_.vy[b] - g_.vy[a]) * ty -
                        (g_.omega[a] * la + g_.omega[b] * lb);
      ft = law.tangential_force(nl_.ft[p], vt * dt, geo.w, geo.reff, fn);
      ptq_i_[p] = -la * ft;
      ptq_j_[p] = -lb * ft;
    }
    pf_.fn[p] = fn;
    pf_.ft[p] = ft;
    pf_.nx[p] = geo.nx;
    pf_.ny[p] = geo.ny;
    pfx_[p] = fn * geo.nx + ft * tx;
    pfy_[p] = fn * geo.ny + ft * ty;
  }
}

void Engine::accumulate() {
  const int n = static_cast<int>(g_.size());
  const bool rot = opt_.friction;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    double fx = 0.0, fy = 0.0, tq = 0.0;
    for (int k = nl_.adj_first[a]; k < nl_.adj_first[a + 1]; ++k) {
      const int p = nl_.adj_pair[k];
      const double s = nl_.adj_sign[k];
      fx += s * pfx_[p];
      fy += s * pfy_[p];
      if (rot) tq += (s > 0 ? ptq_j_[p] : ptq_i_[p]);
    }
    g_.fx[a] = fx;
    g_.fy[a] = fy;
    g_.torque[a] = tq;
  }
  for (const auto& e : external_) {
    g_.fx[e.grain] += e.fx;
    g_.fy[e.grain] += e.fy;
  }
}

void Engine::compute_forces() { evaluate(0.0); }

void Engine::evaluate(double slip_dt) {
  const bool dash = opt_.normal_dashpot > 0.0;
  using Kernel = void (Engine::*)(double);
  static constexpr Kernel table[2][2] = {
      {&Engine::compute_pair_forces<false, false>, &Engine::compute_pair_forces<false, true>},
      {&Engine::compute_pair_forces<true, false>, &Engine::compute_pair_forces<true, true>}};
  (this->*table[opt_.friction ? 1 : 0][dash ? 1 : 0])(slip_dt);
  accumulate();
}

void Engine::step() {
  const int n = static_cast<int>(g_.size());
  const double dt = opt_.dt;
  const double damp = std::exp(-0.5 * opt_.damping * dt);
  const double damp_r = std::exp(-0.5 * opt_.damping_rot * dt);
  const bool rot = opt_.friction;
  // Splitting: damp ½, kick ½, drift, forces, kick ½, damp ½ (symmetric; exact for the damping).
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    if (g_.is_wall[a]) continue;
    const double im = 1.0 / g_.mass[a];
    g_.vx[a] = g_.vx[a] * damp + 0.5 * dt * g_.fx[a] * im;
    g_.vy[a] = g_.vy[a] * damp + 0.5 * dt * g_.fy[a] * im;
    g_.x[a] = box_.wrap_x(g_.x[a] + dt * g_.vx[a]);
    g_.y[a] = box_.wrap_y(g_.y[a] + dt * g_.vy[a]);
    if (rot) g_.omega[a] = g_.omega[a] * damp_r + 0.5 * dt * g_.torque[a] / g_.inertia[a];
  }
  if (needs_rebuild(g_, box_, nl_)) rebuild_neighbors();
  // The half-step velocities times dt are the slip over the drift: advance the springs, and
  // commit them (an open contact drops its history).
  evaluate(dt);
  if (opt_.friction) nl_.ft = pf_.ft;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    if (g_.is_wall[a]) continue;
    const double im = 1.0 / g_.mass[a];
    g_.vx[a] = (g_.vx[a] + 0.5 * dt * g_.fx[a] * im) * damp;
    g_.vy[a] = (g_.vy[a] + 0.5 * dt * g_.fy[a] * im) * damp;
    if (rot) g_.omega[a] = (g_.omega[a] + 0.5 * dt * g_.torque[a] / g_.inertia[a]) * damp_r;
  }
  ++steps_;
  time_ += dt;
}

double Engine::kinetic_energy() const {
  const int n = static_cast<int>(g_.size());
  double e = 0.0;
  for (int a = 0; a < n; ++a) {
    if (g_.is_wall[a]) continue;
    e += 0.5 * g_.mass[a] * (g_.vx[a] * g_.vx[a] + g_.vy[a] * g_.vy[a]) +
         0.5 * g_.inertia[a] * g_.omega[a] * g_.omega[a];
  }
  return e;
}

double Engine::potential_energy() const {
  double u = 0.0;
  for (std::size_t p = 0; p < nl_.size(); ++p) {
    if (pf_.fn[p] <= 0.0) continue;
    const int a = nl_.i[p], b = nl_.j[p];
    const double ra = g_.radius[a], rb = g_.radius[b];
    u += law_.normal_energy(0.5 * (ra + rb - pf_.r[p]), 2.0 * ra * rb / (ra + rb));
  }
  return u;
}

double Engine::max_residual_force() const {
  double m = 0.0;
  for (std::size_t a = 0; a < g_.size(); ++a) {
    if (g_.is_wall[a]) continue;
    m = std::max(m, std::hypot(g_.fx[a], g_.fy[a]));
  }
  return m;
}

double Engine::mean_contact_force() const {
  double s = 0.0;
  long c = 0;
  for (double f : pf_.fn)
    if (f > 0.0) {
      s += f;
      ++c;
    }
  return c ? s / c : 0.0;
}

void Engine::box_stress(double& sxx, double& syy, double& sxy) const {
  sxx = syy = sxy = 0.0;
  for (std::size_t p = 0; p < nl_.size(); ++p) {
    if (pf_.fn[p] <= 0.0) continue;
    const double bx = pf_.nx[p] * pf_.r[p], by = pf_.ny[p] * pf_.r[p];
    sxx += pfx_[p] * bx;
    syy += pfy_[p] * by;
    sxy += 0.5 * (pfx_[p] * by + pfy_[p] * bx);
  }
  const double a = box_.area();
  sxx /= a;
  syy /= a;
  sxy /= a;
}

double Engine::pressure() const {
  double sxx, syy, sxy;
  box_stress(sxx, syy, sxy);
  return 0.5 * (sxx + syy);
}

double Engine::max_pair_frequency(double typical_w) const {
  double kmax_over_m = 0.0;
  double mmin = std::numeric_limits<double>::max();
  for (double m : g_.mass) mmin = std::min(mmin, m);
  for (std::size_t p = 0; p < nl_.size(); ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    const double ra = g_.radius[a], rb = g_.radius[b];
    const double w = 0.5 * (ra + rb - pf_.r[p]);
    if (w <= 0.0 || pf_.r[p] == 0.0) continue;
    const double reff = 2.0 * ra * rb / (ra + rb);
    const double mred = g_.mass[a] * g_.mass[b] / (g_.mass[a] + g_.mass[b]);
    kmax_over_m = std::max(kmax_over_m, law_.normal_stiffness_r(w, reff) / mred);
  }
  if (kmax_over_m == 0.0) {
    double r = g_.size() ? g_.radius[0] : 1e-4;
    double w = typical_w > 0.0 ? typical_w : 1e-3 * r;
    kmax_over_m = law_.normal_stiffness_r(w, r) / (0.5 * mmin);
  }
  return std::sqrt(kmax_over_m);
}

}  // namespace granwave

#include "sim/engine.h"

#include "sim/contacts.h"
#include "sim/kernel_table.h"
#include "sim/pair_loop.h"
#include "sim/stiffness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granwave {

Engine::Engine(Grains& grains, Box box, const Material& material, EngineOptions options)
    : g_(grains), box_(box), material_(material), law_(material), opt_(options) {
  if (opt_.skin <= 0.0) opt_.skin = default_skin(g_);
  if (!opt_.friction) material_.friction = 0.0;
  law_ = HertzMindlin(material_);
  choose_kernels();
  rebuild_neighbors();
  const bool derive_dt = opt_.dt <= 0.0;
  compute_forces();  // evaluates without advancing the springs: dt is not needed yet
  // The collective modes (and with friction the rotations) are stiffer than one pair: bound the
  // whole network's highest frequency, so dt_safety up to 1/π (ω·dt = 2) stays stable.
  if (derive_dt) opt_.dt = safe_timestep(net_, g_, law_, opt_.friction, opt_.dt_safety);
}

void Engine::set_box(const Box& b) {
  box_ = b;
  rebuild_neighbors();
}

void Engine::set_friction(double mu) {
  material_.friction = mu;
  opt_.friction = mu > 0.0;
  law_ = HertzMindlin(material_);
  choose_kernels();
}

void Engine::rebuild_neighbors() {
  // Engines prepare packings, which keep nothing of an interrupted preparation: stoppable anywhere.
  rebuild_pairs(net_, g_, box_, opt_.skin, true);
  prefactor_.clear();  // compute_net_forces' per-pair Hertz prefactors, remade on first use
}

// The pair loop and the force sum per grain (with the closing half-kick when stepping) in one
// parallel region; with `commit` the tangential springs advanced over the drift are committed in
// the same pass (an open contact drops its history).
template <bool Friction, bool Dashpot>
void Engine::evaluate_kernel(double slip_dt, bool commit, bool kick) {
  const NeighborList& nl = net_.pairs;
  const EngineContact<Friction, Dashpot> eval{
      {nl.i.data(), nl.j.data(), g_.radius.data(), g_.mass.data()},
      g_.x.data(), g_.y.data(), g_.vx.data(), g_.vy.data(), g_.omega.data(), nl.ft.data(),
      box_, law_, opt_.normal_dashpot, slip_dt};
#pragma omp parallel
  {
    evaluate_contacts(net_, eval, commit);
    if (kick)
      accumulate<Friction, true>();
    else
      accumulate<Friction, false>();
  }
}

// Force per grain, summed over its pairs in a fixed order (deterministic for any thread count),
// plus the external forces; with Kick the closing half-kick and damping of the step follow for
// the same grain. A worksharing loop inside evaluate_kernel's parallel region.
template <bool Rotation, bool Kick>
void Engine::accumulate() {
  const int n = static_cast<int>(g_.size());
  const double dt = opt_.dt;
  const double damp = std::exp(-0.5 * opt_.damping * dt);
  const double damp_r = std::exp(-0.5 * opt_.damping_rot * dt);
  const int* first = net_.pairs.adj_first.data();
  const int* pair = net_.pairs.adj_pair.data();
  const int* pfirst = net_.pairs.first.data();
  const PointForce* ext = external_.data();
  const int next = static_cast<int>(external_.size());
#pragma omp for schedule(static)
  for (int a = 0; a < n; ++a) {
    double fx, fy, tq;
    grain_sum<Rotation>(first, pair, pfirst, a, net_.fx.data(), net_.fy.data(), net_.tqi.data(), net_.tqj.data(), fx,
                        fy, tq);
    for (int e = 0; e < next; ++e)
      if (ext[e].grain == a) {
        fx += ext[e].fx;
        fy += ext[e].fy;
      }
    g_.fx[a] = fx;
    g_.fy[a] = fy;
    g_.torque[a] = tq;
    if constexpr (Kick) {
      if (g_.is_wall[a]) continue;
      const double im = 1.0 / g_.mass[a];
      g_.vx[a] = (g_.vx[a] + 0.5 * dt * fx * im) * damp;
      g_.vy[a] = (g_.vy[a] + 0.5 * dt * fy * im) * damp;
      if constexpr (Rotation) g_.omega[a] = (g_.omega[a] + 0.5 * dt * tq / g_.inertia[a]) * damp_r;
    }
  }
}

void Engine::choose_kernels() {
  const bool f = opt_.friction, d = opt_.normal_dashpot > 0.0;
  evaluate_ = pick_kernel([](auto fr, auto dp) { return &Engine::evaluate_kernel<fr(), dp()>; }, f, d);
  step_ = pick_kernel([](auto fr, auto dp) { return &Engine::step_kernel<fr(), dp()>; }, f, d);
}

void Engine::compute_forces() { (this->*evaluate_)(0.0, false, false); }

void Engine::compute_net_forces() {
  if (opt_.friction) throw std::logic_error("Engine::compute_net_forces: frictionless engines only");
  const NeighborList& nl = net_.pairs;
  const int np = static_cast<int>(nl.size());
  if (prefactor_.size() != nl.size()) {  // once per pair-list build
    prefactor_.resize(nl.size());
    for (std::size_t p = 0; p < nl.size(); ++p) prefactor_[p] = law_.normal_prefactor(net_.reff[p]);
  }
  const NetForceContact eval{{nl.i.data(), nl.j.data(), g_.radius.data(), g_.mass.data()}, g_.x.data(), g_.y.data(),
                             prefactor_.data(), box_};
  NoTally tally;
#pragma omp parallel
  {
    pair_loop(np, eval,
              [&](int p, const NetForceContact::Result& c) {
                net_.fx[p] = c.fx;
                net_.fy[p] = c.fy;
              },
              tally);
    accumulate<false, false>();
  }
}

void Engine::step() { (this->*step_)(); }

template <bool Friction, bool Dashpot>
void Engine::step_kernel() {
  const int n = static_cast<int>(g_.size());
  const double dt = opt_.dt;
  const double damp = std::exp(-0.5 * opt_.damping * dt);
  const double damp_r = std::exp(-0.5 * opt_.damping_rot * dt);
  // Splitting: damp ½, kick ½, drift | forces, kick ½, damp ½ (symmetric; exact for the damping):
  // two parallel regions, the pair list's rebuild (when a grain moved by half the skin) between.
  const NeighborList& nl = net_.pairs;
  const bool have_list = nl.x_built.size() == g_.size();
  const double* xb = nl.x_built.data();
  const double* yb = nl.y_built.data();
  double moved2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
  for (int a = 0; a < n; ++a) {
    if (!g_.is_wall[a]) {
      const double im = 1.0 / g_.mass[a];
      g_.vx[a] = g_.vx[a] * damp + 0.5 * dt * g_.fx[a] * im;
      g_.vy[a] = g_.vy[a] * damp + 0.5 * dt * g_.fy[a] * im;
      g_.x[a] = box_.wrap_x(g_.x[a] + dt * g_.vx[a]);
      g_.y[a] = box_.wrap_y(g_.y[a] + dt * g_.vy[a]);
      if constexpr (Friction) g_.omega[a] = g_.omega[a] * damp_r + 0.5 * dt * g_.torque[a] / g_.inertia[a];
    }
    if (have_list) {  // every grain, walls too (a caller may have moved them)
      const double ddx = box_.dx(xb[a], g_.x[a]), ddy = box_.dy(yb[a], g_.y[a]);
      moved2 = std::max(moved2, ddx * ddx + ddy * ddy);
    }
  }
  // needs_rebuild's rule, fused into the drift.
  if (!have_list || moved2 > 0.25 * nl.skin * nl.skin) rebuild_neighbors();
  // The half-step velocities times dt are the slip over the drift: the springs advance and are
  // committed.
  evaluate_kernel<Friction, Dashpot>(dt, Friction, true);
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
  for (std::size_t p = 0; p < net_.size(); ++p) {
    if (!net_.touching(p)) continue;
    u += law_.normal_energy(net_.w[p], net_.reff[p]);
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

double Engine::mean_contact_force() const { return granwave::mean_contact_force(net_); }

void Engine::box_stress(double& sxx, double& syy, double& sxy) const {
  granwave::box_stress(net_, box_, sxx, syy, sxy);
}

double Engine::pressure() const { return granwave::pressure(net_, box_); }

double Engine::max_pair_frequency(double typical_w) const {
  double kmax_over_m = 0.0;
  double mmin = std::numeric_limits<double>::max();
  for (double m : g_.mass) mmin = std::min(mmin, m);
  for (std::size_t p = 0; p < net_.size(); ++p) {
    const int a = net_.pairs.i[p], b = net_.pairs.j[p];
    const double w = net_.w[p];
    if (w <= 0.0 || net_.r[p] == 0.0) continue;
    const double mred = g_.mass[a] * g_.mass[b] / (g_.mass[a] + g_.mass[b]);
    kmax_over_m = std::max(kmax_over_m, law_.normal_stiffness_r(w, net_.reff[p]) / mred);
  }
  if (kmax_over_m == 0.0) {
    double r = g_.size() ? g_.radius[0] : 1e-4;
    double w = typical_w > 0.0 ? typical_w : 1e-3 * r;
    kmax_over_m = law_.normal_stiffness_r(w, r) / (0.5 * mmin);
  }
  return std::sqrt(kmax_over_m);
}

double Pulse::at(double t) const {
  if (step()) return 1.0;
  const double tau = t - 1.5 / ricker_frequency;          // [s]
  const double a = M_PI * M_PI * ricker_frequency * ricker_frequency * tau * tau;  // π² f_c² τ² [1]
  return (1.0 - 2.0 * a) * std::exp(-a);
}

}  // namespace granwave

#include "sim/response.h"

#include "sim/contacts.h"
#include "sim/kernel_table.h"
#include "sim/pair_loop.h"
#include "core/errors.h"
#include "sim/stiffness.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <omp.h>

namespace granwave {

namespace {
/// The calling thread's grains [lo, hi) of n in a static share-out (the whole range outside a
/// parallel region): every loop over the grains takes this one, so a grain's closing kick and its
/// next opening kick are the same thread's without a barrier between them.
struct GrainShare {
  int lo, hi;
};
GrainShare grain_share(int n) {
  const int t = omp_get_thread_num(), nt = omp_get_num_threads();
  const int q = n / nt, r = n % nt;
  const int lo = t * q + std::min(t, r);
  return {lo, lo + q + (t < r ? 1 : 0)};
}
}  // namespace

ResponseEngine::ResponseEngine(const Grains& reference, const Box& box, const Material& material, EngineOptions options)
    : ref_(reference), box_(box), material_(material), law_(material), opt_(options) {
  if (!opt_.friction) material_.friction = 0.0;
  law_ = HertzMindlin(material_);
  const std::size_t n = ref_.size();
  for (auto* v : {&ux, &uy, &theta, &vx, &vy, &omega, &fx, &fy, &torque}) v->assign(n, 0.0);
  if (opt_.skin <= 0.0) opt_.skin = default_skin(ref_);
  rebuild(true);
  // The pair list at u = 0 is the reference's: its contacts, evaluated once.
  ref_net_ = contact_network(ref_, box_, law_, nl_);
  if (opt_.dt <= 0.0) opt_.dt = safe_timestep(ref_net_, ref_, law_, opt_.friction, opt_.dt_safety);
  choose_kernels();
  compute_forces();
}

double ResponseEngine::stability_bound() const {
  return safe_timestep(ref_net_, ref_, law_, opt_.friction, 1.0 / M_PI);
}

void ResponseEngine::rebuild(bool stoppable) {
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
  build_neighbor_list(cur, box_, opt_.skin, nl_, stoppable);
  const std::size_t np = nl_.size();
  for (auto* v : {&bx_, &by_, &r_, &inv_r_, &wref_, &inv_w_, &fnref_, &ktref_, &inv_reff_, &dfx_, &dfy_, &tqa_, &tqb_, &dfn_})
    v->assign(np, 0.0);
  in_network_.assign(np, 0);
  ft_ = nl_.ft;
  ftref_ = springs_ref_.empty() ? std::vector<double>(np, 0.0) : springs_on(nl_, springs_ref_);
  for (std::size_t p = 0; p < np; ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    bx_[p] = box_.dx(ref_.x[a], ref_.x[b]);
    by_[p] = box_.dy(ref_.y[a], ref_.y[b]);
    const ContactGeometry geo = contact_geometry(bx_[p], by_[p], ref_.radius[a], ref_.radius[b]);
    r_[p] = geo.r;
    inv_r_[p] = 1.0 / geo.r;
    wref_[p] = geo.w;
    inv_reff_[p] = 1.0 / geo.reff;
    if (geo.w > 0.0) {
      inv_w_[p] = 1.0 / geo.w;
      fnref_[p] = law_.normal_force(geo.w, geo.reff);
      ktref_[p] = law_.tangential_stiffness(geo.w, geo.reff);
    }
    in_network_[p] = fnref_[p] > 0.0 && (dropped_.empty() || (!dropped_[a] && !dropped_[b]));
  }
  ux_built_ = ux;
  uy_built_ = uy;
}

PairSet ResponseEngine::pair_set() const { return {nl_.i.data(), nl_.j.data(), ref_.radius.data(), ref_.mass.data()}; }

ReferencePairs ResponseEngine::reference_pairs() const {
  return {bx_.data(),     by_.data(),    r_.data(),     inv_r_.data(), wref_.data(),
          inv_w_.data(),  fnref_.data(), ktref_.data(), inv_reff_.data(), ftref_.data()};
}

void ResponseEngine::set_reference_springs(const std::vector<TangentialSpring>& springs) {
  if (!opt_.friction) throw InputError("the packing's tangential springs need friction on in the run (run.friction > 0)");
  springs_ref_ = springs;
  ftref_ = springs_on(nl_, springs_ref_);
  ref_net_ = contact_network(ref_, box_, law_, ref_net_.pairs, &springs_ref_);
  compute_forces();
}

template <bool Friction, bool Dashpot, bool Count>
ResponseContact<Friction, Dashpot, Count> ResponseEngine::nonlinear_contact(double slip_dt) const {
  return {pair_set(), reference_pairs(), ux.data(), uy.data(), vx.data(), vy.data(), omega.data(), nl_.ft.data(),
          law_, opt_.normal_dashpot, slip_dt, nonlinear_floor_};
}

// The scatter of the response's pair results to the per-pair arrays; with `commit` the
// tangential forces are the committed springs.
template <bool Friction>
auto ResponseEngine::pair_sink(bool commit) {
  double* spring = commit ? nl_.ft.data() : nullptr;
  return [this, spring](int p, const ContactForce& c) {
    dfx_[p] = c.fx;
    dfy_[p] = c.fy;
    dfn_[p] = c.fn;
    if constexpr (Friction) {
      tqa_[p] = c.tqa;
      tqb_[p] = c.tqb;
      // A committed force is the spring itself: stored once (tangential_force()).
      if (spring)
        spring[p] = c.ft;
      else
        ft_[p] = c.ft;
    }
  };
}

// The pair loop and the force sum per grain (with the closing half-kick when stepping) in one
// parallel region. With `commit` the tangential springs advanced over this drift are committed
// in the same pass (an open contact drops its history).
template <bool Friction, class Eval>
void ResponseEngine::forces(const Eval& eval, bool commit, bool kick, double pulse) {
  ft_committed_ = Friction && commit;
  typename Eval::Tally tally;
#pragma omp parallel
  {
    pair_loop(static_cast<int>(nl_.size()), eval, pair_sink<Friction>(commit), tally);
    if (kick)
      accumulate<Friction, true>(pulse);
    else
      accumulate<Friction, false>(pulse);
  }
  count_nonlinear(tally);
}

template <class Tally>
void ResponseEngine::count_nonlinear(const Tally& tally) {
  if constexpr (std::is_same_v<Tally, NonlinearTally>) nonlinear_.merge(tally);
}

// This thread's share of the pair loop with the scatter to the per-pair arrays, counted into its
// own `local` tally: called by every thread of a region, no barrier.
template <bool Friction, class Eval>
void ResponseEngine::pair_pass(const Eval& eval, bool commit, typename Eval::Tally& local) {
  pair_share(static_cast<int>(nl_.size()), eval, pair_sink<Friction>(commit), local);
}

// Response force per grain, summed over its pairs in a fixed order (deterministic for any thread
// count), plus the point force and the external load times `pulse` [1]; with Kick the closing half-kick and damping of the step follow
// for the same grain. A share of the grains (grain_share) in a parallel region, without a
// barrier: the next opening kick_drift of a grain is the same thread's (the same share).
template <bool Rotation, bool Kick>
void ResponseEngine::accumulate(double pulse) {
  const int n = static_cast<int>(ref_.size());
  const double dt = opt_.dt;
  const double damp = std::exp(-0.5 * opt_.damping * dt);
  const double damp_r = std::exp(-0.5 * opt_.damping_rot * dt);
  const int* first = nl_.adj_first.data();
  const int* pair = nl_.adj_pair.data();
  const int* pfirst = nl_.first.data();
  const GrainShare share = grain_share(n);
  for (int a = share.lo; a < share.hi; ++a) {
    double sx, sy, tq;
    grain_sum<Rotation>(first, pair, pfirst, a, dfx_.data(), dfy_.data(), tqa_.data(), tqb_.data(), sx, sy, tq);
    if (a == force_.grain) {
      sx += force_.fx;
      sy += force_.fy;
    }
    if (!load_fx_.empty() && (load_fx_[a] != 0.0 || load_fy_[a] != 0.0)) {
      const double lx = pulse * load_fx_[a], ly = pulse * load_fy_[a];  // [N]
      sx += lx;
      sy += ly;
      if (Kick && !pulse_.step()) {
        // This grain's share of the work over the step just taken, ∫ f · du by the trapezoid.
        load_work_[a] += 0.5 * ((load_last_fx_[a] + lx) * (ux[a] - load_last_ux_[a]) +
                                (load_last_fy_[a] + ly) * (uy[a] - load_last_uy_[a]));
        load_last_fx_[a] = lx, load_last_fy_[a] = ly, load_last_ux_[a] = ux[a], load_last_uy_[a] = uy[a];
      }
    }
    fx[a] = sx;
    fy[a] = sy;
    torque[a] = tq;
    if constexpr (Kick) {
      if (ref_.is_wall[a]) continue;
      const double im = inv_mass_[a];
      vx[a] = (vx[a] + 0.5 * dt * sx * im) * damp;
      vy[a] = (vy[a] + 0.5 * dt * sy * im) * damp;
      if constexpr (Rotation) omega[a] = (omega[a] + 0.5 * dt * tq * inv_inertia_[a]) * damp_r;
    }
  }
}

template <bool Linear, bool Friction, bool Dashpot, bool Count>
auto ResponseEngine::kernel_contact(double slip_dt) const {
  if constexpr (Linear)
    return LinearResponseContact<Friction>{pair_set(), reference_pairs(), in_network_.data(), ux.data(),
                                           uy.data(), theta.data(), law_};
  else
    return nonlinear_contact<Friction, Dashpot, Count>(slip_dt);
}

template <bool Linear, bool Friction, bool Dashpot, bool Count>
void ResponseEngine::evaluate_kernel(double slip_dt, bool commit, bool kick) {
  // The linear forces have no springs to commit. Kicking, the forces are for the end of the step.
  forces<Friction>(kernel_contact<Linear, Friction, Dashpot, Count>(slip_dt), commit && !Linear, kick,
                   pulse_.at(kick ? time_ + opt_.dt : time_));
}

void ResponseEngine::choose_kernels() {
  // Nonlinear: by friction, dashpot and count; linear (first order over the static network): by
  // friction alone, since it neither damps nor counts.
  const bool f = opt_.friction, d = opt_.normal_dashpot > 0.0, c = count_nonlinear_;
  if (linear_) {
    evaluate_ = pick_kernel([](auto fr) { return &ResponseEngine::evaluate_kernel<true, fr(), false, false>; }, f);
    step_ = pick_kernel([](auto fr) { return &ResponseEngine::step_kernel<true, fr(), false, false>; }, f);
  } else {
    evaluate_ = pick_kernel(
        [](auto fr, auto dp, auto ct) { return &ResponseEngine::evaluate_kernel<false, fr(), dp(), ct()>; }, f, d, c);
    step_ = pick_kernel([](auto fr, auto dp, auto ct) { return &ResponseEngine::step_kernel<false, fr(), dp(), ct()>; },
                        f, d, c);
  }
}

void ResponseEngine::compute_forces() { (this->*evaluate_)(0.0, false, false); }

void ResponseEngine::step(long count) {
  if (count > 0) (this->*step_)(count);
}

void ResponseEngine::part_kick_drift() {
  set_inverse_masses();
#pragma omp parallel
  {
    if (opt_.friction)
      kick_drift<true>();
    else
      kick_drift<false>();
  }
}

void ResponseEngine::part_pair_forces() {
  ft_committed_ = false;
  auto run = [&](const auto& eval, auto friction) {
#pragma omp parallel
    {
      typename std::decay_t<decltype(eval)>::Tally local;
      pair_pass<decltype(friction)::value>(eval, false, local);
    }
  };
  if (opt_.friction)
    run(nonlinear_contact<true, false, false>(opt_.dt), std::true_type{});
  else
    run(nonlinear_contact<false, false, false>(opt_.dt), std::false_type{});
}

void ResponseEngine::set_inverse_masses() {
  // The kicks' divisions, once: the divider bounded kick + drift (~9 cycles a grain, two
  // divisions). The angular kick multiplies by 1/I instead of dividing by I: within an ulp of
  // the quotient.
  if (inv_mass_.size() == ref_.size()) return;
  inv_mass_.resize(ref_.size());
  inv_inertia_.resize(ref_.size());
  for (std::size_t a = 0; a < ref_.size(); ++a) {
    inv_mass_[a] = ref_.is_wall[a] ? 0.0 : 1.0 / ref_.mass[a];
    inv_inertia_[a] = ref_.is_wall[a] ? 0.0 : 1.0 / ref_.inertia[a];
  }
}

void ResponseEngine::part_accumulate() {
#pragma omp parallel
  {
    if (opt_.friction)
      accumulate<true, false>(pulse_.at(time_));
    else
      accumulate<false, false>(pulse_.at(time_));
  }
}

// Damp ½, kick ½, drift; returns the largest squared displacement since the pair list's build
// over this thread's grains [m²]. A share of the grains (grain_share) in a parallel region,
// without a barrier. Branch-free, so it vectorises: a wall grain has 1/m = 1/I = 0 here and
// starts at rest, so it stays at u = 0.
template <bool Rotation>
double ResponseEngine::kick_drift() {
  const double dt = opt_.dt;
  const double damp = std::exp(-0.5 * opt_.damping * dt);
  const double damp_r = std::exp(-0.5 * opt_.damping_rot * dt);
  const GrainShare share = grain_share(static_cast<int>(ref_.size()));
  double* __restrict vx_ = vx.data();
  double* __restrict vy_ = vy.data();
  double* __restrict ux_ = ux.data();
  double* __restrict uy_ = uy.data();
  double* __restrict om = omega.data();
  double* __restrict th = theta.data();
  const double* __restrict fx_ = fx.data();
  const double* __restrict fy_ = fy.data();
  const double* __restrict tq = torque.data();
  const double* __restrict im = inv_mass_.data();
  const double* __restrict ii = inv_inertia_.data();
  const double* __restrict xb = ux_built_.data();
  const double* __restrict yb = uy_built_.data();
  double umax2 = 0.0;
#pragma omp simd reduction(max : umax2)
  for (int a = share.lo; a < share.hi; ++a) {
    vx_[a] = vx_[a] * damp + 0.5 * dt * fx_[a] * im[a];
    vy_[a] = vy_[a] * damp + 0.5 * dt * fy_[a] * im[a];
    ux_[a] += dt * vx_[a];
    uy_[a] += dt * vy_[a];
    if constexpr (Rotation) {
      om[a] = om[a] * damp_r + 0.5 * dt * tq[a] * ii[a];
      th[a] += dt * om[a];
    }
    const double ddx = ux_[a] - xb[a], ddy = uy_[a] - yb[a];
    umax2 = std::max(umax2, ddx * ddx + ddy * ddy);
  }
  return umax2;
}

template <bool Linear, bool Friction, bool Dashpot, bool Count>
void ResponseEngine::step_kernel(long count) {
  // Splitting: damp ½, kick ½, drift | forces, kick ½, damp ½ (symmetric; exact for the damping).
  // The half-step velocities times dt are the slip over the drift: the springs advance and are
  // committed. The steps run in one team of threads with two barriers each: after the drift
  // (every thread then takes the same largest displacement from the per-thread maxima) and after
  // the pair loop; the force sum and closing kick of a grain and its next opening kick are the
  // same thread's. When a grain has moved by half the skin the team stops after that drift: the
  // pair list is rebuilt (serially, as the list's own parallel build wants) and the step finished
  // as a single one; then a new team goes on.
  const double limit = 0.25 * opt_.skin * opt_.skin;  // [m²]
  const bool commit = Friction && !Linear;
  ft_committed_ = commit;
  set_inverse_masses();
  struct alignas(64) Max {
    double m2;  // [m²]
  };
  std::vector<Max> umax(static_cast<std::size_t>(omp_get_max_threads()));
  for (long done = 0; done < count;) {
    const auto eval = kernel_contact<Linear, Friction, Dashpot, Count>(opt_.dt);
    typename std::decay_t<decltype(eval)>::Tally tally;
    long taken = 0;  // whole steps the team took
#pragma omp parallel
    {
      typename std::decay_t<decltype(eval)>::Tally local{};
      const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
      long k = done;
      for (; k < count; ++k) {
        umax[tid].m2 = kick_drift<Friction>();
#pragma omp barrier
        double m2 = 0.0;
        for (int t = 0; t < nt; ++t) m2 = std::max(m2, umax[t].m2);
        if (m2 > limit) break;  // every thread, at the same k
        pair_pass<Friction>(eval, commit, local);
#pragma omp barrier
        accumulate<Friction, true>(pulse_.at(time_ + static_cast<double>(k - done + 1) * opt_.dt));
      }
      merge_tally(tally, local);
      if (tid == 0) taken = k - done;
    }
    count_nonlinear(tally);
    for (long k = 0; k < taken; ++k) {
      ++steps_;
      time_ += opt_.dt;
    }
    done += taken;
    if (done == count) break;
    rebuild();
    evaluate_kernel<Linear, Friction, Dashpot, Count>(opt_.dt, commit, true);
    ++steps_;
    time_ += opt_.dt;
    ++done;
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
  for (std::size_t p = 0; p < nl_.size(); ++p)
    in_network_[p] = fnref_[p] > 0.0 && !dropped_[nl_.i[p]] && !dropped_[nl_.j[p]];
  linear_ = true;
  choose_kernels();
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
      const double w = contact_geometry(bx_[p] + ux[b] - ux[a], by_[p] + uy[b] - uy[a], ref_.radius[a], ref_.radius[b]).w;
      if (fnref_[p] == 0.0 && w > 0.0) ++v.closed;
      continue;
    }
    const double fn = fnref_[p] + dfn_[p];
    if (fnref_[p] > 0.0 && fn <= 0.0) ++v.opened;
    if (opt_.friction && fnref_[p] > 0.0 && fn > 0.0 && std::abs(ftref_[p] + tangential_force()[p]) > law_.mu() * fn) ++v.sliding;
  }
  return v;
}

double ResponseEngine::kinetic_energy() const {
  // Called every probe sample, between the teams of steps: each thread sums its share of the
  // grains and the shares are added in thread order, so a thread count gives the same bits (one
  // thread: the serial sum's).
  const int n = static_cast<int>(ref_.size());
  struct alignas(64) Part {
    double e = 0.0;  // [J]
  };
  std::vector<Part> part(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    const GrainShare share = grain_share(n);
    double e = 0.0;
    for (int a = share.lo; a < share.hi; ++a) {
      if (ref_.is_wall[a]) continue;
      e += 0.5 * ref_.mass[a] * (vx[a] * vx[a] + vy[a] * vy[a]) + 0.5 * ref_.inertia[a] * omega[a] * omega[a];
    }
    part[static_cast<std::size_t>(omp_get_thread_num())].e = e;
  }
  double e = 0.0;
  for (const Part& p : part) e += p.e;
  return e;
}

double ResponseEngine::max_residual_force() const {
  // A maximum: the same bits in any order, so a plain parallel reduction.
  const int n = static_cast<int>(ref_.size());
  double m2 = 0.0;  // [N²] response forces are far from over- and underflow when squared
#pragma omp parallel for schedule(static) reduction(max : m2)
  for (int a = 0; a < n; ++a)
    if (!ref_.is_wall[a]) m2 = std::max(m2, fx[a] * fx[a] + fy[a] * fy[a]);
  return std::sqrt(m2);
}

void ResponseEngine::set_external_load(const ExternalLoad& load, const Pulse& pulse) {
  const std::size_t n = ref_.size();
  load_fx_.assign(n, 0.0);
  load_fy_.assign(n, 0.0);
  for (std::size_t i = 0; i < load.grain.size(); ++i) {
    load_fx_.at(static_cast<std::size_t>(load.grain[i])) += load.fx[i];
    load_fy_.at(static_cast<std::size_t>(load.grain[i])) += load.fy[i];
  }
  pulse_ = pulse;
  load_work_.assign(n, 0.0);
  load_last_ux_ = ux;
  load_last_uy_ = uy;
  load_last_fx_.resize(n);
  load_last_fy_.resize(n);
  const double p = pulse_.at(time_);
  for (std::size_t a = 0; a < n; ++a) load_last_fx_[a] = p * load_fx_[a], load_last_fy_[a] = p * load_fy_[a];
  compute_forces();
}

double ResponseEngine::work_done() const {
  double w = force_.grain < 0 ? 0.0 : force_.fx * ux[force_.grain] + force_.fy * uy[force_.grain];
  if (pulse_.step())
    for (std::size_t a = 0; a < load_fx_.size(); ++a) w += load_fx_[a] * ux[a] + load_fy_[a] * uy[a];
  else
    for (double e : load_work_) w += e;
  return w;
}

double ResponseEngine::max_overlap_ratio() const {
  // Called every probe sample: one square root per pair and no division.
  const int np = static_cast<int>(nl_.size());
  double m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m)
  for (int p = 0; p < np; ++p) {
    const int a = nl_.i[p], b = nl_.j[p];
    const double nbx = bx_[p] + ux[b] - ux[a], nby = by_[p] + uy[b] - uy[a];
    const double w = half_overlap(std::sqrt(nbx * nbx + nby * nby), ref_.radius[a], ref_.radius[b]);
    m = std::max(m, w * inv_reff_[p]);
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
  for (std::size_t p = 0; p < nl_.size(); ++p) add_dyad_change(p, out);
}

void ResponseEngine::dyad_changes(std::vector<DyadChange>& out, const std::vector<int>& grains) const {
  out.clear();
  // A grain's pairs as i are contiguous in the list (CSR by i), so increasing grains give the
  // pairs in the list's order.
  for (int a : grains)
    for (int p = nl_.first[a]; p < nl_.first[a + 1]; ++p) add_dyad_change(static_cast<std::size_t>(p), out);
}

void ResponseEngine::add_dyad_change(std::size_t p, std::vector<DyadChange>& out) const {
  if (fnref_[p] == 0.0 && dfx_[p] == 0.0 && dfy_[p] == 0.0) return;
  if (linear_ && !in_network(p)) return;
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
  s.dfx = dfx_, s.dfy = dfy_, s.tqa = tqa_, s.tqb = tqb_, s.dfn = dfn_, s.ft = tangential_force();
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
  ft_committed_ = false;
  steps_ = s.steps;
  time_ = s.time;
  nonlinear_ = s.nonlinear;
}

}  // namespace granwave

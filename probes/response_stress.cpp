#include "probes/response_stress.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/interrupt.h"

namespace granwave::probes {

namespace {
/// A dyad change placed on its segment: the displaced branch (s = 1), or the reference one (s = 0,
/// a linear response, whose changes are first order).
ContactDyad on_segment(const ResponseEngine& e, const DyadChange& c, double s) {
  const Grains& g = e.reference();
  const Box& box = e.box();
  const int a = c.a, b = c.b;
  return {box.wrap_x(g.x[a] + s * e.ux[a]), g.y[a] + s * e.uy[a], box.dx(g.x[a], g.x[b]) + s * (e.ux[b] - e.ux[a]),
          box.dy(g.y[a], g.y[b]) + s * (e.uy[b] - e.uy[a]), c.txx, c.tyy, c.txy};
}

/// A reference dyad on its segment displaced by factor·u.
ContactDyad displace(const ContactDyad& r, std::pair<int, int> ends, const ResponseEngine& e, double factor) {
  const auto [a, b] = ends;
  ContactDyad d = r;
  d.xa = e.box().wrap_x(r.xa + factor * e.ux[a]);
  d.ya += factor * e.uy[a];
  d.bx += factor * (e.ux[b] - e.ux[a]);
  d.by += factor * (e.uy[b] - e.uy[a]);
  return d;
}

/// Largest |u| over the grains [m].
double max_displacement(const ResponseEngine& e) {
  double u2 = 0.0;
  for (std::size_t a = 0; a < e.ux.size(); ++a) u2 = std::max(u2, e.ux[a] * e.ux[a] + e.uy[a] * e.uy[a]);
  return std::sqrt(u2);
}

/// The displacement factor at which the convective part is evaluated, and 1/it to scale it back.
/// The part is computed by difference of clipped segment lengths, which keeps only ~ε·l/u of its
/// digits at a displacement u: for a largest displacement below 1e-6 l it is evaluated as the
/// directional derivative along u, by the difference over a fixed step of 1e-6 l (keeping ~1e-10,
/// whatever the force; its second-order error is ~1e-6 of this part, itself ~p/k ~ 1e-3 of the
/// response), above that at u itself. A linear response always takes the derivative, so the
/// part is exactly proportional to u. So a displaced reference segment moves by at most
/// max(|u|, 1e-6 l) at either end.
double convective_factor(bool linear, double umax, double cell) {
  if (umax == 0.0) return 0.0;
  const double derivative = 1e-6 * cell / umax;
  return linear ? derivative : std::max(1.0, derivative);
}
}  // namespace

std::vector<ContactDyad> change_dyads(const ResponseEngine& e) {
  std::vector<DyadChange> ch;
  e.dyad_changes(ch);
  // A linear response places its (first-order) dyad changes on the reference segments.
  const double s = e.linear() ? 0.0 : 1.0;
  std::vector<ContactDyad> out(ch.size());
  for (std::size_t k = 0; k < ch.size(); ++k) out[k] = on_segment(e, ch[k], s);
  return out;
}

namespace {
/// f_ref⊗b_ref of every contact of the engine's reference network on its reference segment, its
/// grains (a, b) and its normal force f_ref [N].
std::vector<ContactDyad> reference_contacts(const ResponseEngine& e, std::vector<std::pair<int, int>>& ends,
                                            std::vector<double>& forces) {
  const Grains& g = e.reference();
  const Box& box = e.box();
  const NeighborList& nl = e.reference_network().pairs;
  std::vector<ContactDyad> out;
  ends.clear();
  forces.clear();
  for (std::size_t p = 0; p < nl.size(); ++p) {
    const int a = nl.i[p], b = nl.j[p];
    const double bx = box.dx(g.x[a], g.x[b]), by = box.dy(g.y[a], g.y[b]);
    const double r = std::hypot(bx, by);
    const double w = half_overlap(r, g.radius[a], g.radius[b]);
    if (w <= 0.0) continue;
    const double fn = e.law().normal_force(w, effective_radius(g.radius[a], g.radius[b]));
    const double fx = fn * bx / r, fy = fn * by / r;
    out.push_back({g.x[a], g.y[a], bx, by, fx * bx, fy * by, 0.5 * (fx * by + fy * bx)});
    ends.emplace_back(a, b);
    forces.push_back(fn);
  }
  return out;
}
}  // namespace

std::vector<ContactDyad> reference_dyads(const ResponseEngine& e, bool displaced) {
  std::vector<std::pair<int, int>> ends;
  std::vector<double> forces;
  std::vector<ContactDyad> out = reference_contacts(e, ends, forces);
  if (displaced)
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = displace(out[k], ends[k], e, 1.0);
  return out;
}

ResponseStress::ResponseStress(const CellGrid& grid, const std::vector<Probe>& probes, const ResponseEngine& e)
    : grid_(grid) {
  // Computed once: the reference contacts, their dyads, and their coarse-grained field.
  ref_ = reference_contacts(e, ends_, ref_fn_);
  ref_field_ = StressField::zeros(grid_);
  // In chunks, polling the interrupt flag between them (a large packing or a fine grid makes this
  // long); each cell still sums its contacts in order: the same bits as in one call.
  const int slow_ms = test_slow_loop_ms("reference_stress");
  const std::size_t chunk = slow_ms > 0 ? 1 : 4096;
  for (std::size_t k = 0; k < ref_.size(); k += chunk) {
    throw_if_interrupted();
    test_sleep_ms(slow_ms);
    accumulate_stress(grid_, ref_.data() + k, std::min(chunk, ref_.size() - k), ref_field_);
  }
  if (!probes.empty()) {
    sampler_ = std::make_unique<ProbeSampler>(grid_, probes);
    ref_probes_ = sampler_->sample(ref_.data(), ref_.size());
    sums_.assign(sampler_->cell_count(), Stress{});
    // The neighbourhood is found again only when some grain has moved a skin from where it was
    // found: never for the paper's tiny forces, rarely (about as often as the engine rebuilds its
    // pair list) for large ones.
    margin_ = e.neighbors().skin;
    find_near(e);
  }
}

void ResponseStress::find_near(const ResponseEngine& e) {
  const Grains& g = e.reference();
  const double l = grid_.cell;
  near_ux_ = e.ux;
  near_uy_ = e.uy;
  auto moved = [&](int a) { return std::sqrt(e.ux[a] * e.ux[a] + e.uy[a] * e.uy[a]) + margin_; };
  // A displaced reference segment has moved by at most max(|u|, 1e-6 l) at either end (see
  // convective_factor), and |u| is at most |u now| + margin_ while this set is used.
  near_ref_.clear();
  for (std::size_t k = 0; k < ref_.size(); ++k) {
    const auto [a, b] = ends_[k];
    const double shift = std::max(moved(a), moved(b)) + 1e-6 * l;
    if (sampler_->box_touches(ref_[k].xa, ref_[k].ya, ref_[k].bx, ref_[k].by, shift)) near_ref_.push_back(k);
  }
  // A changed pair (a, b) of the engine's list is walked from grain a, displaced by at most
  // |u_a| (not at all for a linear response), along a branch no longer than 2 R_max + 2 skin: the
  // list holds pairs closer than R_a + R_b + skin when built, and rebuilds before any grain has
  // moved skin/2 since. Keyed by grain, not by pair, so a rebuild (which renumbers the pairs)
  // does not invalidate the set; only displacements do.
  const double reach = 2.0 * *std::max_element(g.radius.begin(), g.radius.end()) + 2.0 * e.neighbors().skin;
  near_grain_.clear();
  for (std::size_t a = 0; a < g.size(); ++a)
    if (sampler_->box_touches(g.x[a], g.y[a], 0.0, 0.0, reach + moved(static_cast<int>(a))))
      near_grain_.push_back(static_cast<int>(a));
}

std::vector<ContactDyad> ResponseStress::displaced(const ResponseEngine& e, double factor) const {
  std::vector<ContactDyad> out(ref_.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = displace(ref_[k], ends_[k], e, factor);
  return out;
}

StressField ResponseStress::field(const ResponseEngine& e) const {
  const auto ch = change_dyads(e);
  const double factor = convective_factor(e.linear(), max_displacement(e), grid_.cell);
  StressField out = StressField::zeros(grid_);
  if (factor > 0.0) {
    const auto moved = displaced(e, factor);
    accumulate_stress(grid_, moved.data(), moved.size(), out);
    // Convective part by difference, then the precise dyad changes on top.
    for (std::size_t k = 0; k < out.xx.size(); ++k) {
      out.xx[k] = (out.xx[k] - ref_field_.xx[k]) / factor;
      out.yy[k] = (out.yy[k] - ref_field_.yy[k]) / factor;
      out.xy[k] = (out.xy[k] - ref_field_.xy[k]) / factor;
    }
  }
  accumulate_stress(grid_, ch.data(), ch.size(), out);
  return out;
}

const std::vector<Stress>& ResponseStress::probes(const ResponseEngine& e) {
  out_.clear();
  if (!sampler_) return out_;
  // One pass over the grains: the largest displacement, for the convective factor, and the
  // largest since the neighbourhood was found.
  double u2 = 0.0, moved2 = 0.0;
  for (std::size_t a = 0; a < e.ux.size(); ++a) {
    const double ux = e.ux[a], uy = e.uy[a], dx = ux - near_ux_[a], dy = uy - near_uy_[a];
    u2 = std::max(u2, ux * ux + uy * uy);
    moved2 = std::max(moved2, dx * dx + dy * dy);
  }
  if (moved2 > margin_ * margin_) find_near(e);
  const double factor = convective_factor(e.linear(), std::sqrt(u2), grid_.cell);
  // Only the changed pairs of a grain near a probe are walked (the engine visits no other pair).
  // The sampler would skip the others (their boxes touch no probe cell), so the sums are the same.
  e.dyad_changes(changes_, near_grain_);
  const double s = e.linear() ? 0.0 : 1.0;
  near_changes_.clear();
  for (const DyadChange& c : changes_) near_changes_.push_back(on_segment(e, c, s));
  std::fill(sums_.begin(), sums_.end(), Stress{});
  sampler_->accumulate(near_changes_.data(), near_changes_.size(), sums_);
  sampler_->probe_means(sums_, change_);
  moved_.clear();
  if (factor == 0.0) {
    out_ = change_;
    return out_;
  }
  for (std::size_t k : near_ref_) moved_.push_back(displace(ref_[k], ends_[k], e, factor));
  std::fill(sums_.begin(), sums_.end(), Stress{});
  sampler_->accumulate(moved_.data(), moved_.size(), sums_);
  sampler_->probe_means(sums_, out_);
  for (std::size_t k = 0; k < out_.size(); ++k) {
    out_[k].xx = (out_[k].xx - ref_probes_[k].xx) / factor + change_[k].xx;
    out_[k].yy = (out_[k].yy - ref_probes_[k].yy) / factor + change_[k].yy;
    out_[k].xy = (out_[k].xy - ref_probes_[k].xy) / factor + change_[k].xy;
  }
  return out_;
}

}  // namespace granwave::probes

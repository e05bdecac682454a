#include "probes/response_stress.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace granwave::probes {

std::vector<ContactDyad> change_dyads(const ResponseEngine& e) {
  std::vector<DyadChange> ch;
  e.dyad_changes(ch);
  const Grains& g = e.reference();
  const Box& box = e.box();
  // A linear response places its (first-order) dyad changes on the reference segments.
  const double s = e.linear() ? 0.0 : 1.0;
  std::vector<ContactDyad> out(ch.size());
  for (std::size_t k = 0; k < ch.size(); ++k) {
    const int a = ch[k].a, b = ch[k].b;
    out[k] = {box.wrap_x(g.x[a] + s * e.ux[a]), g.y[a] + s * e.uy[a], box.dx(g.x[a], g.x[b]) + s * (e.ux[b] - e.ux[a]),
              box.dy(g.y[a], g.y[b]) + s * (e.uy[b] - e.uy[a]), ch[k].txx, ch[k].tyy, ch[k].txy};
  }
  return out;
}

namespace {
/// The displacement factor at which the convective part is evaluated, and 1/it to scale it back.
/// The part is computed by difference of clipped segment lengths, which keeps only ~ε·l/u of its
/// digits at a displacement u: for a largest displacement below 1e-6 l it is evaluated as the
/// directional derivative along u, by the difference over a fixed step of 1e-6 l (keeping ~1e-10,
/// whatever the force; its second-order error is ~1e-6 of this part, itself ~p/k ~ 1e-3 of the
/// response), above that at u itself. A linear response always takes the derivative, so the
/// part is exactly proportional to u.
double convective_factor(const ResponseEngine& e, double cell) {
  double umax = 0.0;
  for (std::size_t a = 0; a < e.ux.size(); ++a) umax = std::max(umax, std::hypot(e.ux[a], e.uy[a]));
  if (umax == 0.0) return 0.0;
  const double derivative = 1e-6 * cell / umax;
  return e.linear() ? derivative : std::max(1.0, derivative);
}
}  // namespace

std::vector<ContactDyad> reference_dyads(const ResponseEngine& e, bool displaced) {
  const Grains& g = e.reference();
  const Box& box = e.box();
  const auto& nl = e.neighbors();
  std::vector<ContactDyad> out;
  for (std::size_t p = 0; p < nl.size(); ++p) {
    const int a = nl.i[p], b = nl.j[p];
    const double bx = box.dx(g.x[a], g.x[b]), by = box.dy(g.y[a], g.y[b]);
    const double r = std::hypot(bx, by);
    const double w = 0.5 * (g.radius[a] + g.radius[b] - r);
    if (w <= 0.0) continue;
    const double fn = e.law().normal_force(w, 2.0 * g.radius[a] * g.radius[b] / (g.radius[a] + g.radius[b]));
    const double fx = fn * bx / r, fy = fn * by / r;
    ContactDyad d{g.x[a], g.y[a], bx, by, fx * bx, fy * by, 0.5 * (fx * by + fy * bx)};
    if (displaced) {
      d.xa = box.wrap_x(g.x[a] + e.ux[a]);
      d.ya = g.y[a] + e.uy[a];
      d.bx = bx + (e.ux[b] - e.ux[a]);
      d.by = by + (e.uy[b] - e.uy[a]);
    }
    out.push_back(d);
  }
  return out;
}

ResponseStress::ResponseStress(const CellGrid& grid, const std::vector<Probe>& probes, const ResponseEngine& e)
    : grid_(grid) {
  // Computed once: the reference contacts, their dyads, and their coarse-grained field.
  const Grains& g = e.reference();
  const auto& nl = e.neighbors();
  for (std::size_t p = 0; p < nl.size(); ++p) {
    const int a = nl.i[p], b = nl.j[p];
    const double r = std::hypot(e.box().dx(g.x[a], g.x[b]), e.box().dy(g.y[a], g.y[b]));
    if (0.5 * (g.radius[a] + g.radius[b] - r) > 0.0) ends_.emplace_back(a, b);
  }
  ref_ = reference_dyads(e, false);
  ref_field_ = StressField::zeros(grid_);
  accumulate_stress(grid_, ref_.data(), ref_.size(), ref_field_);
  if (!probes.empty()) {
    sampler_ = std::make_unique<ProbeSampler>(grid_, probes);
    ref_probes_ = sampler_->sample(ref_.data(), ref_.size());
  }
}

std::vector<ContactDyad> ResponseStress::displaced(const ResponseEngine& e, double factor) const {
  std::vector<ContactDyad> out = ref_;
  const Box& box = e.box();
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto [a, b] = ends_[k];
    out[k].xa = box.wrap_x(out[k].xa + factor * e.ux[a]);
    out[k].ya += factor * e.uy[a];
    out[k].bx += factor * (e.ux[b] - e.ux[a]);
    out[k].by += factor * (e.uy[b] - e.uy[a]);
  }
  return out;
}

StressField ResponseStress::field(const ResponseEngine& e) const {
  const auto ch = change_dyads(e);
  const double factor = convective_factor(e, grid_.cell);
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

std::vector<Stress> ResponseStress::probes(const ResponseEngine& e) const {
  if (!sampler_) return {};
  const auto ch = change_dyads(e);
  const double factor = convective_factor(e, grid_.cell);
  const auto d = sampler_->sample(ch.data(), ch.size());
  if (factor == 0.0) return d;
  const auto moved = displaced(e, factor);
  auto s = sampler_->sample(moved.data(), moved.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].xx = (s[k].xx - ref_probes_[k].xx) / factor + d[k].xx;
    s[k].yy = (s[k].yy - ref_probes_[k].yy) / factor + d[k].yy;
    s[k].xy = (s[k].xy - ref_probes_[k].xy) / factor + d[k].xy;
  }
  return s;
}

}  // namespace granwave::probes

#include "render/force_chains.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "render/canvas.h"
#include "render/color_bar.h"
#include "render/font.h"
#include "render/frame_layout.h"
#include "render/ticks.h"
#include "core/errors.h"

namespace granwave::render {

namespace {

// Three significant digits, compact: 1.23e-3, 0.5, 1500.
std::string sig3(double v) { return format_compact(v, std::abs(v) * 5e-3); }

struct Geometry {
  WorldRect world;
  double mean_radius = 0.0;  // [m]
};

Geometry packing_geometry(const Packing2D& p) {
  const std::size_t n = p.x.size();
  if (p.y.size() != n || p.radius.size() != n)
    throw InputError("packing: x, y and radius must have the same length (" +
                     std::to_string(p.x.size()) + ", " + std::to_string(p.y.size()) + ", " +
                     std::to_string(p.radius.size()) + ")");
  if (!p.is_wall.empty() && p.is_wall.size() != n)
    throw InputError("packing: is_wall has " + std::to_string(p.is_wall.size()) + " entries for " +
                     std::to_string(n) + " grains");
  if (p.periodic_x && !(p.lx > 0)) throw InputError("packing: periodic_x needs a box width lx > 0");
  Geometry g;
  bool have_box = p.lx > 0 && p.ly > 0;
  double x0 = have_box ? p.x0 : HUGE_VAL, x1 = have_box ? p.x0 + p.lx : -HUGE_VAL;
  double y0 = have_box ? p.y0 : HUGE_VAL, y1 = have_box ? p.y0 + p.ly : -HUGE_VAL;
  double rsum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(p.x[k]) || !std::isfinite(p.y[k]) || !(p.radius[k] > 0))
      throw InputError("packing: grain " + std::to_string(k) +
                       " has a non-finite position or a radius ≤ 0");
    x0 = std::min(x0, p.x[k] - p.radius[k]);
    x1 = std::max(x1, p.x[k] + p.radius[k]);
    y0 = std::min(y0, p.y[k] - p.radius[k]);
    y1 = std::max(y1, p.y[k] + p.radius[k]);
    rsum += p.radius[k];
  }
  if (n == 0 && !have_box) throw InputError("packing: no grains and no box");
  if (p.periodic_x) {
    // The periodic images fill the box exactly: clip at its edges.
    x0 = p.x0;
    x1 = p.x0 + p.lx;
  }
  g.world = WorldRect{x0, y0, x1, y1};
  g.mean_radius = n > 0 ? rsum / static_cast<double>(n) : std::min(x1 - x0, y1 - y0) / 100.0;
  return g;
}

void check_contact(std::size_t i, std::size_t j, std::size_t n, std::size_t k) {
  if (i >= n || j >= n)
    throw InputError("contact " + std::to_string(k) + " joins grains " + std::to_string(i) +
                     " and " + std::to_string(j) + " but the packing has " + std::to_string(n));
}

void draw_grains(Canvas& canvas, const Packing2D& p, Rgb grain, Rgb wall, Rgb outline) {
  const double s = canvas.view().scale();
  auto one = [&](double x, double y, double r, bool is_wall) {
    const double r_px = r * s;
    const double rim = r_px >= 1.5 ? std::clamp(0.1 * r_px, 0.5, 2.0) : 0.0;
    canvas.rimmed_disc(x, y, r, is_wall ? wall : grain, rim, outline);
  };
  for (std::size_t k = 0; k < p.x.size(); ++k) {
    const bool w = !p.is_wall.empty() && p.is_wall[k] != 0;
    one(p.x[k], p.y[k], p.radius[k], w);
    if (p.periodic_x) {
      // A grain straddling a periodic edge shows up on the other side as well.
      if (p.x[k] - p.radius[k] < p.x0) one(p.x[k] + p.lx, p.y[k], p.radius[k], w);
      if (p.x[k] + p.radius[k] > p.x0 + p.lx) one(p.x[k] - p.lx, p.y[k], p.radius[k], w);
    }
  }
}

struct Stroke {
  std::size_t i, j;
  double magnitude;  // sort key: drawn in increasing order
  double width_px;
  Rgb color;
};

void draw_strokes(Canvas& canvas, const Packing2D& p, std::vector<Stroke>& strokes) {
  std::stable_sort(strokes.begin(), strokes.end(),
                   [](const Stroke& a, const Stroke& b) { return a.magnitude < b.magnitude; });
  const double period = p.periodic_x ? p.lx : 0.0;
  for (const Stroke& s : strokes)
    canvas.segment(p.x[s.i], p.y[s.i], p.x[s.j], p.y[s.j], s.width_px, WidthUnit::pixels, s.color,
                   period, SegmentCap::round);
}

// Renders the plot part with OSMesa, then adds the colour bar and texts.
template <class DrawPlot>
Image compose(const Geometry& g, const ColorBar& bar, const std::string& header, const Marks& marks,
              Rgb background, int supersample, int width, int height, FrameLayout* layout_out,
              DrawPlot&& draw_plot) {
  Font& font = Font::shared();
  const FrameLayout layout = layout_frame(width, height, g.world, bar, font, !header.empty(),
                                          !bar.caption().empty(), marks.axes ? &*marks.axes : nullptr);
  if (layout_out) *layout_out = layout;
  Canvas& canvas = Canvas::reusable(width, height, supersample);
  canvas.clear(background);
  canvas.set_view(layout.view);
  draw_plot(canvas);
  draw_marks(canvas, marks, layout.font_px);
  Image image = canvas.read_pixels();
  annotate_marks(image, layout.view, marks, font, layout.font_px);
  draw_frame_annotations(image, layout, bar, font, header);
  return image;
}

}  // namespace

Image draw_force_chains(const Packing2D& p, const ChainStyle& style, int width, int height,
                        FrameLayout* layout) {
  const Geometry g = packing_geometry(p);
  const std::size_t n = p.x.size();
  std::vector<double> forces;
  double sum = 0.0;
  for (std::size_t k = 0; k < p.contacts.size(); ++k) {
    const Contact& c = p.contacts[k];
    check_contact(c.i, c.j, n, k);
    if (c.fn > 0 && std::isfinite(c.fn)) {
      forces.push_back(c.fn);
      sum += c.fn;
    }
  }
  const double mean = forces.empty() ? 1.0 : sum / static_cast<double>(forces.size());
  double hi = style.force_max > 0 ? style.force_max : symmetric_range(forces, style.percentile);
  if (!(hi > 0)) hi = 1.0;

  std::string caption;
  if (!forces.empty()) {
    caption = "\xE2\x9F\xA8" "f_{n}\xE2\x9F\xA9 = " + sig3(mean) + " N, width \xE2\x88\x9D f_{n}/\xE2\x9F\xA8" "f_{n}\xE2\x9F\xA9; colour 0 to " +
              (style.force_max > 0 ? std::string("fixed ") + sig3(hi) + " N"
                                   : sig3(hi) + " N (" + sig3(style.percentile) + "th percentile)");
  } else {
    caption = "no loaded contacts";
  }
  const ColorBar bar(style.colormap, 0.0, hi, style.title, caption);

  return compose(g, bar, style.header, style.marks, style.background, style.supersample, width, height, layout,
                 [&](Canvas& canvas) {
                   if (style.draw_grains)
                     draw_grains(canvas, p, style.grain, style.wall, style.outline);
                   const double r_px = g.mean_radius * canvas.view().scale();
                   const double w_max = std::max(style.max_width * r_px, style.min_width_px);
                   std::vector<Stroke> strokes;
                   strokes.reserve(p.contacts.size());
                   for (const Contact& c : p.contacts) {
                     if (!(c.fn > 0) || !std::isfinite(c.fn)) continue;
                     const double w = std::clamp(style.width_at_mean * r_px * c.fn / mean,
                                                 style.min_width_px, w_max);
                     strokes.push_back({c.i, c.j, c.fn, w, style.colormap.map(c.fn, 0.0, hi)});
                   }
                   draw_strokes(canvas, p, strokes);
                 });
}

Image draw_force_changes(const Packing2D& p, const std::vector<ContactChange>& changes,
                         const ChangeStyle& style, int width, int height, FrameLayout* layout) {
  const Geometry g = packing_geometry(p);
  const std::size_t n = p.x.size();
  if (style.forced_grain && *style.forced_grain >= n)
    throw InputError("forced grain " + std::to_string(*style.forced_grain) +
                     " is not in the packing of " + std::to_string(n) + " grains");
  std::vector<double> deltas;
  deltas.reserve(changes.size());
  for (std::size_t k = 0; k < changes.size(); ++k) {
    check_contact(changes[k].i, changes[k].j, n, k);
    deltas.push_back(changes[k].dfn);
  }
  const bool fixed = style.range > 0;
  double v = fixed ? style.range : symmetric_range(deltas, style.percentile);
  if (!(v > 0)) v = 1.0;
  const std::string caption =
      fixed ? "scale: fixed symmetric \xC2\xB1" + sig3(v) + style.unit + "; red compression, blue relief"
            : "scale: symmetric \xC2\xB1" + sig3(v) + style.unit + ", " + sig3(style.percentile) +
                  "th percentile of |" + style.symbol + "|; red compression, blue relief";
  const ColorBar bar(style.colormap, -v, v, style.title, caption);

  return compose(g, bar, style.header, style.marks, style.background, style.supersample, width, height, layout,
                 [&](Canvas& canvas) {
                   if (style.draw_grains)
                     draw_grains(canvas, p, style.grain, style.wall, style.outline);
                   if (style.forced_grain) {
                     // Under the chains, so that they stay continuous through it.
                     const std::size_t k = *style.forced_grain;
                     const double r = p.radius[k] * canvas.view().scale();
                     canvas.disc_outline(p.x[k], p.y[k], p.radius[k], std::clamp(0.2 * r, 1.5, 4.0),
                                         Rgb{0, 0, 0});
                   }
                   const double r_px = g.mean_radius * canvas.view().scale();
                   std::vector<Stroke> strokes;
                   strokes.reserve(changes.size());
                   for (const ContactChange& c : changes) {
                     if (!std::isfinite(c.dfn) || c.dfn == 0.0) continue;
                     const double a = std::abs(c.dfn);
                     // Beyond the range the colour saturates and so does the width.
                     const double w = std::max(style.width_at_range * r_px * std::min(a / v, 1.0),
                                               style.min_width_px);
                     strokes.push_back({c.i, c.j, a, w, style.colormap.map_symmetric(c.dfn, v)});
                   }
                   draw_strokes(canvas, p, strokes);
                 });
}

void draw_packing_underlay(Canvas& canvas, const Packing2D& p) {
  const Geometry g = packing_geometry(p);
  draw_grains(canvas, p, grey(235), grey(175), grey(200));
  double sum = 0.0;
  std::size_t loaded = 0;
  for (std::size_t k = 0; k < p.contacts.size(); ++k) {
    check_contact(p.contacts[k].i, p.contacts[k].j, p.x.size(), k);
    if (p.contacts[k].fn > 0 && std::isfinite(p.contacts[k].fn)) sum += p.contacts[k].fn, ++loaded;
  }
  const double mean = loaded ? sum / static_cast<double>(loaded) : 1.0;
  const double r_px = g.mean_radius * canvas.view().scale();
  std::vector<Stroke> strokes;
  for (const Contact& c : p.contacts) {
    if (!(c.fn > 0) || !std::isfinite(c.fn)) continue;
    const double w = std::clamp(0.25 * r_px * c.fn / mean, 1.0, std::max(r_px, 1.0));
    strokes.push_back({c.i, c.j, c.fn, w, grey(70)});
  }
  draw_strokes(canvas, p, strokes);
}

}  // namespace granwave::render

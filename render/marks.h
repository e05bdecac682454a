#pragma once
/// What a picture of a run shows besides its data: axes with ticks in a length unit measured
/// from the loaded grain, a scale bar, the point force as an arrow at the loaded grain, outlined
/// cells (the probes) and a circle at the wave front. World coordinates are metres.
#include <optional>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/font.h"
#include "render/image.h"
#include "render/rgb.h"
#include "render/view.h"

namespace granwave::render {

/// Axis scale: an axis value is (world − origin) / unit, e.g. millimetres from the force.
struct AxisScale {
  double origin_x = 0.0, origin_y = 0.0;  ///< [m] where both axes read 0
  double unit = 1e-3;                     ///< [m] one axis unit
  std::string unit_name = "mm";           ///< its name in the axis titles and the scale bar

  /// Ticks of the x and y axes over `world`, as axis values.
  std::vector<double> ticks_x(const WorldRect& world) const;
  std::vector<double> ticks_y(const WorldRect& world) const;
};

/// The point force: an arrow whose tip is the loaded grain's centre, pointing along the force.
struct ForceArrow {
  double x = 0.0, y = 0.0;    ///< [m] the loaded grain's centre
  double fx = 0.0, fy = -1.0; ///< direction of the force (any length > 0)
  std::string label;          ///< written at the tail, e.g. "f = 1e-7 N"
};

/// Overlays of a picture. Everything is optional; the defaults draw nothing.
struct Marks {
  std::optional<AxisScale> axes;    ///< ticks and titles left of and below the plot
  bool scale_bar = false;           ///< a bar of a round length (in axes' unit) inside the plot
  std::optional<ForceArrow> force;  ///< arrow at the loaded grain
  std::vector<WorldRect> cells;     ///< [m] outlined (the probe cells)
  std::optional<double> front_radius;  ///< [m] circle around the force (origin) at the front
  Rgb ink{0, 0, 0};                 ///< arrow, cell outlines, front
};

/// Colour of the outline drawn around Marks::cells.
constexpr Rgb cell_outline{20, 20, 20};

/// Room the axes need left of and below the plot [px].
struct AxisRoom {
  int left = 0, bottom = 0;
};
AxisRoom axis_room(const AxisScale& axes, const WorldRect& world, Font& font, int font_px);

/// The parts drawn with GL, after the data and before read_pixels: force arrow and front circle.
void draw_marks(Canvas& canvas, const Marks& marks, int font_px);
/// The parts drawn into the image: axes, scale bar, cell outlines, the arrow's label.
void annotate_marks(Image& image, const View& view, const Marks& marks, Font& font, int font_px,
                    Rgb text = Rgb{40, 40, 40});

/// The arrow's geometry in image pixels: tip and tail (for tests and labels).
struct ArrowPixels {
  double tip_x, tip_y, tail_x, tail_y;
};
ArrowPixels arrow_pixels(const View& view, const ForceArrow& arrow, int font_px);

/// "−2.5" for -2.5: tick labels with a true minus sign (U+2212).
std::string with_minus_sign(std::string label);

}  // namespace granwave::render

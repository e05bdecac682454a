#pragma once
/// Heat map of a coarse-grained field on its cell grid, with the diverging map over a
/// symmetric range the caller fixes (so the frames of a film share one scale), a time stamp,
/// a colour bar with units, masked cells (walls) in their own colour, the marks of marks.h,
/// and optionally the grains and force chains seen through the field.
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "render/cell_field.h"
#include "render/colormap.h"
#include "render/frame_layout.h"
#include "render/image.h"
#include "render/marks.h"
#include "render/packing2d.h"
#include "render/rgb.h"

namespace granwave::render {

/// Default colour of masked cells: a neutral grey, lighter than the NaN grey and far from every
/// colour of the diverging map (whose greys are near white).
constexpr Rgb mask_colour{200, 200, 200};

/// Look of a field heat map.
struct FieldStyle {
  Colormap colormap = Colormap::diverging();
  double range = 0.0;        ///< symmetric colour range ±range (field units); ≤ 0: percentile
  double percentile = 99.0;  ///< [%] of |value| of this field, used when range ≤ 0
  double time = std::numeric_limits<double>::quiet_NaN();  ///< [s] stamp "t = …" if finite
  std::string title = "\xCF\x83_{yy} response [N/m]";      ///< colour-bar title with units
  std::string units = "N/m";  ///< units of the range stated in the caption
  std::string caption;        ///< empty: states the scale (fixed, or percentile)
  std::string header;         ///< text after the time stamp on the header line
  Marks marks;                ///< axes, force arrow, probe cells, front
  Rgb mask = mask_colour;     ///< masked cells (not measurements)
  /// Grains and contacts drawn under the field, which is then laid over them with `opacity`;
  /// null: none. The caller keeps it alive while drawing.
  const Packing2D* underlay = nullptr;
  double opacity = 0.55;      ///< [1] of the field over the underlay
  Rgb background{255, 255, 255};
  int supersample = 1;  ///< cells are pixel-aligned enough; 2 smooths the marker
};

/// The field as nx × ny coloured cells, letterboxed with a colour bar; NaN cells are grey,
/// masked cells style.mask and left out of the percentile scale.
/// Throws InputError if values.size() ≠ nx·ny or the grid is empty. If `layout` is given it
/// receives where the plot, bar and texts went.
Image draw_field(const CellField& field, const FieldStyle& style, int width, int height,
                 FrameLayout* layout = nullptr);

/// The wave front: the distance [m] from (x, y) to the farthest centre of a measured (unmasked)
/// cell whose |value| reaches `level`; nullopt while no cell does.
std::optional<double> front_radius(const CellField& field, double x, double y, double level);

}  // namespace granwave::render

#pragma once
/// Force-chain pictures of a packing (the paper's Fig. 1 and the F_n detail of Fig. 3b):
/// grains as light discs, each contact as a segment between the two centres whose width
/// grows with the force, coloured by a colour map, with a colour bar and a caption.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "render/colormap.h"
#include "render/frame_layout.h"
#include "render/image.h"
#include "render/marks.h"
#include "render/packing2d.h"
#include "render/rgb.h"

namespace granwave::render {

/// Look of a force-chain picture (contacts coloured by the force they carry).
struct ChainStyle {
  /// Reversed viridis: weak contacts light and thin, strong chains dark and wide, so the
  /// chains stand out on the light grains as in the paper's Fig. 1.
  Colormap colormap = Colormap::viridis().reversed();
  double force_max = 0.0;       ///< [N] top of the colour range; ≤ 0: the `percentile` of fn
  double percentile = 99.0;     ///< [%] used when force_max ≤ 0
  double width_at_mean = 0.25;  ///< segment width at fn = ⟨fn⟩, in mean grain radii
  double max_width = 1.0;       ///< widest segment, in mean grain radii
  double min_width_px = 1.0;    ///< [px] narrowest segment, so weak contacts stay visible
  bool draw_grains = true;
  Rgb background{255, 255, 255};
  Rgb grain = grey(222);    ///< mobile grains
  Rgb wall = grey(160);     ///< frozen wall grains
  Rgb outline = grey(188);  ///< thin rim around every grain (when it is ≥ 3 px wide)
  std::string title = "normal force f_{n} [N]";
  std::string header;   ///< optional line above the plot
  Marks marks;          ///< axes, scale bar, force arrow
  int supersample = 2;  ///< linear oversampling for smooth edges (1..4)
};

/// Look of a force-change picture (contacts coloured by δf_n, compression red, relief blue).
struct ChangeStyle {
  Colormap colormap = Colormap::diverging();
  double range = 0.0;           ///< [unit] symmetric colour range ±range; ≤ 0: the percentile
  double percentile = 99.0;     ///< [%] of |δf_n| used when range ≤ 0
  double width_at_range = 1.0;  ///< segment width at |δf_n| = range, in mean grain radii
  double min_width_px = 1.0;    ///< [px]
  bool draw_grains = true;
  Rgb background{255, 255, 255};
  Rgb grain = grey(230);
  Rgb wall = grey(170);
  Rgb outline = grey(200);
  std::optional<std::size_t> forced_grain;  ///< grain the force is applied to: ringed in black
  std::string title =
      "force change \xCE\xB4"
      "f_{n} [N]";
  std::string unit = " N";      ///< of δf_n as given, after the numbers of the caption ("": per unit force)
  std::string symbol =
      "\xCE\xB4"
      "f_{n}";                    ///< the quantity as given, in the caption ("δf_{n}/f": per unit force)
  std::string header;
  Marks marks;
  int supersample = 2;
};

/// Force chains: every contact with fn > 0 drawn centre to centre, width ∝ fn/⟨fn⟩ (clamped
/// to [min_width_px, max_width]), colour from style.colormap over [0, force_max]; strongest
/// drawn last. Periodic x images are honoured. Throws InputError on inconsistent arrays or
/// contact indices out of range.
/// If `layout` is given it receives where the plot, bar and texts went.
Image draw_force_chains(const Packing2D& packing, const ChainStyle& style, int width, int height,
                        FrameLayout* layout = nullptr);

/// Force changes on the contacts of `packing`'s geometry (its own contacts are ignored):
/// width ∝ |δf_n|, colour from the diverging map over the symmetric robust range, which the
/// caption states. Throws InputError like draw_force_chains.
Image draw_force_changes(const Packing2D& packing, const std::vector<ContactChange>& changes,
                         const ChangeStyle& style, int width, int height,
                         FrameLayout* layout = nullptr);

class Canvas;
/// The grains (light grey) and their contacts (dark grey, width ∝ f_n / ⟨f_n⟩) into the canvas's
/// current view, as the background a field is laid over. Throws InputError like draw_force_chains.
void draw_packing_underlay(Canvas& canvas, const Packing2D& packing);

}  // namespace granwave::render

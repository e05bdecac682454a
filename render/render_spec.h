#pragma once
/// What a scene's `render` keys set (run/scene.h parses them).

namespace granwave {

/// Rendering options.
struct RenderSpec {
  int width = 1024;                   ///< image width [px]
  int height = 1024;                  ///< image height [px]
  double percentile = 99.0;           ///< robust symmetric colour scale percentile [%]
};

}  // namespace granwave

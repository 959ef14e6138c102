#pragma once
// A single-channel float image, the currency of the vision layer (camera calibration and stereo
// depth, Kang §3.2 and Appendix C). OpenCV does the image work inside vision/*.cc; no OpenCV type
// appears in a header of the layer (docs/building.md).

#include <cstddef>
#include <vector>

namespace pbd {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  ///< row-major (v · width + u); intensities nominally in [0, 1]
  float at(int u, int v) const { return pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)]; }
};

}  // namespace pbd

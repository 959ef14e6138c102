#pragma once
// A single-channel float image, the currency of camera calibration and stereo depth (Kang §3.2,
// Appendix C): read and written by io/gray_image_io.h, worked on by vision/ (where OpenCV does the
// image work inside the .cc files; no OpenCV type appears in a header).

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

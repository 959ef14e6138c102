#pragma once
// Snapshot (golden image) comparison (docs/rendering.md "Snapshot tests"): two images match when
// at most `max_differing_fraction` of their pixels differ by more than `channel_tolerance` in some
// channel. The same mechanism serves the tests and a user's own golden review images.

#include <cstdint>
#include <filesystem>
#include <string>

#include "render/image.h"

namespace pbd::render {

struct ImageCompareOptions {
  int channel_tolerance = 8;             // 0..255: a pixel differs when some channel differs by more
  double max_differing_fraction = 0.001; // 0..1: the share of differing pixels still accepted
};

struct ImageCompareResult {
  bool matches = false;
  bool size_mismatch = false;
  std::int64_t differing_pixels = 0;
  double differing_fraction = 0;  // of the expected image's pixels (1 on a size mismatch)
  int max_channel_difference = 0;
  std::string message;            // one line: what matched or why not
  bool updated = false;           // CheckSnapshot rewrote the golden
  std::filesystem::path actual_path;  // written on failure (CheckSnapshot)
  std::filesystem::path diff_path;    // written on failure (CheckSnapshot)
};

/// Compares `actual` against `expected`. Throws InputError for options out of range.
ImageCompareResult CompareImages(const Image& actual, const Image& expected, const ImageCompareOptions& options);

/// An image showing `expected` faded to light grey, with every pixel that differs by more than
/// `channel_tolerance` in red (brighter = larger difference). Sizes must match (PBD_DEMAND).
Image MakeDiffImage(const Image& actual, const Image& expected, int channel_tolerance);

/// Compares `actual` with the golden PNG at `golden`. With `update`, writes `actual` as the new
/// golden and reports a match with `updated` set, unless the golden exists and still matches
/// within the tolerance (then it is kept and the match reported, `updated` false). Otherwise, when the golden is missing or the
/// images differ, writes `<failure_dir>/<golden stem>_actual.png` and (same size only)
/// `<golden stem>_diff.png` and reports them. Throws InputError when a file cannot be written or the
/// golden cannot be decoded.
ImageCompareResult CheckSnapshot(const Image& actual, const std::filesystem::path& golden,
                                 const std::filesystem::path& failure_dir, const ImageCompareOptions& options,
                                 bool update);

}  // namespace pbd::render

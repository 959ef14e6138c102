#include "render/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace pbd::render {
namespace {

int MaxChannelDifference(const std::uint8_t* a, const std::uint8_t* b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

std::string Size(const Image& i) { return std::to_string(i.width) + "x" + std::to_string(i.height); }

}  // namespace

ImageCompareResult CompareImages(const Image& actual, const Image& expected, const ImageCompareOptions& options) {
  if (options.channel_tolerance < 0 || options.channel_tolerance > 255) {
    throw InputError("image comparison: channel_tolerance: expected 0..255, got " + std::to_string(options.channel_tolerance));
  }
  if (!(options.max_differing_fraction >= 0 && options.max_differing_fraction <= 1)) {
    throw InputError("image comparison: max_differing_fraction: expected 0..1, got " + FormatNumber(options.max_differing_fraction));
  }
  ImageCompareResult r;
  if (actual.width != expected.width || actual.height != expected.height) {
    r.size_mismatch = true;
    r.differing_fraction = 1;
    r.message = "image size differs: expected " + Size(expected) + ", got " + Size(actual);
    return r;
  }
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      const int d = MaxChannelDifference(actual.at(x, y), expected.at(x, y));
      r.max_channel_difference = std::max(r.max_channel_difference, d);
      if (d > options.channel_tolerance) ++r.differing_pixels;
    }
  }
  const double total = static_cast<double>(actual.width) * actual.height;
  r.differing_fraction = total > 0 ? static_cast<double>(r.differing_pixels) / total : 0.0;
  r.matches = r.differing_fraction <= options.max_differing_fraction;
  r.message = std::string(r.matches ? "images match" : "images differ") + ": " + std::to_string(r.differing_pixels) +
              " of " + std::to_string(static_cast<std::int64_t>(total)) + " pixels (" +
              FormatNumber(std::round(r.differing_fraction * 1e6) / 1e4) + "%) differ by more than " +
              std::to_string(options.channel_tolerance) + " (allowed " +
              FormatNumber(options.max_differing_fraction * 100) + "%), largest channel difference " +
              std::to_string(r.max_channel_difference);
  return r;
}

Image MakeDiffImage(const Image& actual, const Image& expected, int channel_tolerance) {
  PBD_DEMAND(actual.width == expected.width && actual.height == expected.height);
  Image diff = Image::Make(actual.width, actual.height);
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      const std::uint8_t* e = expected.at(x, y);
      std::uint8_t* o = diff.at(x, y);
      const int d = MaxChannelDifference(actual.at(x, y), e);
      if (d > channel_tolerance) {
        o[0] = static_cast<std::uint8_t>(std::min(255, 128 + d));
        o[1] = 0;
        o[2] = 0;
      } else {
        const int grey = (e[0] + e[1] + e[2]) / 3;
        for (int k = 0; k < 3; ++k) o[k] = static_cast<std::uint8_t>(192 + grey / 4);
      }
    }
  }
  return diff;
}

ImageCompareResult CheckSnapshot(const Image& actual, const std::filesystem::path& golden,
                                 const std::filesystem::path& failure_dir, const ImageCompareOptions& options,
                                 bool update) {
  if (update) {
    // A golden that still matches within the tolerance is kept: refreshing the goldens after a
    // change rewrites only the images it changed.
    if (std::filesystem::is_regular_file(golden)) {
      ImageCompareResult same = CompareImages(actual, LoadImageFile(golden), options);
      if (same.matches) return same;
    }
    SaveImagePng(actual, golden);
    ImageCompareResult r;
    r.matches = true;
    r.updated = true;
    r.message = "golden updated: " + golden.string();
    return r;
  }
  const std::string stem = golden.stem().string();
  ImageCompareResult r;
  Image expected;
  const bool have_golden = std::filesystem::is_regular_file(golden);
  if (have_golden) {
    expected = LoadImageFile(golden);
    r = CompareImages(actual, expected, options);
    if (r.matches) return r;
  } else {
    r.message = "golden " + golden.string() + " is missing (refresh the goldens to create it)";
  }
  r.actual_path = failure_dir / (stem + "_actual.png");
  SaveImagePng(actual, r.actual_path);
  if (have_golden && !r.size_mismatch) {
    r.diff_path = failure_dir / (stem + "_diff.png");
    SaveImagePng(MakeDiffImage(actual, expected, options.channel_tolerance), r.diff_path);
  }
  r.message += "; actual image: " + r.actual_path.string() + (r.diff_path.empty() ? "" : ", diff: " + r.diff_path.string());
  return r;
}

}  // namespace pbd::render

#pragma once
// Camera images for calibration and stereo (docs/stereo.md): PNG, TIFF or any format OpenCV reads;
// 8- or 16-bit, grey or colour (colour is converted to grey by luminance). Intensities become
// [0, 1] floats (8-bit / 255, 16-bit / 65535). Written as 8-bit grey PNG.

#include <filesystem>
#include <string>
#include <string_view>

#include "core/gray_image.h"

namespace pbd {

/// Throws InputError naming the file: unreadable, not an image, an empty image.
GrayImage LoadGrayImage(const std::filesystem::path& path);
/// The same from the file's bytes (`source` names it in messages), for fuzzing.
GrayImage DecodeGrayImage(std::string_view bytes, const std::string& source);
/// Writes an 8-bit grey PNG (intensities clamped to [0, 1]) atomically. Throws InputError for an
/// image whose pixel count does not match its size.
void SaveGrayImage(const GrayImage& image, const std::filesystem::path& path);

}  // namespace pbd

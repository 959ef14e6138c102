#pragma once
// Range images on disk (docs/formats-range.md): a JSON sidecar ("pbd-range-image", version 1) with
// the size, the pinhole intrinsics and the camera pose X_WC, naming a depth file next to it — a
// 16-bit PNG of depth in millimetres (0 = invalid) or a 32-bit float TIFF of depth in metres (NaN
// or ≤ 0 = invalid). Units are converted here, once: core's RangeImage is in metres.
#include <filesystem>
#include <string>
#include <string_view>
#include "core/range_image.h"

namespace pbd {

enum class RangeDepthEncoding { kPng16Millimetres, kTiffFloat32Metres };

/// Loads a range image from its sidecar (`path` ends in .json) or from its depth file (the sidecar
/// is then the same path with the extension .json). Throws InputError naming the file and field:
/// unreadable file, bad JSON, unknown key, a size that does not match the depth file ("scan.json:
/// depth 'scan.png': expected 640x480 pixels (width, height from the sidecar), got 320x240"), a
/// depth file that is not 16-bit single-channel PNG or float TIFF, or an image failing
/// ValidateRangeImage. A warning-free image may still have no valid pixel (see CountValidPixels).
RangeImage LoadRangeImage(const std::filesystem::path& path);

/// The content hash (io/content_hash.h) of the files a range image is: its sidecar and the depth
/// file it names, as LoadRangeImage finds them from `path`. Throws InputError as LoadRangeImage for
/// a missing or unreadable file or a sidecar it cannot parse.
std::string CalcRangeImageHash(const std::filesystem::path& path);

/// Parses a sidecar's text and its depth file's bytes (`depth_format`: "png" or "tiff"), for
/// in-memory use and fuzzing. `source` names the sidecar in messages. Throws as LoadRangeImage.
RangeImage ParseRangeImage(std::string_view sidecar_json, std::string_view depth_bytes, std::string_view depth_format,
                           const std::string& source);

/// Writes `image` as `path` (the sidecar, .json) and its depth file beside it (same stem, .png or
/// .tiff), atomically each. PNG: depth rounded to whole millimetres; depths outside 1..65535 mm are
/// written as 0 (invalid) — InputError instead when `strict` is true. Throws InputError for an image
/// failing ValidateRangeImage or a path not ending in .json.
void SaveRangeImage(const RangeImage& image, const std::filesystem::path& path,
                    RangeDepthEncoding encoding = RangeDepthEncoding::kPng16Millimetres, bool strict = false);

}  // namespace pbd

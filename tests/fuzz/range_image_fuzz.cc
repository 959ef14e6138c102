// libFuzzer target: arbitrary bytes into ParseRangeImage (docs/formats-range.md). Input layout: byte 0
// selects the depth format (even: "png", odd: "tiff"), bytes 1–2 the sidecar length L (little
// endian), then L bytes of sidecar JSON, then the depth file's bytes. An InputError is the expected
// answer to bad input; anything else escaping, a crash or a sanitizer report is a finding. An
// accepted image must pass ValidateRangeImage and back-project to finite points.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "core/range_image.h"
#include "io/range_image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3 || size > 65536) return 0;
  const char* format = (data[0] % 2 == 0) ? "png" : "tiff";
  const size_t len = static_cast<size_t>(data[1]) | (static_cast<size_t>(data[2]) << 8);
  if (3 + len > size) return 0;
  const std::string_view json(reinterpret_cast<const char*>(data) + 3, len);
  const std::string_view depth(reinterpret_cast<const char*>(data) + 3 + len, size - 3 - len);
  pbd::RangeImage img;
  try {
    img = pbd::ParseRangeImage(json, depth, format, "fuzz.json");
  } catch (const pbd::InputError&) {
    return 0;
  }
  if (img.width * img.height > 4096 * 4096) return 0;
  pbd::ValidateRangeImage(img, "fuzz");  // must not throw for an accepted image
  for (const Eigen::Vector3d& p : pbd::CalcWorldPoints(img, 1)) {
    if (!p.allFinite()) __builtin_trap();
  }
  return 0;
}

#include "io/content_hash.h"

#include <cstdio>

#include <xxhash.h>

#include "io/file_util.h"

namespace pbd {

std::string CalcContentHash(std::string_view bytes) {
  const XXH128_hash_t h = XXH3_128bits(bytes.data(), bytes.size());
  char hex[33];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(h.high64),
                static_cast<unsigned long long>(h.low64));
  return std::string("xxh3-128:") + hex;
}

std::string CalcFileHash(const std::filesystem::path& path) { return CalcContentHash(ReadFileBytes(path)); }

}  // namespace pbd

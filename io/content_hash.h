#pragma once
// Content hashes of files and strings (xxHash XXH3, 128 bit): how a session recognises that its
// recording or its inputs changed (docs/sessions.md "Freshness").

#include <filesystem>
#include <string>
#include <string_view>

namespace pbd {

/// "xxh3-128:" followed by 32 lower-case hex digits of XXH3_128bits(bytes).
std::string CalcContentHash(std::string_view bytes);
/// CalcContentHash of the file's bytes. Throws InputError "cannot read <path>: <reason>".
std::string CalcFileHash(const std::filesystem::path& path);

}  // namespace pbd

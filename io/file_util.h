#pragma once
// File reading and writing shared by every format in io: clear errors, atomic writes.

#include <filesystem>
#include <string>
#include <string_view>

namespace pbd {

/// Whole file as bytes. Throws InputError "cannot read <path>: <reason>" (missing, a folder, ...).
std::string ReadFileBytes(const std::filesystem::path& path);

/// Writes `contents` to a temporary file beside `path`, flushes it, keeps an existing `path` as
/// `path.bak`, then renames the temporary over `path` (docs/design.md "Errors"). Throws InputError.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& contents);

/// `name` as one safe file-name component: every character other than A–Z, a–z, 0–9, '_' and '-'
/// becomes '_' (a name from an input file — a robot's — can then neither leave a folder nor break an
/// HTML id); empty gives "_".
std::string MakeSafeFileStem(std::string_view name);

/// `s` with A–Z turned into a–z (other bytes unchanged).
std::string AsciiLower(std::string s);

/// `path`'s extension in lower case, with its dot (".obj"); empty when it has none.
std::string LowerExtension(const std::filesystem::path& path);

/// `relative` resolved against `base_dir` unless absolute; lexically normalised.
std::filesystem::path ResolveRelative(const std::filesystem::path& base_dir,
                                      const std::filesystem::path& relative);

}  // namespace pbd

#pragma once
// Resolving an object-model reference of a recording or session (docs/formats.md "Objects"):
// a path relative to the file's own folder, or else the name of an installed asset. References
// never leave those two places (docs/design.md: asset paths resolve inside the session's folder
// or the installed assets).

#include <filesystem>
#include <string_view>

namespace pbd {

/// The mesh file that `reference` names, for a recording or session in `base_dir`:
/// `base_dir/reference` when that file exists, else the asset `reference` (io/assets.h).
/// Throws InputError for an empty or absolute reference, one that escapes `base_dir` ("../"),
/// or one found in neither place: "object model '<ref>': not found in <base_dir> or the assets
/// folder <root>".
std::filesystem::path ResolveModelReference(const std::filesystem::path& base_dir, std::string_view reference);

}  // namespace pbd

namespace pbd {

/// Prefix of a session's recording path that names an installed asset ("asset:recordings/x.json").
inline constexpr std::string_view kAssetPathPrefix = "asset:";

/// How a session in `session_dir` refers to `recording`: "asset:<name>" when the file lies under
/// AssetRoot(), else its path relative to `session_dir` ('/' separators). Throws InputError
/// "recording <path>: outside the session folder <dir> and the assets folder <root>; put the session
/// beside the recording or copy the recording into the session folder" otherwise.
std::string MakeSessionRecordingPath(const std::filesystem::path& session_dir,
                                     const std::filesystem::path& recording);

/// The file a session in `session_dir` names by `path` (as MakeSessionRecordingPath writes it). The
/// result must lie inside `session_dir` or the assets folder after resolving "..", "." and symbolic
/// links; throws InputError "<source>: recording.path '<path>': outside the session folder and the
/// assets folder" otherwise (docs/design.md: reports are untrusted; a session cannot point pbd at
/// arbitrary files).
std::filesystem::path ResolveSessionRecordingPath(const std::filesystem::path& session_dir, std::string_view path,
                                                  const std::string& source);

/// The same rule for any file a session names (`field` names it in the message, e.g.
/// "robots[0].hand"): inside `session_dir`, or "asset:<name>" inside the assets folder.
std::filesystem::path ResolveSessionPath(const std::filesystem::path& session_dir, std::string_view path,
                                         const std::string& source, const std::string& field);

}  // namespace pbd

#include "io/model_reference.h"

#include <string>
#include <system_error>

#include "core/error.h"
#include "io/assets.h"

namespace pbd {

std::filesystem::path ResolveModelReference(const std::filesystem::path& base_dir, std::string_view reference) {
  const std::string text(reference);
  const std::filesystem::path relative = std::filesystem::path(text).lexically_normal();
  if (text.empty() || relative.is_absolute() || relative.has_root_name() || relative.empty() ||
      *relative.begin() == "..") {
    throw InputError("object model '" + text +
                     "': expected a path relative to the file's folder or an asset name, inside them");
  }
  std::error_code ec;
  const std::filesystem::path local = base_dir / relative;
  if (std::filesystem::is_regular_file(local, ec)) return local;
  const std::filesystem::path asset = AssetRoot() / relative;
  if (std::filesystem::is_regular_file(asset, ec)) return asset;
  throw InputError("object model '" + text + "': not found in " +
                   (base_dir.empty() ? std::string(".") : base_dir.string()) + " or the assets folder " +
                   AssetRoot().string());
}

}  // namespace pbd

namespace pbd {
namespace {

// `path` lies inside `dir` (both made absolute and canonical as far as they exist).
bool IsInside(const std::filesystem::path& dir, const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path d = std::filesystem::weakly_canonical(std::filesystem::absolute(dir), ec);
  if (ec) return false;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  if (ec) return false;
  const std::filesystem::path rel = p.lexically_relative(d);
  return !rel.empty() && *rel.begin() != ".." && !rel.is_absolute();
}

std::filesystem::path Relative(const std::filesystem::path& dir, const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path d = std::filesystem::weakly_canonical(std::filesystem::absolute(dir), ec);
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return p.lexically_relative(d);
}

}  // namespace

std::string MakeSessionRecordingPath(const std::filesystem::path& session_dir,
                                     const std::filesystem::path& recording) {
  if (IsInside(session_dir, recording)) return Relative(session_dir, recording).generic_string();
  if (IsInside(AssetRoot(), recording)) {
    return std::string(kAssetPathPrefix) + Relative(AssetRoot(), recording).generic_string();
  }
  throw InputError("recording " + recording.string() + ": outside the session folder " +
                   std::filesystem::absolute(session_dir).lexically_normal().string() + " and the assets folder " +
                   AssetRoot().string() +
                   "; put the session beside the recording or copy the recording into the session folder");
}

std::filesystem::path ResolveSessionRecordingPath(const std::filesystem::path& session_dir, std::string_view path,
                                                  const std::string& source) {
  return ResolveSessionPath(session_dir, path, source, "recording.path");
}

std::filesystem::path ResolveSessionPath(const std::filesystem::path& session_dir, std::string_view path,
                                         const std::string& source, const std::string& field) {
  const std::string text(path);
  const bool asset = text.rfind(kAssetPathPrefix, 0) == 0;
  const std::filesystem::path root = asset ? AssetRoot() : session_dir;
  const std::filesystem::path rel(asset ? text.substr(kAssetPathPrefix.size()) : text);
  if (rel.empty() || rel.is_absolute() || rel.has_root_name() || !IsInside(root, root / rel)) {
    throw InputError(source + ": " + field + " '" + text + "': outside the session folder and the assets folder");
  }
  return (root / rel).lexically_normal();
}

}  // namespace pbd

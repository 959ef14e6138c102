#include "sessions/stereo_commands.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <utility>

#include "core/error.h"
#include "io/file_util.h"
#include "io/gray_image_io.h"
#include "io/range_image_io.h"

namespace pbd {
namespace {

// "camera1_3" → ("camera1", "3"); nullopt without an '_' or with an empty part.
std::optional<std::pair<std::string, std::string>> SplitCameraView(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  const std::size_t at = stem.rfind('_');
  if (at == std::string::npos || at == 0 || at + 1 == stem.size()) return std::nullopt;
  return std::make_pair(stem.substr(0, at), stem.substr(at + 1));
}

// Names in natural order ("camera2" before "camera10"; "view9" before "view10").
bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      const std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace

RigFile CalibrateFromImages(const std::vector<std::filesystem::path>& images, const DotGrid& grid,
                            const std::string& reference, const std::filesystem::path& out) {
  std::map<std::string, std::map<std::string, std::filesystem::path>> by_view;  // view → camera → file
  std::vector<std::string> cameras, view_names;
  for (const std::filesystem::path& p : images) {
    const auto cv = SplitCameraView(p);
    if (!cv) {
      throw InputError(p.string() + ": expected a calibration image named <camera>_<view>.<ext> (e.g. camera1_3.png)");
    }
    if (!by_view[cv->second].emplace(cv->first, p).second) {
      throw InputError(p.string() + ": a second image of camera '" + cv->first + "' in view '" + cv->second + "'");
    }
    if (std::find(cameras.begin(), cameras.end(), cv->first) == cameras.end()) cameras.push_back(cv->first);
    if (std::find(view_names.begin(), view_names.end(), cv->second) == view_names.end()) view_names.push_back(cv->second);
  }
  std::sort(cameras.begin(), cameras.end(), NaturalLess);
  std::sort(view_names.begin(), view_names.end(), NaturalLess);
  if (!reference.empty()) {
    const auto it = std::find(cameras.begin(), cameras.end(), reference);
    if (it == cameras.end()) throw InputError("--reference '" + reference + "': no image of that camera");
    std::rotate(cameras.begin(), it, it + 1);
  }
  std::vector<std::vector<GrayImage>> views;
  for (const std::string& v : view_names) {
    std::vector<GrayImage> row;
    for (const std::string& c : cameras) {
      const auto it = by_view[v].find(c);
      if (it == by_view[v].end()) throw InputError("calibration: view '" + v + "': no image of camera '" + c + "'");
      row.push_back(LoadGrayImage(it->second));
    }
    views.push_back(std::move(row));
  }
  const RigCalibration cal = CalibrateRig(views, cameras, grid);
  RigFile file;
  file.rig = cal.rig;
  RigCalibrationInfo info;
  info.views = cal.views;
  info.rms_error_px = cal.rms_error;
  info.max_error_px = cal.max_error;
  info.camera_rms_error_px = cal.camera_rms_error;
  info.grid_rows = grid.rows;
  info.grid_cols = grid.cols;
  info.grid_spacing = grid.spacing;
  file.calibration = info;
  WriteFileAtomic(out, WriteRigJson(file));
  return file;
}

StereoDepthStats RecoverDepthFromImages(const std::filesystem::path& rig_path, const std::vector<std::filesystem::path>& images,
                                        const StereoDepthParams& params, const std::filesystem::path& out) {
  const RigFile file = LoadRigFile(rig_path);
  const CameraRig& rig = file.rig;
  if (images.size() != rig.cameras.size()) {
    throw InputError("stereo: expected one image per camera of " + rig_path.string() + " (" +
                     std::to_string(rig.cameras.size()) + "), got " + std::to_string(images.size()));
  }
  // By name when every image names its camera; else in the rig's order.
  std::vector<std::filesystem::path> ordered(rig.cameras.size());
  bool by_name = true;
  for (std::size_t c = 0; c < rig.cameras.size() && by_name; ++c) {
    for (const std::filesystem::path& p : images) {
      const std::string stem = p.stem().string();
      if (stem == rig.cameras[c].name || stem.rfind(rig.cameras[c].name + "_", 0) == 0) ordered[c] = p;
    }
    by_name = !ordered[c].empty();
  }
  if (!by_name) ordered = images;
  std::vector<GrayImage> gray;
  for (const std::filesystem::path& p : ordered) gray.push_back(LoadGrayImage(p));
  StereoDepthStats stats;
  const RangeImage depth = RecoverStereoDepth(rig, gray, params, &stats);
  // `-o range.png` names the depth file: its sidecar is range.json beside it.
  std::filesystem::path sidecar = out;
  if (sidecar.extension() == ".png") sidecar.replace_extension(".json");
  SaveRangeImage(depth, sidecar);
  return stats;
}

}  // namespace pbd

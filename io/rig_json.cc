#include "io/rig_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/file_util.h"
#include "io/json_fields.h"
#include "io/json_reader.h"

namespace pbd {

using nlohmann::json;
using nlohmann::ordered_json;

std::string WriteRigJson(const RigFile& file) {
  ValidateCameraRig(file.rig, "rig");
  ordered_json j;
  j["format"] = "pbd-rig";
  j["version"] = 1;
  ordered_json cams = ordered_json::array();
  for (const RigCamera& c : file.rig.cameras) {
    cams.push_back({{"name", c.name},
                    {"width", c.width},
                    {"height", c.height},
                    {"intrinsics", {{"fx", c.intrinsics.fx}, {"fy", c.intrinsics.fy}, {"cx", c.intrinsics.cx}, {"cy", c.intrinsics.cy}}},
                    {"pose", WriteJsonPose(c.X_WC)}});
  }
  j["cameras"] = cams;
  if (file.calibration) {
    const RigCalibrationInfo& k = *file.calibration;
    ordered_json per = ordered_json::array();
    for (double e : k.camera_rms_error_px) per.push_back(e);
    j["calibration"] = {{"views", k.views},
                        {"rms_error_px", k.rms_error_px},
                        {"max_error_px", k.max_error_px},
                        {"camera_rms_error_px", per},
                        {"grid", {{"rows", k.grid_rows}, {"cols", k.grid_cols}, {"spacing_m", k.grid_spacing}}}};
  } else {
    j["calibration"] = nullptr;
  }
  return DumpJsonReadable(j);
}

RigFile ParseRigJson(std::string_view text, const std::string& source) {
  const json root = ParseJsonDocument(text, source);
  const detail::JsonReader r(source);
  r.Keys(root, "", {"format", "version", "cameras", "calibration"});
  CheckJsonFormatVersion(root, source, "pbd-rig", 1);
  RigFile out;
  const json& cams = r.Array(root, "", "cameras");
  for (size_t i = 0; i < cams.size(); ++i) {
    const std::string p = r.Item("", "cameras", i);
    r.Keys(cams[i], p, {"name", "width", "height", "intrinsics", "pose"});
    RigCamera c;
    c.name = ReadJsonNonEmptyString(r.Field(cams[i], p, "name"), source, JoinJsonPath(p, "name"));
    c.width = r.Int(cams[i], p, "width");
    c.height = r.Int(cams[i], p, "height");
    const std::string kp = JoinJsonPath(p, "intrinsics");
    const json& K = r.Field(cams[i], p, "intrinsics");
    r.Keys(K, kp, {"fx", "fy", "cx", "cy"});
    c.intrinsics = {r.Num(K, kp, "fx"), r.Num(K, kp, "fy"), r.Num(K, kp, "cx"), r.Num(K, kp, "cy")};
    const std::optional<Eigen::Isometry3d> X = r.OptionalPose(cams[i], p, "pose");
    if (!X) ThrowJsonFieldError(source, JoinJsonPath(p, "pose"), "a pose", cams[i].at("pose"));
    c.X_WC = *X;
    out.rig.cameras.push_back(c);
  }
  const json& cal = r.Field(root, "", "calibration");
  if (!cal.is_null()) {
    r.Keys(cal, "calibration", {"views", "rms_error_px", "max_error_px", "camera_rms_error_px", "grid"});
    RigCalibrationInfo k;
    k.views = r.Int(cal, "calibration", "views");
    k.rms_error_px = r.Num(cal, "calibration", "rms_error_px");
    k.max_error_px = r.Num(cal, "calibration", "max_error_px");
    const json& per = r.Array(cal, "calibration", "camera_rms_error_px");
    for (size_t i = 0; i < per.size(); ++i) k.camera_rms_error_px.push_back(ReadJsonNumber(per[i], source, r.Item("calibration", "camera_rms_error_px", i)));
    const json& g = r.Field(cal, "calibration", "grid");
    r.Keys(g, "calibration.grid", {"rows", "cols", "spacing_m"});
    k.grid_rows = r.Int(g, "calibration.grid", "rows");
    k.grid_cols = r.Int(g, "calibration.grid", "cols");
    k.grid_spacing = r.Num(g, "calibration.grid", "spacing_m");
    out.calibration = k;
  }
  ValidateCameraRig(out.rig, source);
  return out;
}

RigFile LoadRigFile(const std::filesystem::path& path) { return ParseRigJson(ReadFileBytes(path), path.string()); }

}  // namespace pbd

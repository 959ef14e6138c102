#pragma once
// The camera rig file (docs/stereo.md "Rig file", schema docs/schemas/rig.schema.json):
// {"format": "pbd-rig", "version": 1, "cameras": [{"name", "width", "height", "intrinsics":
// {"fx", "fy", "cx", "cy"} (px), "pose": {"position": [x, y, z] (m), "quaternion": [w, x, y, z]}}],
// "calibration": null or what `pbd calibrate` measured}. The first camera is the reference. Read
// strictly (unknown keys, missing fields, a bad rig: InputError naming the file and field).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera_rig.h"

namespace pbd {

/// How a rig was calibrated (Appendix C.2), kept in its file.
struct RigCalibrationInfo {
  int views = 0;
  double rms_error_px = 0;
  double max_error_px = 0;
  std::vector<double> camera_rms_error_px;
  int grid_rows = 7, grid_cols = 7;
  double grid_spacing = 0.1;  ///< m
};

struct RigFile {
  CameraRig rig;
  std::optional<RigCalibrationInfo> calibration;
};

std::string WriteRigJson(const RigFile& file);
RigFile ParseRigJson(std::string_view text, const std::string& source);
RigFile LoadRigFile(const std::filesystem::path& path);

}  // namespace pbd

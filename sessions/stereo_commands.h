#pragma once
// `pbd calibrate` and `pbd stereo` (docs/stereo.md, docs/cli.md): the rig's calibration from images
// of the dot grid (Kang Appendix C.2), and a range image of the reference camera from one frame of
// the rig's images (C.3–C.4), in the project's range-image format (docs/formats-range.md).

#include <filesystem>
#include <string>
#include <vector>

#include "io/rig_json.h"
#include "vision/calibration.h"
#include "vision/stereo_depth.h"

namespace pbd {

/// Calibrates from images named `<camera>_<view>.<ext>` (e.g. camera1_3.png): the cameras in the
/// order of their names (the first the reference, unless `reference` names another), the views in
/// the order of theirs; every view must have an image of every camera. Writes the rig file `out`
/// (with what the calibration measured) and returns it. Throws InputError naming the file: a name
/// not of that form, a view missing a camera, an unreadable image, and CalibrateRig's errors.
RigFile CalibrateFromImages(const std::vector<std::filesystem::path>& images, const DotGrid& grid,
                            const std::string& reference, const std::filesystem::path& out);

/// The range image of the rig's reference camera from `images`, one per camera of the rig file in
/// its order (or named `<camera>.<ext>` / `<camera>_<anything>.<ext>` in any order), written as
/// `out`: a .json sidecar with its 16-bit PNG of millimetres beside it, or that PNG (the sidecar then
/// beside it, .json). Throws InputError for a bad rig file,
/// images that do not match the rig, and RecoverStereoDepth's errors.
StereoDepthStats RecoverDepthFromImages(const std::filesystem::path& rig, const std::vector<std::filesystem::path>& images,
                                        const StereoDepthParams& params, const std::filesystem::path& out);

}  // namespace pbd

#include "app/vision_commands.h"

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "sessions/stereo_commands.h"

namespace pbd::app {

struct VisionCommands {
  CLI::App* calibrate = nullptr;
  std::vector<std::string> calibrate_images;
  std::string calibrate_out, reference, grid = "7x7";
  double spacing_cm = 10, dot_radius_cm = 2.5, margin_cm = 10;

  CLI::App* stereo = nullptr;
  std::string rig, stereo_out;
  std::vector<std::string> stereo_images;
  StereoDepthParams params;
};

namespace {

DotGrid ParseGrid(const std::string& text, double spacing_cm, double radius_cm, double margin_cm) {
  DotGrid g;
  const std::size_t x = text.find('x');
  std::size_t a = 0, b = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("x");
    g.rows = std::stoi(text.substr(0, x), &a);
    g.cols = std::stoi(text.substr(x + 1), &b);
  } catch (const std::exception&) {
    a = 0;
  }
  if (x == std::string::npos || a != x || b != text.size() - x - 1) {
    throw InputError("--grid '" + text + "': expected ROWSxCOLS, e.g. 7x7");
  }
  g.spacing = spacing_cm / 100;
  g.dot_radius = radius_cm / 100;
  g.margin = margin_cm / 100;
  DotGridPoints(g);  // checks it
  return g;
}

}  // namespace

std::shared_ptr<VisionCommands> AddVisionCommands(CLI::App* app) {
  auto c = std::make_shared<VisionCommands>();
  c->calibrate = app->add_subcommand(
      "calibrate", "Calibrate a camera rig from images of a planar dot grid (Kang App. C.2): intrinsics and poses of every camera.");
  c->calibrate->add_option("images", c->calibrate_images, "Images named <camera>_<view>.<ext>, e.g. camera1_3.png")->required();
  c->calibrate->add_option("-o,--out", c->calibrate_out, "Rig file to write (rig.json)")->required();
  c->calibrate->add_option("--reference", c->reference, "The reference camera (default: the first by name)");
  c->calibrate->add_option("--grid", c->grid, "Dots per ROWSxCOLS")->capture_default_str();
  c->calibrate->add_option("--spacing", c->spacing_cm, "Dot spacing (cm)")->capture_default_str()->check(CLI::PositiveNumber);
  c->calibrate->add_option("--dot-radius", c->dot_radius_cm, "Dot radius (cm)")->capture_default_str()->check(CLI::PositiveNumber);
  c->calibrate->add_option("--margin", c->margin_cm, "Board margin beyond the outer dots (cm)")->capture_default_str();

  c->stereo = app->add_subcommand(
      "stereo", "Range image of a rig's reference camera from one frame of its images (multibaseline stereo, Kang App. C.3-C.4).");
  c->stereo->add_option("rig", c->rig, "Rig file (pbd calibrate)")->required();
  c->stereo->add_option("images", c->stereo_images, "One image per camera: in the rig's order, or named <camera>[_...].<ext>")
      ->required();
  c->stereo->add_option("-o,--out", c->stereo_out, "Range image to write: range.json (its sidecar, with range.png beside it) or range.png")->required();
  c->stereo->add_option("--near", c->params.z_min, "Nearest depth (m)")->capture_default_str();
  c->stereo->add_option("--far", c->params.z_max, "Farthest depth (m)")->capture_default_str();
  c->stereo->add_option("--planes", c->params.planes, "Depth hypotheses, evenly spaced in 1/z")->capture_default_str();
  c->stereo->add_option("--window", c->params.window, "Matching window (odd, px)")->capture_default_str();
  return c;
}

int RunVisionCommand(const VisionCommands& c) {
  if (c.calibrate->parsed()) {
    const DotGrid grid = ParseGrid(c.grid, c.spacing_cm, c.dot_radius_cm, c.margin_cm);
    const std::vector<std::filesystem::path> images(c.calibrate_images.begin(), c.calibrate_images.end());
    const RigFile rig = CalibrateFromImages(images, grid, c.reference, c.calibrate_out);
    const RigCalibrationInfo& k = *rig.calibration;
    std::cout << "calibrated " << rig.rig.cameras.size() << " cameras from " << k.views << " views: reprojection RMS "
              << FormatFixed(k.rms_error_px, 3) << " px, max " << FormatFixed(k.max_error_px, 3) << " px\n";
    for (std::size_t i = 0; i < rig.rig.cameras.size(); ++i) {
      const RigCamera& cam = rig.rig.cameras[i];
      const Eigen::Vector3d p = cam.X_WC.translation();
      std::cout << "  " << cam.name << (i == 0 ? " (reference)" : "") << ": f " << FormatFixed(cam.intrinsics.fx, 1) << " / "
                << FormatFixed(cam.intrinsics.fy, 1) << " px, centre (" << FormatFixed(cam.intrinsics.cx, 1) << ", "
                << FormatFixed(cam.intrinsics.cy, 1) << ") px, at (" << FormatFixed(p.x(), 4) << ", " << FormatFixed(p.y(), 4) << ", "
                << FormatFixed(p.z(), 4) << ") m, RMS " << FormatFixed(k.camera_rms_error_px[i], 3) << " px\n";
    }
    std::cout << "wrote " << c.calibrate_out << "\n";
    return 0;
  }
  if (c.stereo->parsed()) {
    const std::vector<std::filesystem::path> images(c.stereo_images.begin(), c.stereo_images.end());
    const StereoDepthStats s = RecoverDepthFromImages(c.rig, images, c.params, c.stereo_out);
    std::cout << "depth at " << s.valid << " pixels (" << s.out_of_view << " out of view, " << s.untextured << " untextured, "
              << s.ambiguous << " ambiguous, " << s.border_outliers << " border outliers)\nwrote " << c.stereo_out << "\n";
    return 0;
  }
  return -1;
}

}  // namespace pbd::app

#pragma once
// Robot description files (docs/robots.md): URDF (through urdfdom) and the kinematic subset of MJCF
// (through tinyxml2) read into a RobotModel, meshes through io/mesh_io; and the robot file
// (`*.robot.json`, docs/schemas/robot.schema.json) that names a description and declares the hand's
// primary and secondary fingers, palm and pivot frame (Kang §7.4.1, §7.7.1) or the arm's flange.
//
// Units: URDF is SI (m, rad); MJCF lengths are m and angles follow <compiler angle> (MuJoCo's
// default "degree"); converted here, once. Frames: a URDF model's base B is its root link; an MJCF
// model's base B is its world frame (a root link "world" carries the worldbody geoms, and every
// top-level body hangs from it).
//
// Every function throws pbd::InputError with a one-line message naming the file (or `source`) and
// the element, link or joint at fault, e.g. "hand.urdf: link 'palm' visual 0: mesh file
// '/x/palm.stl': no such file", "hand.urdf:12: joint 'j0': unsupported type 'floating':
// expected revolute, continuous, prismatic or fixed", "hand.xml:12: <joint name='a'>: attribute 'range':
// expected 2 numbers, got '1'". Thread-safe (the URDF parser's log output is captured under a lock).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/robot_model.h"

namespace pbd {

struct RobotLoadOptions {
  /// Where "shared:" paths of a robot file point. Empty: $PBD_SHARED_DATA when set, else the build's
  /// shared data folder (the source tree's ../shared/data).
  std::filesystem::path shared_data_dir;
  /// False: mesh geometry is skipped (no file is read; kinematics and primitive shapes only).
  bool load_meshes = true;
  /// Used for a movable joint whose description gives no velocity limit (MJCF has none; a URDF
  /// <limit velocity> ≤ 0 counts as none): rad/s and m/s.
  double default_revolute_velocity = 2.0;
  double default_prismatic_velocity = 0.2;
};

/// The shared data folder `options` names (see RobotLoadOptions::shared_data_dir).
std::filesystem::path ResolveSharedDataDir(const RobotLoadOptions& options);

/// Reads a URDF (".urdf") or MJCF (".xml", ".mjcf") file; meshes resolve against the file's folder
/// (MJCF: and <compiler meshdir/assetdir>). No hand or arm declaration.
RobotModel LoadRobotDescription(const std::filesystem::path& path, const RobotLoadOptions& options = {});

/// URDF text from memory. `source` names it in messages; mesh file names resolve against `base_dir`.
RobotModel ParseUrdf(std::string_view text, const std::string& source, const std::filesystem::path& base_dir,
                     const RobotLoadOptions& options = {});

/// MJCF text from memory (<include> is refused: there is no folder to read it from reliably).
RobotModel ParseMjcf(std::string_view text, const std::string& source, const std::filesystem::path& base_dir,
                     const RobotLoadOptions& options = {});

/// Reads a robot file (docs/robots.md "Robot files"): its description ("description", relative to
/// the robot file, or "shared:<path>" under ResolveSharedDataDir) with the declared hand and/or arm.
RobotModel LoadRobot(const std::filesystem::path& path, const RobotLoadOptions& options = {});

/// The files a robot file reads: itself and its description (not the description's meshes). Throws
/// InputError for an unreadable file or one without a "description".
std::vector<std::filesystem::path> ListRobotFiles(const std::filesystem::path& path, const RobotLoadOptions& options = {});

/// A robot file's JSON text from memory; `base_dir` is where relative descriptions resolve.
RobotModel ParseRobot(std::string_view json_text, const std::string& source, const std::filesystem::path& base_dir,
                      const RobotLoadOptions& options = {});

}  // namespace pbd

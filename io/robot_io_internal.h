#pragma once
// INTERNAL to io/robot_*.cc: helpers the URDF, MJCF and robot-file readers share (mesh loading with
// per-axis scale and a per-load cache, rotations from angles). Not part of the io API.

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "core/mesh.h"
#include "io/robot_description.h"

namespace pbd::robot_io {

/// Meshes already read during one load, keyed by resolved path and scale.
using MeshCache = std::map<std::string, std::shared_ptr<const TriangleMesh>>;

/// Reads `path` (any io/mesh_io format) and multiplies its vertices by `scale` per axis (a mirroring
/// scale flips the winding so triangles stay outward-facing). `where` prefixes every message:
/// "<where>: mesh file '<path>': no such file", "<where>: mesh scale: expected 3 non-zero finite
/// numbers, got (...)", or "<where>: <io/mesh_io's message>".
std::shared_ptr<const TriangleMesh> LoadScaledMesh(const std::filesystem::path& path, const Eigen::Vector3d& scale,
                                                   const std::string& where, MeshCache& cache);

/// URDF's roll-pitch-yaw: R = Rz(yaw) · Ry(pitch) · Rx(roll).
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);

/// `text` with control characters replaced by '?', so that a message stays on one line.
std::string OneLine(std::string text);

/// "(x, y, z)" with FormatNumber.
std::string FormatVector3(const Eigen::Vector3d& v);

}  // namespace pbd::robot_io

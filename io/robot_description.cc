// Robot descriptions and robot files (docs/robots.md); the URDF and MJCF readers are in
// io/robot_urdf.cc and io/robot_mjcf.cc.

#include "io/robot_description.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <system_error>

#include "core/error.h"
#include "io/assets.h"
#include "io/file_util.h"
#include "io/json_fields.h"
#include "io/mesh_io.h"
#include "io/robot_io_internal.h"

namespace pbd {

namespace robot_io {

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return text;
}

std::string FormatVector3(const Eigen::Vector3d& v) {
  return std::string("(") + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + ")";
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {

// An ASCII STL of several "solid ... endsolid" blocks is read block by block and merged; anything
// else goes to ParseMesh as is.
TriangleMesh ParseLenientTextMesh(const std::string& bytes, const std::string& format, const std::string& source) {
  if (format != "stl") return ParseMesh(bytes, format, source);
  TriangleMesh merged;
  size_t start = 0;
  while (start < bytes.size()) {
    size_t end = bytes.find("endsolid", start);
    if (end == std::string::npos) {
      if (bytes.find_first_not_of(" \t\r\n", start) != std::string::npos) ParseMesh(bytes.substr(start), format, source);
      break;
    }
    end = bytes.find('\n', end);
    end = end == std::string::npos ? bytes.size() : end + 1;
    const TriangleMesh part = ParseMesh(std::string_view(bytes).substr(start, end - start), format, source);
    const int offset = static_cast<int>(merged.vertices.size());
    merged.vertices.insert(merged.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const Eigen::Vector3i& t : part.triangles) merged.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
    start = end;
  }
  ValidateMesh(merged, source);
  return merged;
}

}  // namespace

std::shared_ptr<const TriangleMesh> LoadScaledMesh(const std::filesystem::path& path, const Eigen::Vector3d& scale,
                                                   const std::string& where, MeshCache& cache) {
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    throw InputError(where + ": mesh scale: expected 3 non-zero finite numbers, got " + FormatVector3(scale));
  }
  const std::string key = path.string() + "|" + FormatVector3(scale);
  const auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(where + ": mesh file '" + path.string() + "': no such file");
  }
  TriangleMesh mesh;
  try {
    mesh = LoadMesh(path);
  } catch (const InputError& e) {
    // Text meshes that io/mesh_io's strict readers refuse but robot packages ship: classic-Mac line
    // endings (CR only) and ASCII STL files holding several solids (both in the ARTE PUMA 560
    // meshes). Read again leniently; when that fails too, report the strict reader's error.
    std::string hint = path.extension().string();
    for (char& c : hint) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (hint != ".stl" && hint != ".obj") throw InputError(where + ": " + e.what());
    std::string bytes = ReadFileBytes(path);
    if (bytes.find('\n') == std::string::npos) std::replace(bytes.begin(), bytes.end(), '\r', '\n');
    try {
      mesh = ParseLenientTextMesh(bytes, hint.substr(1), path.string());
    } catch (const InputError&) {
      throw InputError(where + ": " + e.what());
    }
  }
  for (Eigen::Vector3d& v : mesh.vertices) v = v.cwiseProduct(scale);
  // Normals transform with the inverse scale.
  for (Eigen::Vector3d& n : mesh.normals) n = n.cwiseQuotient(scale).normalized();
  if (scale.prod() < 0.0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  auto shared = std::make_shared<const TriangleMesh>(std::move(mesh));
  cache[key] = shared;
  return shared;
}

}  // namespace robot_io

std::filesystem::path ResolveSharedDataDir(const RobotLoadOptions& options) {
  if (!options.shared_data_dir.empty()) return options.shared_data_dir;
  const char* env = std::getenv("PBD_SHARED_DATA");
  if (env != nullptr && env[0] != '\0') return std::filesystem::path(env);
#ifdef PBD_SHARED_DATA_DIR
  return std::filesystem::path(PBD_SHARED_DATA_DIR).lexically_normal();
#else
  // The source tree's ../shared/data, next to the assets folder's repository.
  return (std::filesystem::path(PBD_ASSET_DIR) / ".." / ".." / "shared" / "data").lexically_normal();
#endif
}

namespace {


int ReadLinkName(const nlohmann::json& value, const std::string& source, const std::string& field,
                 const RobotModel& model, const std::string& description) {
  const std::string name = ReadJsonNonEmptyString(value, source, field);
  for (size_t i = 0; i < model.links().size(); ++i) {
    if (model.links()[i].name == name) return static_cast<int>(i);
  }
  ThrowJsonFieldError(source, field, "a link of " + description, value);
}

// "position" (m, default 0) and the orientation as "rpy" (URDF roll-pitch-yaw, rad) or as "z_axis"
// with "x_axis" (Kang §7.7.1's pivot definition: x is orthogonalised against z), default identity.
Eigen::Isometry3d ReadPose(const nlohmann::json& object, const std::string& source, const std::string& where) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (object.contains("position")) {
    X.translation() = ReadJsonVector3(object["position"], source, JoinJsonPath(where, "position"));
  }
  const bool axes = object.contains("x_axis") || object.contains("z_axis");
  if (object.contains("rpy") && axes) {
    throw InputError(source + ": field '" + where + "': expected \"rpy\" or \"x_axis\" and \"z_axis\", got both");
  }
  if (object.contains("rpy")) {
    X.linear() = robot_io::RotationFromRpy(ReadJsonVector3(object["rpy"], source, JoinJsonPath(where, "rpy")));
  }
  if (axes) {
    const std::string xf = JoinJsonPath(where, "x_axis"), zf = JoinJsonPath(where, "z_axis");
    const Eigen::Vector3d x = ReadJsonVector3(RequireJsonField(object, source, where, "x_axis"), source, xf);
    const Eigen::Vector3d z = ReadJsonVector3(RequireJsonField(object, source, where, "z_axis"), source, zf);
    if (z.norm() < 1e-9) ThrowJsonFieldError(source, zf, "a non-zero vector", object["z_axis"]);
    const Eigen::Vector3d zn = z.normalized();
    const Eigen::Vector3d xo = x - x.dot(zn) * zn;
    if (xo.norm() < 1e-9 * std::max(1.0, x.norm())) {
      ThrowJsonFieldError(source, xf, "a vector not parallel to z_axis", object["x_axis"]);
    }
    X.linear().col(0) = xo.normalized();
    X.linear().col(2) = zn;
    X.linear().col(1) = zn.cross(X.linear().col(0));
  }
  return X;
}

void RequireObject(const nlohmann::json& value, const std::string& source, const std::string& field) {
  if (!value.is_object()) ThrowJsonFieldError(source, field.empty() ? "(root)" : field, "an object", value);
}

const nlohmann::json& RequireArray(const nlohmann::json& value, const std::string& source, const std::string& field,
                                   bool non_empty, const char* what) {
  if (!value.is_array()) ThrowJsonFieldError(source, field, "an array", value);
  if (non_empty && value.empty()) ThrowJsonFieldError(source, field, std::string("at least one ") + what, value);
  return value;
}

double ReadPositive(const nlohmann::json& value, const std::string& source, const std::string& field) {
  const double v = ReadJsonNumber(value, source, field);
  if (!(v > 0.0)) ThrowJsonFieldError(source, field, "a number > 0", value);
  return v;
}

}  // namespace

RobotModel LoadRobotDescription(const std::filesystem::path& path, const RobotLoadOptions& options) {
  const std::string ext = LowerExtension(path);
  if (ext != ".urdf" && ext != ".xml" && ext != ".mjcf") {
    throw InputError(path.string() + ": unsupported robot description '" + ext +
                     "': expected .urdf (URDF) or .xml/.mjcf (MJCF)");
  }
  const std::string text = ReadFileBytes(path);
  const std::filesystem::path base_dir = path.parent_path();
  if (ext == ".urdf") return ParseUrdf(text, path.string(), base_dir, options);
  return ParseMjcf(text, path.string(), base_dir, options);
}

namespace {

// The robot file's "description": relative to the robot file, or "shared:<path>".
std::filesystem::path DescriptionPath(const nlohmann::json& root, const std::string& source,
                                      const std::filesystem::path& base_dir, const RobotLoadOptions& options) {
  const std::string description =
      ReadJsonNonEmptyString(RequireJsonField(root, source, "", "description"), source, "description");
  if (description.rfind("shared:", 0) == 0) return (ResolveSharedDataDir(options) / description.substr(7)).lexically_normal();
  return ResolveRelative(base_dir, description);
}

}  // namespace

std::vector<std::filesystem::path> ListRobotFiles(const std::filesystem::path& path, const RobotLoadOptions& options) {
  const std::string source = path.string();
  const nlohmann::json root = ParseJsonDocument(ReadFileBytes(path), source);
  RequireObject(root, source, "");
  return {path, DescriptionPath(root, source, path.parent_path(), options)};
}

RobotModel ParseRobot(std::string_view json_text, const std::string& source, const std::filesystem::path& base_dir,
                      const RobotLoadOptions& options) {
  const nlohmann::json root = ParseJsonDocument(json_text, source);
  RequireObject(root, source, "");
  CheckJsonKeys(root, source, "", {"format", "version", "name", "notes", "description", "velocity_limits", "hand", "arm"});
  CheckJsonFormatVersion(root, source, "pbd-robot", 1);
  if (root.contains("notes")) ReadJsonString(root["notes"], source, "notes");
  if (!root.contains("hand") && !root.contains("arm")) {
    throw InputError(source + ": expected a \"hand\" or an \"arm\" declaration, got neither");
  }

  // Velocity limits: defaults for joints the description gives none, and per-joint overrides.
  RobotLoadOptions load = options;
  std::map<std::string, double> joint_velocity;
  if (root.contains("velocity_limits")) {
    const nlohmann::json& v = root["velocity_limits"];
    RequireObject(v, source, "velocity_limits");
    CheckJsonKeys(v, source, "velocity_limits", {"default_revolute", "default_prismatic", "joints"});
    if (v.contains("default_revolute")) {
      load.default_revolute_velocity = ReadPositive(v["default_revolute"], source, "velocity_limits.default_revolute");
    }
    if (v.contains("default_prismatic")) {
      load.default_prismatic_velocity =
          ReadPositive(v["default_prismatic"], source, "velocity_limits.default_prismatic");
    }
    if (v.contains("joints")) {
      RequireObject(v["joints"], source, "velocity_limits.joints");
      for (auto it = v["joints"].begin(); it != v["joints"].end(); ++it) {
        joint_velocity[it.key()] = ReadPositive(it.value(), source, "velocity_limits.joints." + it.key());
      }
    }
  }

  const std::filesystem::path description_path = DescriptionPath(root, source, base_dir, load);
  const RobotModel base = LoadRobotDescription(description_path, load);
  const std::string description_name = description_path.filename().string();

  std::vector<RobotJoint> joints = base.joints();
  for (const auto& entry : joint_velocity) {
    const std::string& name = entry.first;
    const double velocity = entry.second;
    auto it = std::find_if(joints.begin(), joints.end(), [&](const RobotJoint& j) { return j.name == name; });
    if (it == joints.end()) {
      ThrowJsonFieldError(source, "velocity_limits.joints", "joint names of " + description_name, nlohmann::json(name));
    }
    if (it->type == RobotJointType::kFixed) {
      ThrowJsonFieldError(source, "velocity_limits.joints." + name, "a movable joint", nlohmann::json(name));
    }
    it->velocity_limit = velocity;
  }

  std::optional<RobotHandDeclaration> hand;
  if (root.contains("hand")) {
    const nlohmann::json& h = root["hand"];
    RequireObject(h, source, "hand");
    CheckJsonKeys(h, source, "hand", {"fingers", "palm_links", "pivot"});
    hand.emplace();
    const nlohmann::json& fingers =
        RequireArray(RequireJsonField(h, source, "hand", "fingers"), source, "hand.fingers", true, "finger");
    for (size_t f = 0; f < fingers.size(); ++f) {
      const std::string where = "hand.fingers[" + std::to_string(f) + "]";
      const nlohmann::json& item = fingers[f];
      RequireObject(item, source, where);
      CheckJsonKeys(item, source, where, {"name", "role", "links", "tip_link", "tip_point", "tip_radius"});
      RobotFinger finger;
      finger.name = ReadJsonNonEmptyString(RequireJsonField(item, source, where, "name"), source, where + ".name");
      const nlohmann::json& role = RequireJsonField(item, source, where, "role");
      const std::string role_name = ReadJsonString(role, source, where + ".role");
      if (role_name == "primary") {
        finger.role = RobotFingerRole::kPrimary;
      } else if (role_name == "secondary") {
        finger.role = RobotFingerRole::kSecondary;
      } else {
        ThrowJsonFieldError(source, where + ".role", "\"primary\" or \"secondary\"", role);
      }
      const nlohmann::json& links =
          RequireArray(RequireJsonField(item, source, where, "links"), source, where + ".links", true, "link");
      for (size_t k = 0; k < links.size(); ++k) {
        finger.links.push_back(
            ReadLinkName(links[k], source, where + ".links[" + std::to_string(k) + "]", base, description_name));
      }
      finger.tip_link = item.contains("tip_link")
                            ? ReadLinkName(item["tip_link"], source, where + ".tip_link", base, description_name)
                            : finger.links.back();
      finger.p_LT = ReadJsonVector3(RequireJsonField(item, source, where, "tip_point"), source, where + ".tip_point");
      finger.tip_radius = ReadJsonNumber(RequireJsonField(item, source, where, "tip_radius"), source, where + ".tip_radius");
      if (finger.tip_radius < 0.0) ThrowJsonFieldError(source, where + ".tip_radius", "a number >= 0 (m)", item["tip_radius"]);
      hand->fingers.push_back(finger);
    }
    const bool has_primary = std::any_of(hand->fingers.begin(), hand->fingers.end(),
                                         [](const RobotFinger& f) { return f.role == RobotFingerRole::kPrimary; });
    if (!has_primary) ThrowJsonFieldError(source, "hand.fingers", "at least one finger with role \"primary\"", fingers);
    const nlohmann::json& palm =
        RequireArray(RequireJsonField(h, source, "hand", "palm_links"), source, "hand.palm_links", true, "link");
    for (size_t k = 0; k < palm.size(); ++k) {
      hand->palm_links.push_back(
          ReadLinkName(palm[k], source, "hand.palm_links[" + std::to_string(k) + "]", base, description_name));
    }
    const nlohmann::json& pivot = RequireJsonField(h, source, "hand", "pivot");
    RequireObject(pivot, source, "hand.pivot");
    CheckJsonKeys(pivot, source, "hand.pivot", {"link", "position", "rpy", "x_axis", "z_axis"});
    hand->pivot_link =
        ReadLinkName(RequireJsonField(pivot, source, "hand.pivot", "link"), source, "hand.pivot.link", base, description_name);
    hand->X_LP = ReadPose(pivot, source, "hand.pivot");
  }

  std::optional<RobotArmDeclaration> arm;
  if (root.contains("arm")) {
    const nlohmann::json& a = root["arm"];
    RequireObject(a, source, "arm");
    CheckJsonKeys(a, source, "arm", {"flange_link", "position", "rpy", "x_axis", "z_axis"});
    arm.emplace();
    arm->flange_link =
        ReadLinkName(RequireJsonField(a, source, "arm", "flange_link"), source, "arm.flange_link", base, description_name);
    arm->X_LF = ReadPose(a, source, "arm");
  }

  const std::string name =
      root.contains("name") ? ReadJsonNonEmptyString(root["name"], source, "name") : base.name();
  return RobotModel::Make(name, base.links(), std::move(joints), std::move(hand), std::move(arm), source);
}

RobotModel LoadRobot(const std::filesystem::path& path, const RobotLoadOptions& options) {
  const std::string text = ReadFileBytes(path);
  return ParseRobot(text, path.string(), path.parent_path(), options);
}

}  // namespace pbd

#pragma once
// Strict reading of pbd's own JSON files (io/ internal): every accessor names the file and the
// field's path in its InputError ("<source>: field 'results.subtasks[0].grasp_frame': expected an
// integer, got \"x\""). Shared by io/session_json.cc and io/translation_json.cc.

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "io/json_fields.h"

namespace pbd::detail {

using nlohmann::json;

class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  const json& Field(const json& obj, const std::string& path, const std::string& key) const {
    return RequireJsonField(obj, source_, path, key);
  }
  void Keys(const json& obj, const std::string& path, const std::set<std::string>& allowed) const {
    if (!obj.is_object()) ThrowJsonFieldError(source_, path.empty() ? "(root)" : path, "an object", obj);
    CheckJsonKeys(obj, source_, path, allowed);
  }
  double Num(const json& obj, const std::string& path, const std::string& key) const {
    return ReadJsonNumber(Field(obj, path, key), source_, JoinJsonPath(path, key));
  }
  // A number or null (null: NaN).
  double NumOrNull(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = Field(obj, path, key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    return ReadJsonNumber(v, source_, JoinJsonPath(path, key));
  }
  int Int(const json& v, const std::string& field) const {
    if (!v.is_number_integer()) ThrowJsonFieldError(source_, field, "an integer", v);
    const auto i = v.get<long long>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) {
      ThrowJsonFieldError(source_, field, "an integer", v);
    }
    return static_cast<int>(i);
  }
  int Int(const json& obj, const std::string& path, const std::string& key) const {
    return Int(Field(obj, path, key), JoinJsonPath(path, key));
  }
  bool Bool(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = Field(obj, path, key);
    if (!v.is_boolean()) ThrowJsonFieldError(source_, JoinJsonPath(path, key), "true or false", v);
    return v.get<bool>();
  }
  std::string Str(const json& obj, const std::string& path, const std::string& key) const {
    return ReadJsonString(Field(obj, path, key), source_, JoinJsonPath(path, key));
  }
  Eigen::Vector3d Vec(const json& obj, const std::string& path, const std::string& key) const {
    return ReadJsonVector3(Field(obj, path, key), source_, JoinJsonPath(path, key));
  }
  const json& Array(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = Field(obj, path, key);
    if (!v.is_array()) ThrowJsonFieldError(source_, JoinJsonPath(path, key), "an array", v);
    return v;
  }
  std::vector<int> Ints(const json& v, const std::string& field) const {
    if (!v.is_array()) ThrowJsonFieldError(source_, field, "an array of integers", v);
    std::vector<int> out;
    for (size_t i = 0; i < v.size(); ++i) out.push_back(Int(v[i], field + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::vector<std::string> Strings(const json& obj, const std::string& path, const std::string& key) const {
    const json& a = Array(obj, path, key);
    std::vector<std::string> out;
    for (size_t i = 0; i < a.size(); ++i) {
      out.push_back(ReadJsonString(a[i], source_, JoinJsonPath(path, key) + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  std::string Item(const std::string& path, const std::string& key, size_t i) const {
    return JoinJsonPath(path, key) + "[" + std::to_string(i) + "]";
  }
  std::optional<Eigen::Isometry3d> OptionalPose(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = Field(obj, path, key);
    if (v.is_null()) return std::nullopt;
    const std::string p = JoinJsonPath(path, key);
    Keys(v, p, {"position", "quaternion"});
    const json& qj = Field(v, p, "quaternion");
    if (!qj.is_array() || qj.size() != 4) ThrowJsonFieldError(source_, JoinJsonPath(p, "quaternion"), "[w, x, y, z]", qj);
    double q[4];
    for (int i = 0; i < 4; ++i) q[i] = ReadJsonNumber(qj[i], source_, JoinJsonPath(p, "quaternion"));
    Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    if (std::abs(quat.norm() - 1.0) > 1e-6) {
      ThrowJsonFieldError(source_, JoinJsonPath(p, "quaternion"), "a unit quaternion", qj);
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = quat.normalized().toRotationMatrix();
    X.translation() = Vec(v, p, "position");
    return X;
  }
  /// A pose as WriteJsonExactPose writes it.
  Eigen::Isometry3d ExactPose(const json& obj, const std::string& path, const std::string& key) const {
    const std::string p = JoinJsonPath(path, key);
    const json& v = Field(obj, path, key);
    if (!v.is_object()) ThrowJsonFieldError(source_, p, "a pose {position, rotation}", v);
    Keys(v, p, {"position", "rotation"});
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = ReadJsonRotationMatrix(Field(v, p, "rotation"), source_, JoinJsonPath(p, "rotation"));
    X.translation() = Vec(v, p, "position");
    return X;
  }
  const std::string& source() const { return source_; }

 protected:
  std::string source_;
};

}  // namespace pbd::detail

#include "io/json_fields.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace pbd {

using nlohmann::json;

const UnitScales kJsonLengthUnits = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}};
const UnitScales kJsonAngleUnits = {{"rad", 1.0}, {"deg", kPi / 180.0}};
const UnitScales kJsonTimeUnits = {{"s", 1.0}, {"ms", 0.001}};

std::string DescribeJsonValue(const json& value) {
  // Structured values are summarised unless small and flat (dump() recurses; inputs may nest deeply).
  if (value.is_structured()) {
    bool flat = value.size() <= 4;
    for (const json& v : value) flat = flat && v.is_primitive();
    if (!flat) return value.is_array() ? "an array of " + std::to_string(value.size()) + " items" : "an object";
  }
  std::string s = value.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

void ThrowJsonFieldError(const std::string& source, const std::string& field, const std::string& expected,
                         const json& got) {
  throw InputError(source + ": field '" + field + "': expected " + expected + ", got " + DescribeJsonValue(got));
}

json ParseJsonDocument(std::string_view text, const std::string& source) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    throw InputError(source + ": invalid JSON: " + e.what());
  }
}

void CheckJsonKeys(const json& object, const std::string& source, const std::string& where,
                   const std::set<std::string>& allowed) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (allowed.count(it.key()) == 0) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(source + ": " + (where.empty() ? "" : "field '" + where + "': ") +
                       "unknown key '" + it.key() + "', expected one of " + list);
    }
  }
}

std::string JoinJsonPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

const json& RequireJsonField(const json& object, const std::string& source, const std::string& parent,
                             const std::string& key) {
  const auto it = object.find(key);
  if (it == object.end()) {
    throw InputError(source + ": missing field '" + JoinJsonPath(parent, key) + "'");
  }
  return *it;
}

double ReadJsonNumber(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_number()) ThrowJsonFieldError(source, field, "a number", value);
  const double v = value.get<double>();
  if (!std::isfinite(v)) ThrowJsonFieldError(source, field, "a finite number", value);
  return v;
}

std::string ReadJsonString(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_string()) ThrowJsonFieldError(source, field, "a string", value);
  return value.get<std::string>();
}

std::string ReadJsonNonEmptyString(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_string() || value.get<std::string>().empty()) {
    ThrowJsonFieldError(source, field, "a non-empty string", value);
  }
  return value.get<std::string>();
}

Eigen::Vector3d ReadJsonVector3(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_array() || value.size() != 3) ThrowJsonFieldError(source, field, "an array of 3 numbers", value);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = ReadJsonNumber(value[static_cast<size_t>(i)], source, field);
  return v;
}

Eigen::Matrix3d ReadJsonRotationMatrix(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_array() || value.size() != 3) ThrowJsonFieldError(source, field, "3 rows of 3 numbers", value);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) R.row(r) = ReadJsonVector3(value[static_cast<size_t>(r)], source, field).transpose();
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0) {
    throw InputError(source + ": field '" + field + "': expected a rotation (orthonormal, det +1)");
  }
  return R;
}

double ReadJsonUnitScale(const json& value, const std::string& source, const std::string& field,
                         const UnitScales& units) {
  std::string list;
  for (const auto& u : units) list += (list.empty() ? "" : ", ") + ("\"" + u.first + "\"");
  if (value.is_string()) {
    for (const auto& u : units) {
      if (value.get<std::string>() == u.first) return u.second;
    }
  }
  ThrowJsonFieldError(source, field, "one of " + list, value);
}

Handedness ReadJsonHandedness(const json& value, const std::string& source, const std::string& field) {
  if (value == "right") return Handedness::kRight;
  if (value == "left") return Handedness::kLeft;
  ThrowJsonFieldError(source, field, "\"right\" or \"left\"", value);
}

void CheckJsonFormatVersion(const json& root, const std::string& source, const std::string& format,
                            int version) {
  const json& f = RequireJsonField(root, source, "", "format");
  if (f != format) ThrowJsonFieldError(source, "format", "\"" + format + "\"", f);
  const json& v = RequireJsonField(root, source, "", "version");
  if (v != version) ThrowJsonFieldError(source, "version", std::to_string(version), v);
}

nlohmann::ordered_json WriteJsonNumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json WriteJsonInts(const std::vector<int>& values) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i : values) a.push_back(i);
  return a;
}

nlohmann::ordered_json WriteJsonStrings(const std::vector<std::string>& values) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const std::string& s : values) a.push_back(s);
  return a;
}

namespace {

void AppendReadable(const nlohmann::ordered_json& v, int indent, std::string* out) {
  const auto pad = [&](int n) { out->append(static_cast<std::size_t>(n), ' '); };
  if (v.is_object()) {
    if (v.empty()) {
      out->append("{}");
      return;
    }
    out->append("{\n");
    std::size_t i = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++i) {
      pad(indent + 2);
      out->append(nlohmann::ordered_json(it.key()).dump());
      out->append(": ");
      AppendReadable(it.value(), indent + 2, out);
      out->append(i + 1 < v.size() ? ",\n" : "\n");
    }
    pad(indent);
    out->push_back('}');
  } else if (v.is_array()) {
    if (v.empty()) {
      out->append("[]");
      return;
    }
    const bool flat = std::all_of(v.begin(), v.end(), [](const nlohmann::ordered_json& e) { return e.is_primitive(); });
    if (flat) {
      out->push_back('[');
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i > 0) out->append(", ");
        out->append(v[i].dump());
      }
      out->push_back(']');
      return;
    }
    out->append("[\n");
    for (std::size_t i = 0; i < v.size(); ++i) {
      pad(indent + 2);
      AppendReadable(v[i], indent + 2, out);
      out->append(i + 1 < v.size() ? ",\n" : "\n");
    }
    pad(indent);
    out->push_back(']');
  } else {
    out->append(v.dump());
  }
}

}  // namespace

std::string DumpJsonReadable(const nlohmann::ordered_json& value) {
  std::string out;
  AppendReadable(value, 0, &out);
  out.push_back('\n');
  return out;
}

nlohmann::ordered_json WriteJsonVector3(const Eigen::Vector3d& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

nlohmann::ordered_json WriteJsonExactPose(const Eigen::Isometry3d& X) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(nlohmann::ordered_json::array({X.linear()(r, 0), X.linear()(r, 1), X.linear()(r, 2)}));
  return {{"position", WriteJsonVector3(X.translation())}, {"rotation", rows}};
}

nlohmann::ordered_json WriteJsonPose(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  nlohmann::ordered_json j;
  j["position"] = WriteJsonVector3(X.translation());
  j["quaternion"] = nlohmann::ordered_json::array({q.w(), q.x(), q.y(), q.z()});
  return j;
}

nlohmann::ordered_json WriteBreakpointJson(const Breakpoint& b) {
  using nlohmann::ordered_json;
  ordered_json o;
  o["frame"] = b.frame;
  o["t"] = b.t;
  o["kind"] = PhaseName(b.kind);
  o["subtask"] = b.subtask;
  o["delta_objective"] = WriteJsonNumberOrNull(b.delta_objective);
  o["relative_margin"] = WriteJsonNumberOrNull(b.relative_margin);
  o["alternative_frame"] = b.alternative_frame < 0 ? ordered_json(nullptr) : ordered_json(b.alternative_frame);
  o["low_confidence"] = b.low_confidence;
  o["stiller_candidate"] = b.stiller_candidate < 0 ? ordered_json(nullptr) : ordered_json(b.stiller_candidate);
  return o;
}

}  // namespace pbd

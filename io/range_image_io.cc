#include "io/range_image_io.h"

#include "io/content_hash.h"

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "io/file_util.h"
#include "io/json_fields.h"

namespace pbd {
namespace {

constexpr const char* kRangeImageFormat = "pbd-range-image";

std::string DepthFormatOf(const std::string& name, const std::string& source) {
  const std::string ext = LowerExtension(name);
  if (ext == ".png") return "png";
  if (ext == ".tif" || ext == ".tiff") return "tiff";
  throw InputError(source + ": field 'depth': expected a .png or .tif/.tiff file name, got '" + name + "'");
}

struct Sidecar {
  RangeImage image;
  std::string depth_name;
};

Sidecar ParseSidecar(std::string_view text, const std::string& source) {
  const nlohmann::json root = ParseJsonDocument(text, source);
  if (!root.is_object()) ThrowJsonFieldError(source, "(root)", "an object", root);
  CheckJsonKeys(root, source, "", {"format", "version", "depth", "width", "height", "intrinsics", "camera_pose", "units"});
  CheckJsonFormatVersion(root, source, kRangeImageFormat, 1);
  Sidecar s;
  s.depth_name = ReadJsonNonEmptyString(RequireJsonField(root, source, "", "depth"), source, "depth");
  const auto ReadInt = [&](const char* key) {
    const nlohmann::json& v = RequireJsonField(root, source, "", key);
    if (!v.is_number_integer() && !v.is_number_unsigned()) ThrowJsonFieldError(source, key, "an integer 1..16384", v);
    const long long n = v.get<long long>();
    if (n < 1 || n > 16384) ThrowJsonFieldError(source, key, "an integer 1..16384", v);
    return static_cast<int>(n);
  };
  s.image.width = ReadInt("width");
  s.image.height = ReadInt("height");
  double length = 1.0;
  if (root.contains("units")) {
    const nlohmann::json& u = root["units"];
    if (!u.is_object()) ThrowJsonFieldError(source, "units", "an object", u);
    CheckJsonKeys(u, source, "units", {"length"});
    if (u.contains("length")) length = ReadJsonUnitScale(u["length"], source, "units.length", kJsonLengthUnits);
  }
  const nlohmann::json& K = RequireJsonField(root, source, "", "intrinsics");
  if (!K.is_object()) ThrowJsonFieldError(source, "intrinsics", "an object", K);
  CheckJsonKeys(K, source, "intrinsics", {"fx", "fy", "cx", "cy"});
  s.image.intrinsics.fx = ReadJsonNumber(RequireJsonField(K, source, "intrinsics", "fx"), source, "intrinsics.fx");
  s.image.intrinsics.fy = ReadJsonNumber(RequireJsonField(K, source, "intrinsics", "fy"), source, "intrinsics.fy");
  s.image.intrinsics.cx = ReadJsonNumber(RequireJsonField(K, source, "intrinsics", "cx"), source, "intrinsics.cx");
  s.image.intrinsics.cy = ReadJsonNumber(RequireJsonField(K, source, "intrinsics", "cy"), source, "intrinsics.cy");
  if (!(s.image.intrinsics.fx > 0)) ThrowJsonFieldError(source, "intrinsics.fx", "a positive number", K["fx"]);
  if (!(s.image.intrinsics.fy > 0)) ThrowJsonFieldError(source, "intrinsics.fy", "a positive number", K["fy"]);
  const nlohmann::json& P = RequireJsonField(root, source, "", "camera_pose");
  if (!P.is_object()) ThrowJsonFieldError(source, "camera_pose", "an object", P);
  CheckJsonKeys(P, source, "camera_pose", {"position", "quaternion"});
  const Eigen::Vector3d p =
      length * ReadJsonVector3(RequireJsonField(P, source, "camera_pose", "position"), source, "camera_pose.position");
  const nlohmann::json& q = RequireJsonField(P, source, "camera_pose", "quaternion");
  if (!q.is_array() || q.size() != 4) ThrowJsonFieldError(source, "camera_pose.quaternion", "an array of 4 numbers [w, x, y, z]", q);
  double w[4];
  for (size_t i = 0; i < 4; ++i) w[i] = ReadJsonNumber(q[i], source, "camera_pose.quaternion[" + std::to_string(i) + "]");
  Eigen::Quaterniond quat(w[0], w[1], w[2], w[3]);
  if (!(std::abs(quat.norm() - 1.0) < 1e-3)) {
    ThrowJsonFieldError(source, "camera_pose.quaternion", "a unit quaternion (norm within 1e-3 of 1)", q);
  }
  s.image.X_WC = Eigen::Isometry3d::Identity();
  s.image.X_WC.linear() = quat.normalized().toRotationMatrix();
  s.image.X_WC.translation() = p;
  return s;
}

RangeImage Decode(Sidecar s, std::string_view bytes, const std::string& format, const std::string& source) {
  const std::string where = source + ": depth '" + s.depth_name + "'";
  if (bytes.empty()) throw InputError(where + ": expected a " + format + " image, got an empty file");
  cv::Mat m;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    m = cv::imdecode(buf, cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception&) {
    m = cv::Mat();
  }
  if (m.empty()) throw InputError(where + ": expected a decodable " + format + " image");
  if (m.channels() != 1) {
    throw InputError(where + ": expected a single-channel image, got " + std::to_string(m.channels()) + " channels");
  }
  if (m.cols != s.image.width || m.rows != s.image.height) {
    throw InputError(where + ": expected " + std::to_string(s.image.width) + "x" + std::to_string(s.image.height) +
                     " pixels (width, height from the sidecar), got " + std::to_string(m.cols) + "x" + std::to_string(m.rows));
  }
  RangeImage& img = s.image;
  img.depth.assign(static_cast<size_t>(img.width) * static_cast<size_t>(img.height), std::nanf(""));
  if (format == "png") {
    if (m.depth() != CV_16U) throw InputError(where + ": expected a 16-bit PNG of depth in millimetres");
    for (int v = 0; v < m.rows; ++v) {
      const auto* row = m.ptr<std::uint16_t>(v);
      for (int u = 0; u < m.cols; ++u) {
        if (row[u] != 0) img.depth[static_cast<size_t>(v) * static_cast<size_t>(img.width) + static_cast<size_t>(u)] = 0.001f * row[u];
      }
    }
  } else {
    if (m.depth() != CV_32F) throw InputError(where + ": expected a 32-bit float TIFF of depth in metres");
    for (int v = 0; v < m.rows; ++v) {
      const auto* row = m.ptr<float>(v);
      for (int u = 0; u < m.cols; ++u) {
        const float z = row[u];
        if (std::isfinite(z) && z > 0) img.depth[static_cast<size_t>(v) * static_cast<size_t>(img.width) + static_cast<size_t>(u)] = z;
      }
    }
  }
  ValidateRangeImage(img, source);
  return img;
}

}  // namespace

RangeImage ParseRangeImage(std::string_view sidecar_json, std::string_view depth_bytes, std::string_view depth_format,
                           const std::string& source) {
  const std::string format(depth_format);
  if (format != "png" && format != "tiff") {
    throw InputError(source + ": depth format: expected \"png\" or \"tiff\", got \"" + format + "\"");
  }
  return Decode(ParseSidecar(sidecar_json, source), depth_bytes, format, source);
}

RangeImage LoadRangeImage(const std::filesystem::path& path) {
  std::filesystem::path sidecar = path;
  if (LowerExtension(path) != ".json") sidecar.replace_extension(".json");
  const std::string source = sidecar.string();
  Sidecar s = ParseSidecar(ReadFileBytes(sidecar), source);
  const std::string format = DepthFormatOf(s.depth_name, source);
  const std::filesystem::path depth_path = ResolveRelative(sidecar.parent_path(), s.depth_name);
  const std::string bytes = ReadFileBytes(depth_path);
  return Decode(std::move(s), bytes, format, source);
}

std::string CalcRangeImageHash(const std::filesystem::path& path) {
  std::filesystem::path sidecar = path;
  if (LowerExtension(path) != ".json") sidecar.replace_extension(".json");
  const std::string source = sidecar.string();
  const std::string text = ReadFileBytes(sidecar);
  const Sidecar s = ParseSidecar(text, source);
  DepthFormatOf(s.depth_name, source);
  const std::string bytes = ReadFileBytes(ResolveRelative(sidecar.parent_path(), s.depth_name));
  return CalcContentHash(CalcContentHash(text) + "|" + CalcContentHash(bytes));
}

void SaveRangeImage(const RangeImage& image, const std::filesystem::path& path, RangeDepthEncoding encoding,
                    bool strict) {
  const std::string source = path.string();
  if (LowerExtension(path) != ".json") {
    throw InputError(source + ": expected a sidecar path ending in .json");
  }
  ValidateRangeImage(image, source);
  const bool png = encoding == RangeDepthEncoding::kPng16Millimetres;
  std::filesystem::path depth_path = path;
  depth_path.replace_extension(png ? ".png" : ".tiff");
  std::vector<uchar> bytes;
  if (png) {
    cv::Mat m(image.height, image.width, CV_16U);
    for (int v = 0; v < image.height; ++v) {
      for (int u = 0; u < image.width; ++u) {
        const float z = image.at(u, v);
        std::uint16_t mm = 0;
        if (!std::isnan(z)) {
          const double r = std::round(1000.0 * z);
          if (r >= 1 && r <= 65535) {
            mm = static_cast<std::uint16_t>(r);
          } else if (strict) {
            throw InputError(source + ": depth at pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                             "): expected 0.001..65.535 m for a 16-bit millimetre PNG, got " + FormatNumber(z));
          }
        }
        m.at<std::uint16_t>(v, u) = mm;
      }
    }
    cv::imencode(".png", m, bytes);
  } else {
    cv::Mat m(image.height, image.width, CV_32F, const_cast<float*>(image.depth.data()));
    cv::imencode(".tiff", m, bytes);
  }
  nlohmann::ordered_json j;
  j["format"] = kRangeImageFormat;
  j["version"] = 1;
  j["depth"] = depth_path.filename().string();
  j["width"] = image.width;
  j["height"] = image.height;
  j["intrinsics"] = {{"fx", image.intrinsics.fx}, {"fy", image.intrinsics.fy}, {"cx", image.intrinsics.cx}, {"cy", image.intrinsics.cy}};
  const Eigen::Quaterniond q(image.X_WC.linear());
  const Eigen::Vector3d t = image.X_WC.translation();
  j["camera_pose"] = {{"position", {t.x(), t.y(), t.z()}}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
  j["units"] = {{"length", "m"}};
  WriteFileAtomic(depth_path, std::string(bytes.begin(), bytes.end()));
  WriteFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace pbd

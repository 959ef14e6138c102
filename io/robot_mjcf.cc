// MJCF reader, the kinematic subset (docs/robots.md "MJCF"): <compiler angle meshdir assetdir
// eulerseq autolimits>, <default> classes (nested, with childclass), <asset> meshes and materials,
// the <worldbody> body tree with hinge and slide joints and box/sphere/cylinder/capsule/mesh geoms,
// and <equality><joint> constraints with a linear polynomial (→ RobotMimic). Everything else
// (inertia, actuators, tendons, contact, sensors, sites, cameras, lights, connect/weld
// constraints) is ignored on purpose; <include>, <frame>, <replicate> and ball joints are refused.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <tinyxml2.h>

#include "core/error.h"
#include "io/robot_description.h"
#include "io/robot_io_internal.h"
#include "core/units.h"

namespace pbd {
namespace {

using tinyxml2::XMLElement;
using AttributeMap = std::map<std::string, std::string>;

struct DefaultClass {
  std::map<std::string, AttributeMap> elements;  // tag → attribute → value
};

struct MeshAsset {
  std::filesystem::path file;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

class MjcfReader {
 public:
  MjcfReader(const std::string& source, const std::filesystem::path& base_dir, const RobotLoadOptions& options)
      : source_(source), base_dir_(base_dir), options_(options) {}

  RobotModel Read(std::string_view text) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      throw InputError(source_ + ":" + std::to_string(doc.ErrorLineNum()) + ": invalid XML: " + doc.ErrorName());
    }
    const XMLElement* root = doc.RootElement();
    if (root == nullptr || std::string(root->Name()) != "mujoco") {
      throw InputError(source_ + ": expected a <mujoco> root element, got " +
                       (root == nullptr ? std::string("none") : "<" + std::string(root->Name()) + ">"));
    }
    RefuseUnsupported(root);
    const std::string model_name = Text(root, "model");
    for (const XMLElement* e = root->FirstChildElement("compiler"); e != nullptr; e = e->NextSiblingElement("compiler")) {
      ReadCompiler(e);
    }
    classes_["main"] = DefaultClass{};
    for (const XMLElement* e = root->FirstChildElement("default"); e != nullptr; e = e->NextSiblingElement("default")) {
      ReadDefault(e, "main", true);
    }
    for (const XMLElement* e = root->FirstChildElement("asset"); e != nullptr; e = e->NextSiblingElement("asset")) {
      ReadAssets(e);
    }
    RobotLink world;
    world.name = "world";
    links_.push_back(world);
    for (const XMLElement* wb = root->FirstChildElement("worldbody"); wb != nullptr;
         wb = wb->NextSiblingElement("worldbody")) {
      for (const XMLElement* g = wb->FirstChildElement("geom"); g != nullptr; g = g->NextSiblingElement("geom")) {
        AddGeom(g, 0, "main", "world");
      }
      for (const XMLElement* b = wb->FirstChildElement("body"); b != nullptr; b = b->NextSiblingElement("body")) {
        AddBody(b, 0, "main", true);
      }
    }
    for (const XMLElement* eq = root->FirstChildElement("equality"); eq != nullptr;
         eq = eq->NextSiblingElement("equality")) {
      for (const XMLElement* j = eq->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
        AddJointEquality(j);
      }
    }
    return RobotModel::Make(model_name.empty() ? "mjcf" : model_name, std::move(links_), std::move(joints_),
                            std::nullopt, std::nullopt, source_);
  }

 private:
  // ---- messages and attributes -------------------------------------------------------------

  std::string Where(const XMLElement* e) const {
    std::string w = source_ + ":" + std::to_string(e->GetLineNum()) + ": <" + e->Name();
    const char* name = e->Attribute("name");
    if (name != nullptr) {
      w += " name='";
      w += robot_io::OneLine(name);
      w += "'";
    }
    return w + ">";
  }

  [[noreturn]] void FailAttr(const XMLElement* e, const std::string& attr, const std::string& expected,
                             const std::string& got) const {
    throw InputError(Where(e) + ": attribute '" + attr + "': expected " + expected + ", got '" + robot_io::OneLine(got) + "'");
  }

  static std::string Text(const XMLElement* e, const char* attr) {
    const char* v = e->Attribute(attr);
    return v == nullptr ? "" : v;
  }

  void RefuseUnsupported(const XMLElement* e) const {
    for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      if (tag == "include" || tag == "frame" || tag == "replicate") {
        throw InputError(Where(c) + ": unsupported element: expected the kinematic subset of MJCF (docs/robots.md)");
      }
      RefuseUnsupported(c);
    }
  }

  const DefaultClass& Class(const XMLElement* e, const std::string& name, const char* attr = "class") const {
    const auto it = classes_.find(name);
    if (it == classes_.end()) FailAttr(e, attr, "a <default> class", name);
    return it->second;
  }

  // The value of `attr` on `e` (tag `tag`), else from its class's defaults; nullopt when neither.
  std::optional<std::string> Get(const XMLElement* e, const std::string& tag, const std::string& attr,
                                 const std::string& class_name) const {
    const char* own = e->Attribute(attr.c_str());
    if (own != nullptr) return std::string(own);
    const DefaultClass& cls = Class(e, class_name);
    const auto t = cls.elements.find(tag);
    if (t == cls.elements.end()) return std::nullopt;
    const auto a = t->second.find(attr);
    if (a == t->second.end()) return std::nullopt;
    return a->second;
  }

  std::vector<double> Numbers(const XMLElement* e, const std::string& attr, const std::string& text, size_t min_count,
                              size_t max_count) const {
    std::vector<double> values;
    const char* p = text.c_str();
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v)) {
        FailAttr(e, attr, min_count == max_count ? std::to_string(min_count) + " finite numbers" : "finite numbers", text);
      }
      values.push_back(v);
      p = end;
    }
    if (values.size() < min_count || values.size() > max_count) {
      const std::string expected = min_count == max_count
                                       ? std::to_string(min_count) + " numbers"
                                       : std::to_string(min_count) + " to " + std::to_string(max_count) + " numbers";
      FailAttr(e, attr, expected, text);
    }
    return values;
  }

  Eigen::Vector3d Vector3(const XMLElement* e, const std::string& attr, const std::string& text) const {
    const std::vector<double> v = Numbers(e, attr, text, 3, 3);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  bool Bool(const XMLElement* e, const std::string& attr, const std::string& text) const {
    if (text == "true") return true;
    if (text == "false") return false;
    FailAttr(e, attr, "true or false", text);
  }

  double Angle(double value) const { return degrees_ ? value * kPi / 180.0 : value; }

  // ---- compiler, defaults, assets ----------------------------------------------------------

  void ReadCompiler(const XMLElement* e) {
    const std::string angle = Text(e, "angle");
    if (!angle.empty()) {
      if (angle != "degree" && angle != "radian") FailAttr(e, "angle", "degree or radian", angle);
      degrees_ = angle == "degree";
    }
    if (e->Attribute("meshdir") != nullptr) meshdir_ = Text(e, "meshdir");
    if (e->Attribute("assetdir") != nullptr) assetdir_ = Text(e, "assetdir");
    if (e->Attribute("autolimits") != nullptr) autolimits_ = Bool(e, "autolimits", Text(e, "autolimits"));
    if (e->Attribute("eulerseq") != nullptr) {
      const std::string seq = Text(e, "eulerseq");
      const bool ok = seq.size() == 3 && seq.find_first_not_of("xyzXYZ") == std::string::npos &&
                      (seq.find_first_of("xyz") == std::string::npos || seq.find_first_of("XYZ") == std::string::npos);
      if (!ok) FailAttr(e, "eulerseq", "3 of x, y, z (all lower or all upper case)", seq);
      eulerseq_ = seq;
    }
  }

  void ReadDefault(const XMLElement* e, const std::string& parent, bool top) {
    std::string name = Text(e, "class");
    if (top && name.empty()) name = "main";
    if (name.empty()) throw InputError(Where(e) + ": expected a class name");
    if (!(top && name == "main")) {
      if (classes_.count(name) != 0) FailAttr(e, "class", "a unique class name", name);
      classes_[name] = classes_[parent];
    }
    DefaultClass& cls = classes_[name];
    for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "default") continue;
      AttributeMap& attrs = cls.elements[c->Name()];
      for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a != nullptr; a = a->Next()) {
        attrs[a->Name()] = a->Value();
      }
    }
    for (const XMLElement* c = e->FirstChildElement("default"); c != nullptr; c = c->NextSiblingElement("default")) {
      ReadDefault(c, name, false);
    }
  }

  std::filesystem::path MeshDir() const {
    const std::string dir = !meshdir_.empty() ? meshdir_ : assetdir_;
    return dir.empty() ? base_dir_ : base_dir_ / dir;
  }

  void ReadAssets(const XMLElement* asset) {
    for (const XMLElement* m = asset->FirstChildElement("mesh"); m != nullptr; m = m->NextSiblingElement("mesh")) {
      const std::string cls = m->Attribute("class") != nullptr ? Text(m, "class") : "main";
      const std::optional<std::string> file = Get(m, "mesh", "file", cls);
      std::string name = Text(m, "name");
      if (!file.has_value()) {
        if (name.empty()) throw InputError(Where(m) + ": expected a name or a file");
        meshes_without_file_.insert(name);
        continue;
      }
      if (name.empty()) name = std::filesystem::path(*file).stem().string();
      MeshAsset mesh;
      const std::filesystem::path path(*file);
      mesh.file = (path.is_absolute() ? path : MeshDir() / path).lexically_normal();
      if (const auto scale = Get(m, "mesh", "scale", cls)) mesh.scale = Vector3(m, "scale", *scale);
      if (meshes_.count(name) != 0) FailAttr(m, "name", "a unique mesh name", name);
      meshes_[name] = mesh;
    }
    for (const XMLElement* m = asset->FirstChildElement("material"); m != nullptr;
         m = m->NextSiblingElement("material")) {
      const std::string cls = m->Attribute("class") != nullptr ? Text(m, "class") : "main";
      const std::string name = Text(m, "name");
      if (name.empty()) continue;
      if (const auto rgba = Get(m, "material", "rgba", cls)) {
        const std::vector<double> v = Numbers(m, "rgba", *rgba, 4, 4);
        materials_[name] = Eigen::Vector3d(v[0], v[1], v[2]);
      }
    }
  }

  // ---- poses -------------------------------------------------------------------------------

  Eigen::Matrix3d Orientation(const XMLElement* e, const std::string& tag, const std::string& cls) const {
    static const char* const kKinds[] = {"quat", "axisangle", "euler", "xyaxes", "zaxis"};
    // The element's own orientation wins over its class's (MuJoCo: one orientation per element).
    const XMLElement* holder = nullptr;
    std::string kind, text;
    int count = 0;
    for (const char* k : kKinds) {
      if (e->Attribute(k) != nullptr) {
        ++count;
        kind = k;
        text = e->Attribute(k);
        holder = e;
      }
    }
    if (count > 1) throw InputError(Where(e) + ": expected at most one of quat, axisangle, euler, xyaxes, zaxis");
    if (holder == nullptr) {
      for (const char* k : kKinds) {
        if (const auto v = Get(e, tag, k, cls)) {
          kind = k;
          text = *v;
          break;
        }
      }
    }
    if (kind.empty()) return Eigen::Matrix3d::Identity();
    if (kind == "quat") {
      const std::vector<double> v = Numbers(e, kind, text, 4, 4);
      Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
      if (q.norm() < 1e-12) FailAttr(e, kind, "a non-zero quaternion (w x y z)", text);
      return q.normalized().toRotationMatrix();
    }
    if (kind == "axisangle") {
      const std::vector<double> v = Numbers(e, kind, text, 4, 4);
      const Eigen::Vector3d axis(v[0], v[1], v[2]);
      if (axis.norm() < 1e-12) FailAttr(e, kind, "a non-zero axis and an angle", text);
      return Eigen::AngleAxisd(Angle(v[3]), axis.normalized()).toRotationMatrix();
    }
    if (kind == "euler") {
      const Eigen::Vector3d a = Vector3(e, kind, text);
      Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
      const bool intrinsic = eulerseq_[0] >= 'a';
      for (int i = 0; i < 3; ++i) {
        const char c = static_cast<char>(eulerseq_[static_cast<size_t>(i)] | 0x20);
        const Eigen::Vector3d axis = c == 'x' ? Eigen::Vector3d::UnitX() : c == 'y' ? Eigen::Vector3d::UnitY()
                                                                                    : Eigen::Vector3d::UnitZ();
        const Eigen::Matrix3d Ri = Eigen::AngleAxisd(Angle(a[i]), axis).toRotationMatrix();
        R = intrinsic ? Eigen::Matrix3d(R * Ri) : Eigen::Matrix3d(Ri * R);
      }
      return R;
    }
    if (kind == "xyaxes") {
      const std::vector<double> v = Numbers(e, kind, text, 6, 6);
      Eigen::Vector3d x(v[0], v[1], v[2]), y(v[3], v[4], v[5]);
      if (x.norm() < 1e-12) FailAttr(e, kind, "two independent axes", text);
      x.normalize();
      y -= x.dot(y) * x;
      if (y.norm() < 1e-12) FailAttr(e, kind, "two independent axes", text);
      y.normalize();
      Eigen::Matrix3d R;
      R << x, y, x.cross(y);
      return R;
    }
    const Eigen::Vector3d z = Vector3(e, kind, text);
    if (z.norm() < 1e-12) FailAttr(e, kind, "a non-zero axis", text);
    return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z.normalized()).toRotationMatrix();
  }

  Eigen::Isometry3d Pose(const XMLElement* e, const std::string& tag, const std::string& cls) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (const auto pos = Get(e, tag, "pos", cls)) X.translation() = Vector3(e, "pos", *pos);
    X.linear() = Orientation(e, tag, cls);
    return X;
  }

  // ---- bodies, joints, geoms ---------------------------------------------------------------

  void AddGeom(const XMLElement* g, int link, const std::string& childclass, const std::string& body_name) {
    const std::string cls = g->Attribute("class") != nullptr ? Text(g, "class") : childclass;
    std::string type = Get(g, "geom", "type", cls).value_or("");
    const std::optional<std::string> mesh_name = Get(g, "geom", "mesh", cls);
    if (type.empty()) type = mesh_name.has_value() ? "mesh" : "sphere";
    if (type == "plane" || type == "hfield" || type == "ellipsoid" || type == "sdf") return;  // ignored on purpose
    RobotGeometry geometry;
    geometry.X_LG = Pose(g, "geom", cls);
    std::vector<double> size = {0, 0, 0};
    if (const auto s = Get(g, "geom", "size", cls)) {
      const std::vector<double> v = Numbers(g, "size", *s, 1, 3);
      for (size_t k = 0; k < v.size(); ++k) size[k] = v[k];
    }
    double length = 2.0 * size[1];  // capsule / cylinder: full length of the cylindrical part
    double box_z = 2.0 * size[2];
    if (const auto fromto = Get(g, "geom", "fromto", cls); fromto.has_value() && type != "sphere" && type != "mesh") {
      const std::vector<double> v = Numbers(g, "fromto", *fromto, 6, 6);
      const Eigen::Vector3d from(v[0], v[1], v[2]), to(v[3], v[4], v[5]);
      const Eigen::Vector3d d = to - from;
      if (d.norm() < 1e-12) FailAttr(g, "fromto", "two different points", *fromto);
      geometry.X_LG = Eigen::Isometry3d::Identity();
      geometry.X_LG.translation() = 0.5 * (from + to);
      geometry.X_LG.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized()).toRotationMatrix();
      length = d.norm();
      box_z = d.norm();
    }
    if (type == "box") {
      geometry.shape = RobotShape::kBox;
      geometry.size = Eigen::Vector3d(2.0 * size[0], 2.0 * size[1], box_z);
    } else if (type == "sphere") {
      geometry.shape = RobotShape::kSphere;
      geometry.size = Eigen::Vector3d(size[0], 0, 0);
    } else if (type == "capsule" || type == "cylinder") {
      geometry.shape = type == "capsule" ? RobotShape::kCapsule : RobotShape::kCylinder;
      geometry.size = Eigen::Vector3d(size[0], length, 0);
    } else if (type == "mesh") {
      geometry.shape = RobotShape::kMesh;
      if (!mesh_name.has_value()) throw InputError(Where(g) + ": type mesh: expected a 'mesh' attribute");
      const auto it = meshes_.find(*mesh_name);
      if (it == meshes_.end()) {
        if (meshes_without_file_.count(*mesh_name) != 0) return;  // inline vertex data: not read
        FailAttr(g, "mesh", "the name of an <asset><mesh>", *mesh_name);
      }
      geometry.mesh_source = it->second.file.string();
      if (!options_.load_meshes) return;
      geometry.mesh = robot_io::LoadScaledMesh(it->second.file, it->second.scale,
                                               source_ + ": body '" + body_name + "' geom " + Text(g, "name"), cache_);
    } else {
      FailAttr(g, "type", "plane, sphere, capsule, ellipsoid, cylinder, box or mesh", type);
    }
    if (const auto material = Get(g, "geom", "material", cls)) {
      const auto m = materials_.find(*material);
      if (m != materials_.end()) geometry.rgb = m->second;
    }
    if (const auto rgba = Get(g, "geom", "rgba", cls)) {
      const std::vector<double> v = Numbers(g, "rgba", *rgba, 4, 4);
      geometry.rgb = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    geometry.rgb = geometry.rgb.cwiseMax(0.0).cwiseMin(1.0);
    const bool visual_only = Get(g, "geom", "contype", cls).value_or("1") == "0" &&
                             Get(g, "geom", "conaffinity", cls).value_or("1") == "0";
    RobotLink& l = links_[static_cast<size_t>(link)];
    (visual_only ? l.visuals : l.collisions).push_back(geometry);
  }

  void AddBody(const XMLElement* body, int parent_link, const std::string& inherited_class, bool top_level) {
    const std::string childclass = body->Attribute("childclass") != nullptr ? Text(body, "childclass") : inherited_class;
    Class(body, childclass, "childclass");  // must exist
    std::string name = Text(body, "name");
    if (name.empty()) name = "body" + std::to_string(links_.size());
    const Eigen::Isometry3d X_PB = Pose(body, "body", childclass);

    struct JointSpec {
      const XMLElement* e;
      std::string cls;
    };
    std::vector<JointSpec> specs;
    for (const XMLElement* c = body->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      if (tag == "freejoint") {
        if (!top_level) throw InputError(Where(c) + ": expected a free joint only on a top-level body");
        continue;  // a floating base: the model's base pose X_WB plays it
      }
      if (tag != "joint") continue;
      const std::string cls = c->Attribute("class") != nullptr ? Text(c, "class") : childclass;
      const std::string type = Get(c, "joint", "type", cls).value_or("hinge");
      if (type == "free") {
        if (!top_level) throw InputError(Where(c) + ": expected a free joint only on a top-level body");
        continue;
      }
      if (type != "hinge" && type != "slide") FailAttr(c, "type", "hinge or slide (or free on a top-level body)", type);
      specs.push_back({c, cls});
    }

    int parent = parent_link;
    if (specs.empty()) {
      RobotJoint joint;
      joint.name = name + "_fixed";
      joint.type = RobotJointType::kFixed;
      joint.parent_link = parent;
      joint.X_PJ = X_PB;
      links_.push_back(RobotLink{});
      links_.back().name = name;
      joint.child_link = static_cast<int>(links_.size()) - 1;
      joints_.push_back(joint);
    }
    for (size_t k = 0; k < specs.size(); ++k) {
      const XMLElement* e = specs[k].e;
      const std::string& cls = specs[k].cls;
      RobotJoint joint;
      joint.name = Text(e, "name");
      if (joint.name.empty()) joint.name = name + "_joint" + std::to_string(k);
      const bool slide = Get(e, "joint", "type", cls).value_or("hinge") == "slide";
      joint.type = slide ? RobotJointType::kPrismatic : RobotJointType::kRevolute;
      Eigen::Vector3d pos = Eigen::Vector3d::Zero();
      if (const auto p = Get(e, "joint", "pos", cls)) pos = Vector3(e, "pos", *p);
      Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
      if (const auto a = Get(e, "joint", "axis", cls)) axis = Vector3(e, "axis", *a);
      if (axis.norm() < 1e-12) FailAttr(e, "axis", "a non-zero vector", Get(e, "joint", "axis", cls).value_or(""));
      joint.axis_J = axis.normalized();
      // Every joint of a body acts in the body frame (MuJoCo composes them in order).
      joint.X_PJ = (k == 0 ? X_PB : Eigen::Isometry3d::Identity()) * Eigen::Translation3d(pos);
      joint.X_JC = Eigen::Isometry3d(Eigen::Translation3d(-pos));
      const std::optional<std::string> range = Get(e, "joint", "range", cls);
      bool limited = range.has_value() && autolimits_;
      if (const auto l = Get(e, "joint", "limited", cls); l.has_value() && *l != "auto") limited = Bool(e, "limited", *l);
      if (limited) {
        if (!range.has_value()) FailAttr(e, "range", "2 numbers for a limited joint", "");
        const std::vector<double> r = Numbers(e, "range", *range, 2, 2);
        joint.lower = slide ? r[0] : Angle(r[0]);
        joint.upper = slide ? r[1] : Angle(r[1]);
        if (joint.lower > joint.upper) FailAttr(e, "range", "lower <= upper", *range);
      } else if (slide) {
        throw InputError(Where(e) + ": expected a range for a slide joint (an unlimited slide has no finite limits)");
      } else {
        joint.lower = -kPi;  // an unlimited hinge: one turn (docs/robots.md)
        joint.upper = kPi;
      }
      joint.velocity_limit = slide ? options_.default_prismatic_velocity : options_.default_revolute_velocity;
      joint.parent_link = parent;
      RobotLink link;
      link.name = k + 1 == specs.size() ? name : name + "/" + joint.name;
      links_.push_back(link);
      joint.child_link = static_cast<int>(links_.size()) - 1;
      parent = joint.child_link;
      joint_by_name_[joint.name] = static_cast<int>(joints_.size());
      joints_.push_back(joint);
    }
    const int link = static_cast<int>(links_.size()) - 1;
    for (const XMLElement* g = body->FirstChildElement("geom"); g != nullptr; g = g->NextSiblingElement("geom")) {
      AddGeom(g, link, childclass, name);
    }
    for (const XMLElement* b = body->FirstChildElement("body"); b != nullptr; b = b->NextSiblingElement("body")) {
      AddBody(b, link, childclass, false);
    }
  }

  void AddJointEquality(const XMLElement* e) {
    const std::string joint1 = Text(e, "joint1");
    const std::string joint2 = Text(e, "joint2");
    const auto j1 = joint_by_name_.find(joint1);
    if (j1 == joint_by_name_.end()) FailAttr(e, "joint1", "the name of a hinge or slide joint", joint1);
    if (joint2.empty()) FailAttr(e, "joint2", "a second joint (a joint fixed at a constant is not supported)", "");
    const auto j2 = joint_by_name_.find(joint2);
    if (j2 == joint_by_name_.end()) FailAttr(e, "joint2", "the name of a hinge or slide joint", joint2);
    std::vector<double> c = {0, 1, 0, 0, 0};
    if (e->Attribute("polycoef") != nullptr) {
      const std::vector<double> v = Numbers(e, "polycoef", Text(e, "polycoef"), 1, 5);
      for (size_t k = 0; k < v.size(); ++k) c[k] = v[k];
      for (size_t k = v.size(); k < 5; ++k) c[k] = 0.0;
    }
    if (c[2] != 0.0 || c[3] != 0.0 || c[4] != 0.0) {
      FailAttr(e, "polycoef", "a linear polynomial (a0 a1 0 0 0)", Text(e, "polycoef"));
    }
    RobotJoint& follower = joints_[static_cast<size_t>(j1->second)];
    if (follower.mimic.has_value()) FailAttr(e, "joint1", "a joint in at most one joint equality", joint1);
    // joint1 = a0 + a1 · joint2.
    follower.mimic = RobotMimic{j2->second, c[1], c[0]};
  }

  std::string source_;
  std::filesystem::path base_dir_;
  RobotLoadOptions options_;
  bool degrees_ = true;  // MuJoCo's default <compiler angle="degree">
  bool autolimits_ = true;
  std::string eulerseq_ = "xyz";
  std::string meshdir_, assetdir_;
  std::map<std::string, DefaultClass> classes_;
  std::map<std::string, MeshAsset> meshes_;
  std::set<std::string> meshes_without_file_;
  std::map<std::string, Eigen::Vector3d> materials_;
  std::vector<RobotLink> links_;
  std::vector<RobotJoint> joints_;
  std::map<std::string, int> joint_by_name_;
  robot_io::MeshCache cache_;
};

}  // namespace

RobotModel ParseMjcf(std::string_view text, const std::string& source, const std::filesystem::path& base_dir,
                     const RobotLoadOptions& options) {
  MjcfReader reader(source, base_dir, options);
  return reader.Read(text);
}

}  // namespace pbd

#include "io/grasp_hierarchy_json.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/units.h"

namespace pbd {
namespace {

using nlohmann::ordered_json;

constexpr const char* kFormat = "pbd-grasp-hierarchy";
constexpr int kVersion = 1;

ordered_json Num(double v, const std::string& field) {
  if (!std::isfinite(v)) throw InputError("grasp hierarchy: " + field + ": expected a finite number, got " + FormatNumber(v));
  return ordered_json(v);
}
ordered_json Num(const std::optional<double>& v, const std::string& field) {
  return v.has_value() ? Num(*v, field) : ordered_json(nullptr);
}
ordered_json Vec(const Eigen::Vector3d& v, const std::string& field) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < 3; ++i) a.push_back(Num(v[i], field));
  return a;
}
ordered_json Vec(const std::optional<Eigen::Vector3d>& v, const std::string& field) {
  return v.has_value() ? Vec(*v, field) : ordered_json(nullptr);
}

const char* OppositionTypeId(OppositionType t) {
  switch (t) {
    case OppositionType::kPad: return "pad";
    case OppositionType::kPalm: return "palm";
    case OppositionType::kSide: return "side";
  }
  return "unknown";
}

std::string VfName(int k) { return "VF" + std::to_string(k); }
std::string OppName(int k) { return "OPP" + std::to_string(k); }
// The schema name of real finger f (0 = the palm's VOLAR element).
std::string MemberName(int f) { return f == 0 ? std::string("VOLAR") : HierarchyFingerName(f); }

ordered_json VfRef(int vf) { return vf < 0 ? ordered_json(nullptr) : ordered_json(VfName(vf)); }

// --- schema text ---------------------------------------------------------------------------

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  std::string s = buf;
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // no "-0.00"
  return s;
}
// "(a b c)" (built with += : g++ 12 warns falsely on "literal" + std::string chains).
std::string Triple(double a, double b, double c, int digits) {
  std::string s = "(";
  s += Fixed(a, digits);
  s += ' ';
  s += Fixed(b, digits);
  s += ' ';
  s += Fixed(c, digits);
  s += ')';
  return s;
}
std::string Cm(const Eigen::Vector3d& p) { return Triple(MToCm(p.x()), MToCm(p.y()), MToCm(p.z()), 2); }
std::string Quoted(const std::string& text) {
  std::string s = "\"";
  s += text;
  s += '"';
  return s;
}

// Frames as the thesis prints them: "{{ NAME", one "SLOT: filler ; comment" per line, and the
// closing "}}" right after the last filler ("ACTIVE: T}}").
class SchemaWriter {
 public:
  void Begin(int depth, const std::string& name, const std::string& comment = "") {
    depth_ = depth;
    header_ = std::string(2 * depth, ' ') + "{{ " + name;
    header_comment_ = comment;
    slots_.clear();
  }
  void Slot(const std::string& slot, const std::string& filler, const std::string& comment = "") {
    slots_.push_back({std::string(2 * depth_ + 3, ' ') + slot + ": " + filler, comment});
  }
  void End() {
    if (slots_.empty()) {
      Line(header_ + "}}", header_comment_);
      return;
    }
    Line(header_, header_comment_);
    for (size_t i = 0; i < slots_.size(); ++i) {
      Line(slots_[i].first + (i + 1 == slots_.size() ? "}}" : ""), slots_[i].second);
    }
  }
  std::string str() const { return s_.str(); }

 private:
  void Line(const std::string& text, const std::string& comment) {
    s_ << text;
    if (!comment.empty()) s_ << " ; " << comment;
    s_ << "\n";
  }
  std::ostringstream s_;
  int depth_ = 0;
  std::string header_;
  std::string header_comment_;
  std::vector<std::pair<std::string, std::string>> slots_;
};

std::string Bool(bool b) { return b ? "T" : "NIL"; }

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace

std::string WriteGraspHierarchyJson(const GraspHierarchy& h) {
  ordered_json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["units"] = {{"length", "m"}, {"angle", "rad"}, {"force", "N"}};

  j["wrist_hand"] = {{"has_member", {"WRIST", "HAND"}}, {"n_frames", h.n_frames}, {"active", h.hand.active}};

  ordered_json wrist;
  wrist["member_of"] = {"WRIST+HAND"};
  if (h.wrist.X_WH.has_value()) {
    ordered_json R = ordered_json::array();
    for (int r = 0; r < 3; ++r) R.push_back(Vec(Eigen::Vector3d(h.wrist.X_WH->linear().row(r).transpose()), "wrist.X_WH.R"));
    wrist["X_WH"] = {{"p", Vec(Eigen::Vector3d(h.wrist.X_WH->translation()), "wrist.X_WH.p")}, {"R", R}};
  } else {
    wrist["X_WH"] = nullptr;
  }
  wrist["roll"] = Num(h.wrist.roll, "wrist.roll");
  wrist["pitch"] = Num(h.wrist.pitch, "wrist.pitch");
  wrist["yaw"] = Num(h.wrist.yaw, "wrist.yaw");
  j["wrist"] = wrist;

  const HierarchyHand& hd = h.hand;
  ordered_json hand;
  hand["member_of"] = {"WRIST+HAND"};
  ordered_json members = ordered_json::array();
  members.push_back("VOLAR");
  for (const HierarchyVirtualFinger& vf : h.vfs) members.push_back(VfName(vf.index));
  for (const HierarchyOpposition& o : h.oppositions) members.push_back(OppName(o.index));
  for (const HierarchyFinger& f : h.fingers) members.push_back(HierarchyFingerName(f.finger));
  hand["has_member"] = members;
  hand["grasp"] = hd.grasp_name;
  hand["grasp_id"] = hd.grasp_id;
  hand["n_fingers"] = hd.label.n_fingers;
  hand["power"] = hd.power;
  hand["volar"] = hd.volar;
  hand["fingertip"] = hd.fingertip;
  hand["effective_cohesive_index"] = Num(hd.effective_cohesive_index, "hand.effective_cohesive_index");
  hand["configuration"] = hd.configuration;
  hand["contact_code"] = hd.contact_code;
  hand["n0"] = hd.n0;
  hand["n1"] = hd.n1;
  if (hd.volar) {
    ordered_json g = ordered_json::array();
    for (double v : hd.gauss_values) g.push_back(Num(v, "hand.gauss_values"));
    hand["gauss_values"] = g;
  } else {
    hand["gauss_values"] = nullptr;
  }
  hand["active"] = hd.active;
  j["hand"] = hand;

  const HierarchyVolar& v = h.volar;
  j["volar"] = {{"member_of", h.volar.vf >= 0 ? ordered_json({VfName(v.vf), "HAND"}) : ordered_json({"HAND"})},
                {"vf", VfRef(v.vf)},
                {"contact_location", Vec(v.p_WQ, "volar.contact_location")},
                {"normal", Vec(v.n_W, "volar.normal")},
                {"force", Vec(v.f_W, "volar.force")},
                {"half_thickness", Num(v.half_thickness, "volar.half_thickness")},
                {"active", v.active}};

  ordered_json vfs = ordered_json::array();
  for (const HierarchyVirtualFinger& vf : h.vfs) {
    const std::string field = "virtual_fingers[" + std::to_string(vf.index) + "]";
    ordered_json member_of = ordered_json::array();
    for (int o : vf.oppositions) member_of.push_back(OppName(o));
    member_of.push_back("HAND");
    ordered_json has = ordered_json::array();
    for (int f : vf.fingers) has.push_back(MemberName(f));
    vfs.push_back({{"name", VfName(vf.index)},
                   {"member_of", member_of},
                   {"has_member", has},
                   {"fingers", vf.fingers},
                   {"cohesive_index", Num(vf.cohesive_index, field + ".cohesive_index")},
                   {"span", vf.span}});
  }
  j["virtual_fingers"] = vfs;

  ordered_json opps = ordered_json::array();
  for (const HierarchyOpposition& o : h.oppositions) {
    opps.push_back({{"name", OppName(o.index)},
                    {"member_of", {"HAND"}},
                    {"has_member", {VfName(o.vf_a), VfName(o.vf_b)}},
                    {"type", OppositionTypeName(o.type)},
                    {"type_id", OppositionTypeId(o.type)},
                    {"strength", Num(o.strength, "oppositions[" + std::to_string(o.index) + "].strength")}});
  }
  j["oppositions"] = opps;

  ordered_json fingers = ordered_json::array();
  for (const HierarchyFinger& f : h.fingers) {
    const std::string name = HierarchyFingerName(f.finger);
    ordered_json member_of = ordered_json::array();
    if (f.vf >= 0) member_of.push_back(VfName(f.vf));
    member_of.push_back("HAND");
    ordered_json joints = ordered_json::array();
    for (const HierarchyJoint& jt : f.joints) {
      const std::string jn = HierarchyJointName(f.finger, jt.index);
      joints.push_back({{"name", jn},
                        {"dof", jt.dof >= 0 ? ordered_json(std::string(HandDofName(jt.dof))) : ordered_json(nullptr)},
                        {"flex_angle", Num(jt.flex_angle, jn + ".flex_angle")},
                        {"location", Vec(jt.p_WJ, jn + ".location")}});
    }
    ordered_json segments = ordered_json::array();
    for (const HierarchySegment& s : f.segments) {
      const std::string sn = HierarchySegmentName(f.finger, s.index);
      segments.push_back({{"name", sn},
                          {"contact_location", Vec(s.p_WQ, sn + ".contact_location")},
                          {"normal", Vec(s.n_W, sn + ".normal")},
                          {"force", Vec(s.f_W, sn + ".force")},
                          {"length", Num(s.length, sn + ".length")},
                          {"radius", Num(s.radius, sn + ".radius")},
                          {"active", s.active}});
    }
    fingers.push_back({{"name", name},
                       {"finger", f.finger},
                       {"finger_name", ContactFingerName(f.finger)},
                       {"member_of", member_of},
                       {"vf", VfRef(f.vf)},
                       {"radius", Num(f.radius, name + ".radius")},
                       {"abduct_angle", Num(f.abduct_angle, name + ".abduct_angle")},
                       {"joints", joints},
                       {"segments", segments},
                       {"active", f.active}});
  }
  j["fingers"] = fingers;
  return j.dump(2) + "\n";
}

// Kang §5.8.3: the schemata of the hierarchy, in the thesis's frame notation.
std::string FormatGraspHierarchySchema(const GraspHierarchy& h) {
  SchemaWriter w;
  w.Begin(0, "WRIST+HAND");
  w.Slot("HAS-MEMBER", "WRIST HAND");
  w.Slot("N-FRAMES", std::to_string(h.n_frames));
  w.Slot("ACTIVE", Bool(h.hand.active));
  w.End();

  w.Begin(1, "WRIST");
  w.Slot("MEMBER-OF", "WRIST+HAND");
  if (h.wrist.X_WH.has_value()) w.Slot("POSITION", Cm(h.wrist.X_WH->translation()), "in cm");
  if (h.wrist.roll.has_value()) w.Slot("ROLL", Fixed(RadToDeg(*h.wrist.roll), 2), "in degrees");
  if (h.wrist.pitch.has_value()) w.Slot("PITCH", Fixed(RadToDeg(*h.wrist.pitch), 2));
  if (h.wrist.yaw.has_value()) w.Slot("YAW", Fixed(RadToDeg(*h.wrist.yaw), 2));
  w.End();

  const HierarchyHand& hd = h.hand;
  std::vector<std::string> members{"VOLAR"};
  for (const HierarchyVirtualFinger& vf : h.vfs) members.push_back(VfName(vf.index));
  for (const HierarchyOpposition& o : h.oppositions) members.push_back(OppName(o.index));
  for (const HierarchyFinger& f : h.fingers) members.push_back(HierarchyFingerName(f.finger));
  w.Begin(1, "HAND");
  w.Slot("MEMBER-OF", "WRIST+HAND");
  w.Slot("HAS-MEMBER", Join(members));
  w.Slot("GRASP", Quoted(hd.grasp_name));
  w.Slot("GRASP-ID", hd.grasp_id);
  w.Slot("POWER", Bool(hd.power));
  w.Slot("EFFECTIVE-COHESIVE-INDEX", Fixed(hd.effective_cohesive_index, 3));
  w.Slot("CONFIGURATION", hd.configuration);
  w.Slot("CONTACT-CODE", hd.contact_code, "little .. palm");
  w.Slot("N0", std::to_string(hd.n0));
  w.Slot("N1", std::to_string(hd.n1));
  if (hd.volar) {
    w.Slot("GAUSS-VALUES", Triple(hd.gauss_values[0], hd.gauss_values[1], hd.gauss_values[2], 3));
  }
  w.Slot("ACTIVE", Bool(hd.active));
  w.End();

  const HierarchyVolar& v = h.volar;
  w.Begin(2, "VOLAR");
  w.Slot("MEMBER-OF", v.vf >= 0 ? VfName(v.vf) + " HAND" : std::string("HAND"));
  if (v.p_WQ.has_value()) w.Slot("CONTACT-LOCATION", Cm(*v.p_WQ), "in cm");
  if (v.half_thickness.has_value()) w.Slot("HALF-THICKNESS", Fixed(MToCm(*v.half_thickness), 2));
  w.Slot("ACTIVE", Bool(v.active));
  w.End();

  for (const HierarchyVirtualFinger& vf : h.vfs) {
    std::vector<std::string> member_of;
    for (int o : vf.oppositions) member_of.push_back(OppName(o));
    member_of.push_back("HAND");
    std::vector<std::string> has;
    for (int f : vf.fingers) has.push_back(MemberName(f));
    w.Begin(2, VfName(vf.index));
    w.Slot("MEMBER-OF", Join(member_of));
    w.Slot("HAS-MEMBER", Join(has));
    w.Slot("COHESIVE-INDEX", Fixed(vf.cohesive_index, 3));
    w.Slot("SPAN", std::to_string(vf.span));
    w.End();
  }
  for (const HierarchyOpposition& o : h.oppositions) {
    w.Begin(2, OppName(o.index));
    w.Slot("MEMBER-OF", "HAND");
    w.Slot("HAS-MEMBER", VfName(o.vf_a) + " " + VfName(o.vf_b));
    w.Slot("TYPE", Quoted(OppositionTypeName(o.type)));
    w.Slot("STRENGTH", Fixed(o.strength, 3));
    w.End();
  }
  for (const HierarchyFinger& f : h.fingers) {
    const std::string name = HierarchyFingerName(f.finger);
    std::vector<std::string> has;
    for (const HierarchyJoint& jt : f.joints) has.push_back(HierarchyJointName(f.finger, jt.index));
    for (const HierarchySegment& s : f.segments) has.push_back(HierarchySegmentName(f.finger, s.index));
    w.Begin(2, name, ContactFingerName(f.finger));
    w.Slot("INSTANCE", "FINGER");
    w.Slot("MEMBER-OF", f.vf >= 0 ? VfName(f.vf) + " HAND" : std::string("HAND"));
    w.Slot("HAS-MEMBER", Join(has));
    if (f.radius.has_value()) w.Slot("RADIUS", Fixed(MToCm(*f.radius), 2), "in cm");
    if (f.abduct_angle.has_value()) w.Slot("ABDUCT-ANGLE", Fixed(RadToDeg(*f.abduct_angle), 1), "in degrees");
    w.Slot("ACTIVE", Bool(f.active));
    w.End();
    for (const HierarchyJoint& jt : f.joints) {
      w.Begin(3, HierarchyJointName(f.finger, jt.index), jt.dof >= 0 ? std::string(HandDofName(jt.dof)) : "the fingertip");
      w.Slot("MEMBER-OF", name);
      if (jt.flex_angle.has_value()) w.Slot("FLEX-ANGLE", Fixed(RadToDeg(*jt.flex_angle), 1));
      if (jt.p_WJ.has_value()) w.Slot("LOCATION", Cm(*jt.p_WJ));
      w.End();
    }
    for (const HierarchySegment& s : f.segments) {
      w.Begin(3, HierarchySegmentName(f.finger, s.index));
      w.Slot("MEMBER-OF", name);
      if (s.p_WQ.has_value()) w.Slot("CONTACT-LOCATION", Cm(*s.p_WQ));
      if (s.f_W.has_value()) {
        w.Slot("FORCE", Triple(s.f_W->x(), s.f_W->y(), s.f_W->z(), 3), "in N");
      }
      if (s.length.has_value()) w.Slot("LENGTH", Fixed(MToCm(*s.length), 2));
      if (s.radius.has_value()) w.Slot("RADIUS", Fixed(MToCm(*s.radius), 2));
      w.Slot("ACTIVE", Bool(s.active));
      w.End();
    }
  }
  return w.str();
}

}  // namespace pbd

#include "sessions/grasp_hierarchy_panel.h"

#include <cstdio>
#include <vector>

#include "core/units.h"
#include "io/grasp_hierarchy_json.h"
#include "core/error.h"

namespace pbd {
namespace {

const char* const kDot = "\xC2\xB7";      // ·
const char* const kDeg = "\xC2\xB0";      // °
const char* const kFull = "\xE2\x97\x8F";  // ● active segment
const char* const kOpen = "\xE2\x97\x8B";  // ○ inactive segment

std::string Fixed(double v, int digits) {
  std::string s = FormatFixed(v, digits);  // "-0.00" is printed "0.00"
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}
std::string CmTriple(const Eigen::Vector3d& p) {
  std::string s = "(";
  s += Fixed(MToCm(p.x()), 1);
  s += ' ';
  s += Fixed(MToCm(p.y()), 1);
  s += ' ';
  s += Fixed(MToCm(p.z()), 1);
  s += ") cm";
  return s;
}
std::string Join(const std::string& a, const std::string& sep, const std::string& b) {
  std::string s = a;
  s += sep;
  s += b;
  return s;
}

// Greedy word wrap to lines of at most `width` bytes (a longer word stays whole): the grasp names
// ("TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP") are wider than a tree node.
std::vector<std::string> Wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && line.size() + 1 + word.size() > width) lines.push_back(line), line.clear();
    if (!line.empty()) line += ' ';
    line += word;
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ') {
      flush_word();
    } else {
      word += ch;
    }
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

render::TreePanelNode FingerNode(const HierarchyFinger& f) {
  render::TreePanelNode n;
  n.title = HierarchyFingerName(f.finger);
  n.lines.push_back(Join(ContactFingerName(f.finger), " ", f.active ? "(active)" : "(inactive)"));
  std::string seg = "S0 S1 S2 ";
  for (const HierarchySegment& s : f.segments) seg += s.active ? kFull : kOpen;
  n.lines.push_back(seg);
  if (f.abduct_angle.has_value()) n.lines.push_back("abduct " + Fixed(RadToDeg(*f.abduct_angle), 1) + kDeg);
  bool any_flex = false;
  std::string flex = "flex";
  for (const HierarchyJoint& j : f.joints) {
    if (!j.flex_angle.has_value()) continue;
    any_flex = true;
    flex += ' ';
    flex += Fixed(RadToDeg(*j.flex_angle), 0);
  }
  if (any_flex) n.lines.push_back(flex + kDeg);
  return n;
}

}  // namespace

GraspHierarchy MakeGraspHierarchy(const GraspReport& report) {
  return MakeGraspHierarchy(report.web, report.mapping.best, report.classification, report.oppositions);
}

// Kang §5.8, Fig. 40: symbol (WRIST+HAND, HAND), signs (OPP_k, VF_k), signals (fingers).
render::TreePanelData MakeGraspHierarchyTreeData(const GraspHierarchy& h, const std::string& title) {
  render::TreePanelData d;
  d.title = title;
  d.root = 0;
  auto add = [&](render::TreePanelNode node, int parent) {
    d.nodes.push_back(std::move(node));
    const int i = static_cast<int>(d.nodes.size()) - 1;
    if (parent >= 0) d.nodes[parent].children.push_back(i);
    return i;
  };

  render::TreePanelNode root;
  root.title = "WRIST+HAND";
  root.lines = {"grasp at 1 frame", h.hand.active ? "active" : "inactive"};
  root.highlighted = h.hand.active;
  add(root, -1);

  render::TreePanelNode wrist;
  wrist.title = "WRIST";
  if (h.wrist.X_WH.has_value()) {
    wrist.lines.push_back(CmTriple(h.wrist.X_WH->translation()));
    wrist.lines.push_back("roll " + Fixed(RadToDeg(*h.wrist.roll), 1) + kDeg + " pitch " + Fixed(RadToDeg(*h.wrist.pitch), 1) +
                          kDeg + " yaw " + Fixed(RadToDeg(*h.wrist.yaw), 1) + kDeg);
  } else {
    wrist.lines.push_back("pose not given");
  }
  add(wrist, 0);

  const HierarchyHand& hd = h.hand;
  render::TreePanelNode hand;
  hand.title = "HAND";
  hand.lines = Wrap(hd.grasp_name, 28);
  const std::string sep = std::string(" ") + kDot + " ";
  hand.lines.push_back(Join("C_eff " + Fixed(hd.effective_cohesive_index, 3), sep, hd.configuration));
  hand.lines.push_back(Join(Join("code " + hd.contact_code, sep, "N0 " + std::to_string(hd.n0)), sep,
                            "N1 " + std::to_string(hd.n1)));
  hand.lines.push_back(Join(hd.power ? "power" : "precision", sep, hd.volar ? "volar" : "non-volar"));
  hand.highlighted = hd.active;
  const int hand_i = add(hand, 0);

  int strongest = -1;
  for (const HierarchyOpposition& o : h.oppositions) {
    if (strongest < 0 || o.strength > h.oppositions[strongest].strength) strongest = o.index;
  }
  for (const HierarchyOpposition& o : h.oppositions) {
    render::TreePanelNode n;
    n.title = "OPP" + std::to_string(o.index);
    n.lines = {"VF" + std::to_string(o.vf_a) + " \xE2\x86\x94 VF" + std::to_string(o.vf_b), OppositionTypeName(o.type),
               "strength " + Fixed(o.strength, 3)};
    n.highlighted = o.index == strongest;
    add(n, hand_i);
  }
  for (const HierarchyVirtualFinger& vf : h.vfs) {
    render::TreePanelNode n;
    n.title = "VF" + std::to_string(vf.index);
    std::string members = "{";
    for (size_t k = 0; k < vf.fingers.size(); ++k) {
      if (k > 0) members += ' ';
      members += ContactFingerName(vf.fingers[k]);
    }
    members += "}";
    n.lines = {members, "cohesive " + Fixed(vf.cohesive_index, 3) + " " + kDot + " span " + std::to_string(vf.span)};
    n.highlighted = true;
    const int vf_i = add(n, hand_i);
    for (int f : vf.fingers) {
      if (f == 0) {
        render::TreePanelNode v;
        v.title = "VOLAR";
        v.lines.push_back(h.volar.active ? "palm (active)" : "palm (inactive)");
        if (h.volar.p_WQ.has_value()) v.lines.push_back(CmTriple(*h.volar.p_WQ));
        v.highlighted = h.volar.active;
        add(v, vf_i);
      } else {
        render::TreePanelNode fn = FingerNode(h.fingers[f - 1]);
        fn.highlighted = h.fingers[f - 1].active;
        add(fn, vf_i);
      }
    }
  }
  // Elements in no VF: the palm and fingers that do not touch hang from HAND, not highlighted.
  if (h.volar.vf < 0) {
    render::TreePanelNode v;
    v.title = "VOLAR";
    v.lines.push_back("palm (inactive)");
    add(v, hand_i);
  }
  for (const HierarchyFinger& f : h.fingers) {
    if (f.vf < 0) add(FingerNode(f), hand_i);
  }
  return d;
}

std::string FormatGraspHierarchyText(const GraspReport& report) {
  std::string s = "Grasp abstraction hierarchy (Kang \xC2\xA7" "5.8): ";
  s += report.path.filename().string();
  s += "; lengths in cm, angles in degrees\n";
  s += FormatGraspHierarchySchema(MakeGraspHierarchy(report));
  return s;
}

}  // namespace pbd

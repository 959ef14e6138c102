#include "core/functional_mapping.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace pbd {
namespace {

std::string FormatVf(const std::vector<int>& fingers) {
  std::string s = "(";
  for (int f : fingers) s += std::to_string(f);
  return s + ")";
}

std::string FormatConfig(const VirtualFingerConfiguration& config) {
  std::string s = "{";
  for (const VirtualFinger& vf : config.vfs) s += FormatVf(vf.fingers);
  return s + "}";
}

bool Holds(const VirtualFinger& vf, int finger) {
  return std::find(vf.fingers.begin(), vf.fingers.end(), finger) != vf.fingers.end();
}

int CountNonThumbFingers(const VirtualFinger& vf) {
  int n = 0;
  for (int f : vf.fingers) n += (f >= 2) ? 1 : 0;
  return n;
}

void Validate(const VirtualFingerConfiguration& config) {
  const std::string where = "functional mapping: virtual fingers " + FormatConfig(config) + ": ";
  const int n = static_cast<int>(config.vfs.size());
  if (n < 1 || n > 3) throw InputError(where + "expected 1 to 3 virtual fingers, got " + std::to_string(n));
  std::vector<int> seen(kNumContactFingers, 0);
  for (const VirtualFinger& vf : config.vfs) {
    if (vf.fingers.empty()) throw InputError(where + "expected a non-empty virtual finger, got an empty one");
    for (int f : vf.fingers) {
      if (f < 0 || f >= kNumContactFingers)
        throw InputError(where + "expected fingers 0 (palm) to 5 (little), got " + std::to_string(f));
      if (seen[f]++ > 0)
        throw InputError(where + "expected each finger in one virtual finger, got finger " +
                         std::to_string(f) + " twice");
    }
    if (!(vf.cohesive_index >= 0.0 && vf.cohesive_index <= 1.0))
      throw InputError(where + "expected cohesive indices in [0, 1], got " + FormatNumber(vf.cohesive_index));
  }
}

}  // namespace

// Kang §7.4, Fig. 73: palm -> palm, thumb VF -> primary fingers, other VFs -> secondary fingers.
FunctionalMapping MapVirtualFingers(const RobotHandDeclaration& hand,
                                    const VirtualFingerConfiguration& config) {
  Validate(config);
  if (hand.fingers.empty()) throw InputError("functional mapping: hand: expected at least one finger, got 0");
  std::vector<int> primary, secondary;
  for (int i = 0; i < static_cast<int>(hand.fingers.size()); ++i)
    (hand.fingers[i].role == RobotFingerRole::kPrimary ? primary : secondary).push_back(i);

  FunctionalMapping mapping;
  const int n_vf = static_cast<int>(config.vfs.size());
  mapping.assignments.resize(n_vf);
  int palm_vf = -1, thumb_vf = -1;
  for (int k = 0; k < n_vf; ++k) {
    VirtualFingerAssignment& a = mapping.assignments[k];
    a.human_fingers = config.vfs[k].fingers;
    std::sort(a.human_fingers.begin(), a.human_fingers.end());
    a.cohesive_index = config.vfs[k].cohesive_index;
    if (Holds(config.vfs[k], 0)) palm_vf = k;
    if (Holds(config.vfs[k], 1)) thumb_vf = k;
  }
  // Rule 1: the palm VF.
  if (palm_vf >= 0) {
    mapping.assignments[palm_vf].palm = true;
    if (config.vfs[palm_vf].fingers.size() > 1)
      mapping.notes.push_back("VF " + FormatVf(mapping.assignments[palm_vf].human_fingers) +
                              " holds the palm and fingers: played by the robot palm alone");
    if (thumb_vf == palm_vf) thumb_vf = -1;
  }
  // Finger VFs other than the palm and thumb VFs, in order.
  std::vector<int> finger_vfs;
  for (int k = 0; k < n_vf; ++k)
    if (k != palm_vf && k != thumb_vf) finger_vfs.push_back(k);

  // Rules 2 and 4: who plays the primary fingers.
  int primary_vf = thumb_vf;
  if (primary_vf < 0 && finger_vfs.size() >= 2) {
    primary_vf = finger_vfs.front();
    finger_vfs.erase(finger_vfs.begin());
    mapping.notes.push_back("no VF holds the thumb: VF " +
                            FormatVf(mapping.assignments[primary_vf].human_fingers) +
                            " plays the primary finger(s)");
  }
  if (primary_vf >= 0) mapping.assignments[primary_vf].robot_fingers = primary;
  if (finger_vfs.empty() && thumb_vf >= 0 && CountNonThumbFingers(config.vfs[thumb_vf]) > 0)
    finger_vfs.push_back(thumb_vf);

  // Rule 3: the secondary fingers, split among the finger VFs in order.
  const int m = static_cast<int>(secondary.size());
  const int v = static_cast<int>(finger_vfs.size());
  if (v > 0 && m == 0) {
    for (int k : finger_vfs)
      if (k != primary_vf)
        mapping.notes.push_back("the hand has no secondary finger for VF " +
                                FormatVf(mapping.assignments[k].human_fingers));
  } else if (v > 0 && m < v) {
    std::vector<std::vector<int>> sharing(m);
    for (int i = 0; i < v; ++i) {
      const int s = (i * m) / v;
      std::vector<int>& rf = mapping.assignments[finger_vfs[i]].robot_fingers;
      rf.push_back(secondary[s]);
      sharing[s].push_back(finger_vfs[i]);
    }
    for (int s = 0; s < m; ++s) {
      if (sharing[s].size() < 2) continue;
      std::string vfs;
      for (int k : sharing[s])
        vfs += (vfs.empty() ? "" : " and ") + FormatVf(mapping.assignments[k].human_fingers);
      mapping.notes.push_back("VFs " + vfs + " share secondary finger '" + hand.fingers[secondary[s]].name +
                              "'");
    }
  } else if (v > 0) {
    std::vector<int> sizes(v, 1);
    std::vector<int> counts(v);
    for (int i = 0; i < v; ++i)
      counts[i] =
          std::max(1, finger_vfs[i] == thumb_vf ? CountNonThumbFingers(config.vfs[finger_vfs[i]])
                                                : static_cast<int>(config.vfs[finger_vfs[i]].fingers.size()));
    for (int r = v; r < m; ++r) {
      int best = -1;
      for (int i = 0; i < v; ++i) {
        if (sizes[i] >= counts[i]) continue;  // never more robot than human fingers
        if (best < 0 || counts[i] * sizes[best] > counts[best] * sizes[i])
          best = i;  // counts/sizes, earlier on ties
      }
      if (best < 0) break;
      ++sizes[best];
    }
    int next = 0;
    for (int i = 0; i < v; ++i) {
      std::vector<int>& rf = mapping.assignments[finger_vfs[i]].robot_fingers;
      for (int j = 0; j < sizes[i]; ++j) rf.push_back(secondary[next++]);
    }
  }
  for (VirtualFingerAssignment& a : mapping.assignments) {
    std::sort(a.robot_fingers.begin(), a.robot_fingers.end());
    a.robot_fingers.erase(std::unique(a.robot_fingers.begin(), a.robot_fingers.end()), a.robot_fingers.end());
  }

  // Rule 5, Kang §7.4.2: the secondary VFs normally cohere less than the primary one.
  if (primary_vf >= 0) {
    const double c_primary = mapping.assignments[primary_vf].cohesive_index;
    for (int k : finger_vfs) {
      if (k == primary_vf) continue;
      const double c = mapping.assignments[k].cohesive_index;
      if (c > c_primary + 1e-12)
        mapping.notes.push_back("secondary VF " + FormatVf(mapping.assignments[k].human_fingers) +
                                " cohesive index " + FormatNumber(c) + " > primary VF " +
                                FormatVf(mapping.assignments[primary_vf].human_fingers) + " " +
                                FormatNumber(c_primary) + ": kept the VF composition");
    }
  }
  // Rule 6.
  std::vector<bool> used(hand.fingers.size(), false);
  for (const VirtualFingerAssignment& a : mapping.assignments)
    for (int f : a.robot_fingers) used[f] = true;
  for (int i = 0; i < static_cast<int>(used.size()); ++i)
    if (!used[i]) mapping.unused_fingers.push_back(i);
  return mapping;
}

}  // namespace pbd

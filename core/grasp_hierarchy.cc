#include "core/grasp_hierarchy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/hand_contacts.h"

namespace pbd {
namespace {

// The flexion DOF of joint k (0..2) of digit `finger` (1 thumb .. 5 little), and its abduction DOF.
int FlexDof(int finger, int k) {
  if (finger == 1) {
    const int thumb[3] = {kThumbCmcFlex, kThumbMcp, kThumbIp};
    return thumb[k];
  }
  return 4 * (finger - 2) + 4 + 1 + k;  // kIndexMcp = 5 for finger 2, k = 0
}
int AbductDof(int finger) { return finger == 1 ? kThumbCmcAbd : 4 * (finger - 2) + 4; }

void Require(bool ok, const std::string& what) {
  if (!ok) throw InternalError("grasp hierarchy: " + what);
}

}  // namespace

std::string HierarchyFingerName(int finger) { return "FINGER" + std::to_string(finger); }
std::string HierarchyJointName(int finger, int joint) { return HierarchyFingerName(finger) + "-J" + std::to_string(joint); }
std::string HierarchySegmentName(int finger, int segment) {
  return HierarchyFingerName(finger) + "-S" + std::to_string(segment);
}

// Kang §5.8, Fig. 40: one element per hand part, from the lowest (segments, joints) to the grasp.
GraspHierarchy MakeGraspHierarchy(const ContactWeb& web, const VirtualFingerConfiguration& config,
                                  const GraspClassification& classification,
                                  const std::vector<OppositionSpace>& oppositions,
                                  const GraspHierarchyHandState& hand) {
  if (hand.X_WH.has_value()) CheckRigidTransform(*hand.X_WH, "grasp hierarchy", "X_WH");
  if (hand.q.has_value()) CheckFiniteJoints(*hand.q, "grasp hierarchy");
  Require(web.forces_W.size() == web.contacts.size(), "web forces and contacts differ in size");

  GraspHierarchy h;
  // Which VF holds each real finger; every touching finger in exactly one.
  std::array<int, kNumContactFingers> vf_of{};
  vf_of.fill(-1);
  for (size_t k = 0; k < config.vfs.size(); ++k) {
    for (int f : config.vfs[k].fingers) {
      Require(f >= 0 && f < kNumContactFingers, "VF" + std::to_string(k) + " holds finger " + std::to_string(f));
      Require(!web.intradigital[f].empty(), "VF" + std::to_string(k) + " holds finger " + std::to_string(f) +
                                                ", which does not touch");
      Require(vf_of[f] == -1, "finger " + std::to_string(f) + " is in two VFs");
      vf_of[f] = static_cast<int>(k);
    }
  }
  for (int f : web.touching_fingers) {
    Require(vf_of[f] != -1, "touching finger " + std::to_string(f) + " is in no VF");
  }

  // WRIST.
  if (hand.X_WH.has_value()) {
    h.wrist.X_WH = *hand.X_WH;
    const Eigen::Matrix3d R = hand.X_WH->linear();
    h.wrist.pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
    h.wrist.yaw = std::atan2(R(1, 0), R(0, 0));
    h.wrist.roll = std::atan2(R(2, 1), R(2, 2));
  }

  // HAND.
  h.hand.active = !web.contacts.empty();
  h.hand.label = classification.label;
  h.hand.grasp_name = GraspLabelName(classification.label);
  h.hand.grasp_id = GraspTypeId(classification.label.type);
  h.hand.power = classification.power;
  h.hand.volar = classification.volar;
  h.hand.fingertip = classification.fingertip;
  h.hand.effective_cohesive_index = config.c_eff;
  h.hand.configuration = config.notation;
  h.hand.contact_code = web.contact_code;
  h.hand.n0 = web.n0;
  h.hand.n1 = web.n1;
  h.hand.gauss_values = classification.gauss_values;

  // OPP_k.
  const int n_vf = static_cast<int>(config.vfs.size());
  for (size_t k = 0; k < oppositions.size(); ++k) {
    const OppositionSpace& o = oppositions[k];
    Require(o.vf_a >= 0 && o.vf_a < o.vf_b && o.vf_b < n_vf, "OPP" + std::to_string(k) + " names VFs " +
                                                                 std::to_string(o.vf_a) + ", " + std::to_string(o.vf_b));
    h.oppositions.push_back({static_cast<int>(k), o.vf_a, o.vf_b, o.type, o.strength});
  }

  // VF_k.
  for (int k = 0; k < n_vf; ++k) {
    HierarchyVirtualFinger vf;
    vf.index = k;
    vf.fingers = config.vfs[k].fingers;
    vf.cohesive_index = config.vfs[k].cohesive_index;
    vf.span = static_cast<int>(vf.fingers.size());
    for (const HierarchyOpposition& o : h.oppositions) {
      if (o.vf_a == k || o.vf_b == k) vf.oppositions.push_back(o.index);
    }
    h.vfs.push_back(vf);
  }

  // Posed hand (joint locations need the angles; shape needs only the model).
  std::optional<HandPose> pose;
  if (hand.model != nullptr && hand.q.has_value()) pose = hand.model->CalcForwardKinematics(*hand.q);
  const bool located = pose.has_value() && hand.X_WH.has_value();

  // VOLAR.
  h.volar.vf = vf_of[0];
  if (!web.intradigital[0].empty()) {
    const int c = web.intradigital[0].front();
    h.volar.active = true;
    h.volar.contact = c;
    h.volar.p_WQ = web.contacts[c].p_WQ;
    h.volar.n_W = web.contacts[c].n_W;
    h.volar.f_W = web.forces_W[c];
  }
  if (hand.model != nullptr) {
    const HandPose palm_pose = pose.has_value() ? *pose : hand.model->CalcForwardKinematics(HandJoints::Zero());
    h.volar.half_thickness = std::abs(palm_pose.p_HP.z());
  }

  // FINGER_i with its joints and segments.
  for (int finger = 1; finger <= kNumDigits; ++finger) {
    HierarchyFinger& f = h.fingers[finger - 1];
    f.finger = finger;
    f.vf = vf_of[finger];
    f.active = !web.intradigital[finger].empty();
    if (hand.q.has_value()) {
      f.abduct_angle = (*hand.q)[AbductDof(finger)];
    } else if (finger == 1) {
      f.abduct_angle = classification.thumb_abduction;
    }
    if (hand.model != nullptr) f.radius = hand.model->segment((finger - 1) * kSegmentsPerDigit).radius;
    for (int k = 0; k < kNumHierarchyJoints; ++k) {
      HierarchyJoint& j = f.joints[k];
      j.index = k;
      j.dof = k < 3 ? FlexDof(finger, k) : -1;
      if (j.dof >= 0 && hand.q.has_value()) j.flex_angle = (*hand.q)[j.dof];
      if (located) j.p_WJ = *hand.X_WH * pose->p_HJ[finger - 1][k];
    }
    for (int s = 0; s < kNumFingerSegments; ++s) {
      HierarchySegment& seg = f.segments[s];
      seg.index = s;
      if (hand.model != nullptr) {
        const SegmentGeometry& g = hand.model->segment((finger - 1) * kSegmentsPerDigit + s);
        seg.length = g.length;
        seg.radius = g.radius;
      }
    }
    for (int c : web.intradigital[finger]) {
      Require(web.contacts[c].segment >= 0 && web.contacts[c].segment < kNumFingerSegments,
              "contact " + std::to_string(c) + " has segment " + std::to_string(web.contacts[c].segment));
      HierarchySegment& seg = f.segments[web.contacts[c].segment];
      seg.active = true;
      seg.contact = c;
      seg.p_WQ = web.contacts[c].p_WQ;
      seg.n_W = web.contacts[c].n_W;
      seg.f_W = web.forces_W[c];
    }
  }
  return h;
}

}  // namespace pbd

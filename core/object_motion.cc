#include "core/object_motion.h"

#include "core/error.h"

namespace pbd {

std::vector<Eigen::Isometry3d> CollectHandPoses(const Demonstration& demo) {
  std::vector<Eigen::Isometry3d> out;
  out.reserve(demo.frames.size());
  for (const Frame& f : demo.frames) out.push_back(f.X_WH);
  return out;
}

ManipulationMotion CalcManipulationMotion(const std::vector<Eigen::Isometry3d>& X_WH, const MotionProfiles& profiles,
                                          int subtask, int grasp_frame, int ungrasp_frame,
                                          const std::string& object_id, const Eigen::Isometry3d& X_WO_grasp,
                                          HandReference reference) {
  const std::string where = "subtask " + std::to_string(subtask);
  const int n = static_cast<int>(X_WH.size());
  if (grasp_frame >= ungrasp_frame) {
    throw InputError(where + ": grasp " + std::to_string(grasp_frame) + ", ungrasp " + std::to_string(ungrasp_frame) +
                     ": expected grasp < ungrasp");
  }
  if (grasp_frame < 0 || ungrasp_frame >= n) {
    throw InputError(where + ": frames " + std::to_string(grasp_frame) + ".." + std::to_string(ungrasp_frame) +
                     ": expected inside the " + std::to_string(n) + " hand poses");
  }
  if (reference == HandReference::kFingertipPolygon && static_cast<int>(profiles.X_WA.size()) != n) {
    throw InputError(where + ": fingertip polygon frames: expected " + std::to_string(n) + ", got " +
                     std::to_string(profiles.X_WA.size()));
  }
  if (!IsFiniteRigid(X_WO_grasp)) throw InputError(where + ": object pose at the grasp: expected a finite rigid transform");
  ManipulationMotion m;
  m.subtask = subtask;
  m.object_id = object_id;
  m.grasp_frame = grasp_frame;
  m.ungrasp_frame = ungrasp_frame;
  if (ungrasp_frame - grasp_frame <= 2) {
    m.warnings.push_back(where + ": manipulation phase of " + std::to_string(ungrasp_frame - grasp_frame - 1) +
                         " frame(s); the object motion rests on the grasp and ungrasp frames only");
  }
  const bool have_polygon = static_cast<int>(profiles.X_WA.size()) == n;
  const auto Orthonormalize = [](Eigen::Isometry3d X) {
    X.linear() = Eigen::Quaterniond(X.linear()).normalized().toRotationMatrix();
    return X;
  };
  const Eigen::Isometry3d P_k_inv = X_WH[static_cast<size_t>(grasp_frame)].inverse();
  const Eigen::Isometry3d A_k_inv =
      have_polygon ? profiles.X_WA[static_cast<size_t>(grasp_frame)].inverse() : Eigen::Isometry3d::Identity();
  for (int f = grasp_frame; f <= ungrasp_frame; ++f) {
    // Kang §6.3.2 eq. (5): ΔT_{k,k+j} = T_hand^{k+j} (T_hand^k)^-1, for the palm (proximal) and for
    // the fingertip polygon (hand and fingers).
    const Eigen::Isometry3d dP = Orthonormalize(X_WH[static_cast<size_t>(f)] * P_k_inv);
    const Eigen::Isometry3d dA = have_polygon ? Orthonormalize(profiles.X_WA[static_cast<size_t>(f)] * A_k_inv) : dP;
    const Eigen::Isometry3d dD = Orthonormalize(dA * dP.inverse());
    const Eigen::Isometry3d dT = reference == HandReference::kFingertipPolygon ? dA : dP;
    Eigen::Isometry3d X = dT * X_WO_grasp;
    X.linear() = Eigen::Quaterniond(X.linear()).normalized().toRotationMatrix();
    m.total.push_back(dT);
    m.proximal.push_back(dP);
    m.distal.push_back(dD);
    m.X_WO.push_back(X);
  }
  return m;
}

Eigen::Isometry3d FindObjectPose(const Demonstration& demo, const std::string& object_id, int frame) {
  const DemoObject* obj = nullptr;
  for (const DemoObject& o : demo.objects) {
    if (o.id == object_id) obj = &o;
  }
  if (obj == nullptr) throw InputError("object '" + object_id + "': not in the demonstration");
  if (frame >= 0 && frame < static_cast<int>(demo.frames.size())) {
    for (const ObjectPose& p : demo.frames[static_cast<size_t>(frame)].objects) {
      if (p.object_id == object_id) return p.X_WO;
    }
  }
  if (obj->X_WO_before) return *obj->X_WO_before;
  throw InputError("object '" + object_id + "': no pose at frame " + std::to_string(frame) +
                   " (not tracked, no X_WO_before)");
}

std::vector<std::vector<Eigen::Isometry3d>> CalcObjectTrajectories(const Demonstration& demo,
                                                                   const std::vector<ManipulationMotion>& motions) {
  const int n = static_cast<int>(demo.frames.size());
  std::vector<std::vector<Eigen::Isometry3d>> out(demo.objects.size());
  for (size_t i = 0; i < demo.objects.size(); ++i) {
    const DemoObject& o = demo.objects[i];
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    bool have = false;
    if (o.X_WO_before) {
      X = *o.X_WO_before;
      have = true;
    } else if (n > 0) {
      for (const ObjectPose& p : demo.frames[0].objects) {
        if (p.object_id == o.id) {
          X = p.X_WO;
          have = true;
        }
      }
    }
    if (!have) throw InputError("object '" + o.id + "': no initial pose (no X_WO_before, not tracked at frame 0)");
    out[i].assign(static_cast<size_t>(n), X);
  }
  for (const ManipulationMotion& m : motions) {
    size_t idx = demo.objects.size();
    for (size_t i = 0; i < demo.objects.size(); ++i) {
      if (demo.objects[i].id == m.object_id) idx = i;
    }
    if (idx == demo.objects.size()) throw InputError("object motion: object '" + m.object_id + "': not in the demonstration");
    if (m.grasp_frame < 0 || m.ungrasp_frame >= n ||
        static_cast<int>(m.X_WO.size()) != m.ungrasp_frame - m.grasp_frame + 1) {
      throw InputError("object motion: subtask " + std::to_string(m.subtask) + ": frames outside the demonstration");
    }
    for (int f = m.grasp_frame; f < n; ++f) {
      out[idx][static_cast<size_t>(f)] = f <= m.ungrasp_frame ? m.X_WO[static_cast<size_t>(f - m.grasp_frame)] : m.X_WO.back();
    }
  }
  return out;
}

}  // namespace pbd

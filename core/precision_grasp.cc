#include "core/precision_grasp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <Eigen/Eigenvalues>
#include <nlopt.h>

#include "core/chain_ik.h"
#include "core/error.h"
#include "core/robot_collision.h"

namespace pbd {

namespace {

// Least-squares plane / line of a point set: centroid and the covariance eigen-decomposition
// (eigenvalues ascending).
struct PointFit {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();
};

PointFit FitPoints(const std::vector<Eigen::Vector3d>& points) {
  PointFit fit;
  for (const Eigen::Vector3d& p : points) fit.centroid += p;
  fit.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - fit.centroid) * (p - fit.centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  fit.eigenvalues = eig.eigenvalues();
  fit.eigenvectors = eig.eigenvectors();
  return fit;
}

bool IsCollinear(const PointFit& fit, std::size_t count) {
  if (count < 3) return true;
  return fit.eigenvalues[1] <= 1e-12 * fit.eigenvalues[2] + 1e-18;
}

}  // namespace

Eigen::Isometry3d ContactFrame::X_WC() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = l;
  X.linear().col(1) = m;
  X.linear().col(2) = n;
  X.translation() = c;
  return X;
}

ContactFrame CalcContactFrame(const Eigen::Vector3d& p_c0, const std::vector<Eigen::Vector3d>& p_ci,
                              const Eigen::Vector3d& fallback_normal, const Eigen::Vector3d* p_inside) {
  if (p_ci.empty()) throw InputError("contact frame: contacts: expected at least 2 points, got 1");
  if (!p_c0.allFinite()) throw InputError("contact frame: p_c0: expected a finite point");
  std::vector<Eigen::Vector3d> all = {p_c0};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p_ci.size(); ++i) {
    if (!p_ci[i].allFinite()) throw InputError("contact frame: p_c" + std::to_string(i + 1) + ": expected a finite point");
    sum += p_ci[i];
    all.push_back(p_ci[i]);
  }
  const double count = static_cast<double>(p_ci.size());
  ContactFrame frame;
  // Kang §7.8.1: c = ½(p_c0 + (1/N) Σ p_ci), l = Σ p_ci − N p_c0.
  frame.c = 0.5 * (p_c0 + sum / count);
  const Eigen::Vector3d l = sum - count * p_c0;
  if (l.norm() < 1e-12) throw InputError("contact frame: l = sum(p_ci - p_c0): expected a non-zero vector, got 0");
  const Eigen::Vector3d l_hat = l.normalized();
  const PointFit fit = FitPoints(all);
  Eigen::Vector3d v;
  if (IsCollinear(fit, all.size())) {
    v = fallback_normal - fallback_normal.dot(l_hat) * l_hat;
    if (!v.allFinite() || v.norm() < 1e-9) {
      throw InputError("contact frame: fallback normal: expected a direction not parallel to l, got " +
                       FormatNumber(fallback_normal.x()) + " " + FormatNumber(fallback_normal.y()) + " " +
                       FormatNumber(fallback_normal.z()));
    }
    v.normalize();
  } else {
    v = fit.eigenvectors.col(0).normalized();
  }
  // Kang §7.8.1 sign rule: n = v if (v × l̂)·(p_cN − p_c0) > 0, else −v. It cannot decide when
  // p_cN − p_c0 lies along l (two contacts, or collinear ones): then n points from c into the
  // object (towards p_inside) when that is given, so the palm stays outside.
  const double side = v.cross(l_hat).dot(p_ci.back() - p_c0);
  if (std::abs(side) <= 1e-9 + 1e-6 * (p_ci.back() - p_c0).norm() && p_inside != nullptr && p_inside->allFinite()) {
    frame.n = v.dot(*p_inside - frame.c) >= 0.0 ? v : Eigen::Vector3d(-v);
  } else {
    frame.n = side > 0.0 ? v : Eigen::Vector3d(-v);
  }
  frame.l = (l - l.dot(frame.n) * frame.n).normalized();
  frame.m = frame.n.cross(frame.l);
  return frame;
}

std::vector<int> CullSurfacePoints(const std::vector<OrientedPoint>& points_O, const Eigen::Vector3d& n_O,
                                   const PrecisionGraspParams& params) {
  // Kang §7.8.2 step 2: faces with |n_f·n| > cos θ_f and edges with |n_e·n| > cos θ_e are culled.
  const double cos_f = std::cos(params.face_cull_angle);
  const double cos_e = std::cos(params.edge_cull_angle);
  std::vector<int> kept;
  for (std::size_t i = 0; i < points_O.size(); ++i) {
    const OrientedPoint& p = points_O[i];
    const double c = std::abs(p.n_O.dot(n_O));
    if ((p.kind == SurfacePointKind::kFace && c <= cos_f) || (p.kind == SurfacePointKind::kEdge && c <= cos_e)) {
      kept.push_back(static_cast<int>(i));
    }
  }
  return kept;
}

std::vector<Eigen::Vector3d> CalcLineSpacedPoints(const std::vector<Eigen::Vector3d>& points, int count) {
  PBD_DEMAND(points.size() >= 2 && count >= 1);
  // Kang §7.8.2 step 3: the least-squares line, directed from the first point towards the last.
  const PointFit fit = FitPoints(points);
  Eigen::Vector3d d = fit.eigenvectors.col(2).normalized();
  if (d.dot(points.back() - points.front()) < 0.0) d = -d;
  if (count == 1) return {fit.centroid};
  double t_min = std::numeric_limits<double>::infinity();
  double t_max = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) {
    const double t = (p - fit.centroid).dot(d);
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  }
  std::vector<Eigen::Vector3d> spaced;
  for (int i = 0; i < count; ++i) {
    const double t = t_min + (t_max - t_min) * static_cast<double>(i) / static_cast<double>(count - 1);
    spaced.push_back(fit.centroid + t * d);
  }
  return spaced;
}

int FindContactSurfacePoint(const std::vector<OrientedPoint>& points_O, const std::vector<int>& candidates,
                            const Eigen::Vector3d& p_O, const PrecisionGraspParams& params) {
  if (candidates.empty()) return -1;
  // The nearest face and the nearest edge candidate; faces are favoured (Kang §7.8.2): an edge
  // point is taken only when it is more than β_m nearer than every face point.
  int nearest_face = -1;
  int nearest_edge = -1;
  double face_d2 = std::numeric_limits<double>::infinity();
  double edge_d2 = std::numeric_limits<double>::infinity();
  for (int i : candidates) {
    const OrientedPoint& p = points_O[static_cast<std::size_t>(i)];
    const double d2 = (p.p_OP - p_O).squaredNorm();
    if (p.kind == SurfacePointKind::kFace) {
      if (d2 < face_d2) {
        face_d2 = d2;
        nearest_face = i;
      }
    } else if (d2 < edge_d2) {
      edge_d2 = d2;
      nearest_edge = i;
    }
  }
  const int nearest = nearest_face >= 0 && std::sqrt(face_d2) <= std::sqrt(edge_d2) + params.edge_margin
                          ? nearest_face
                          : nearest_edge;
  const OrientedPoint& s = points_O[static_cast<std::size_t>(nearest)];
  if (s.kind != SurfacePointKind::kFace) return nearest;
  // Kang §7.8.2 step 4: keep a margin β_m from the nearest edge where the face allows it, else
  // centre the contact between opposite edges. The face of s: candidate face points with normals
  // within same_face_angle of n_s, near s's tangent plane.
  const double cos_same = std::cos(params.same_face_angle);
  std::vector<Eigen::Vector3d> edges;
  for (const OrientedPoint& p : points_O) {
    if (p.kind != SurfacePointKind::kFace && p.n_O.dot(s.n_O) > 0.0) edges.push_back(p.p_OP);
  }
  if (edges.empty()) return nearest;
  int best_margin = -1;
  double best_margin_d2 = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, double>> face;  // (index, distance to the nearest edge)
  double max_edge_distance = 0.0;
  for (int i : candidates) {
    const OrientedPoint& p = points_O[static_cast<std::size_t>(i)];
    if (p.kind != SurfacePointKind::kFace || p.n_O.dot(s.n_O) < cos_same ||
        std::abs(s.n_O.dot(p.p_OP - s.p_OP)) > params.same_face_offset) {
      continue;
    }
    double e2 = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& e : edges) e2 = std::min(e2, (p.p_OP - e).squaredNorm());
    const double edge_distance = std::sqrt(e2);
    face.emplace_back(i, edge_distance);
    max_edge_distance = std::max(max_edge_distance, edge_distance);
    if (edge_distance >= params.edge_margin) {
      const double d2 = (p.p_OP - p_O).squaredNorm();
      if (d2 < best_margin_d2) {
        best_margin_d2 = d2;
        best_margin = i;
      }
    }
  }
  if (best_margin >= 0) return best_margin;
  // The face is narrower than 2 β_m: the points farthest from the edges, the nearest of them.
  int best_centre = nearest;
  double best_centre_d2 = std::numeric_limits<double>::infinity();
  for (const auto& [i, edge_distance] : face) {
    if (edge_distance < max_edge_distance - 0.0005) continue;
    const double d2 = (points_O[static_cast<std::size_t>(i)].p_OP - p_O).squaredNorm();
    if (d2 < best_centre_d2) {
      best_centre_d2 = d2;
      best_centre = i;
    }
  }
  return best_centre;
}

namespace {

// Pivot frame in the base at the mid posture and the tips' positions in it.
struct HandGeometry {
  Eigen::Isometry3d X_BP = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> p_PT;  // per finger of the declaration, mid posture
};

HandGeometry CalcHandGeometry(const RobotModel& hand) {
  const RobotHandDeclaration& decl = *hand.hand();
  const std::vector<Eigen::Isometry3d> X_BL = hand.CalcLinkPoses(hand.MidPositions());
  HandGeometry g;
  g.X_BP = X_BL[static_cast<std::size_t>(decl.pivot_link)] * decl.X_LP;
  for (const RobotFinger& f : decl.fingers) {
    g.p_PT.push_back(g.X_BP.inverse() * (X_BL[static_cast<std::size_t>(f.tip_link)] * f.p_LT));
  }
  return g;
}

}  // namespace

RobotContactEstimate EstimateRobotContacts(const RobotModel& hand, const FunctionalMapping& mapping,
                                           const std::vector<ContactPoint>& human_contacts_W,
                                           const std::vector<OrientedPoint>& points_O, const Eigen::Isometry3d& X_WO,
                                           const PrecisionGraspParams& params) {
  PBD_DEMAND(hand.hand().has_value());
  const RobotHandDeclaration& decl = *hand.hand();
  RobotContactEstimate estimate;
  // Each human finger's most distal contact stands for it.
  std::map<int, ContactPoint> tip_of_finger;
  std::vector<Eigen::Vector3d> all_human;
  for (const ContactPoint& c : human_contacts_W) {
    all_human.push_back(c.p_WQ);
    auto it = tip_of_finger.find(c.finger);
    if (it == tip_of_finger.end() || c.segment > it->second.segment) tip_of_finger[c.finger] = c;
  }
  // The primary VF: the one with the thumb (human finger 1), else one with a primary robot finger.
  const std::vector<VirtualFingerAssignment>& vfs = mapping.assignments;
  int primary = -1;
  for (std::size_t k = 0; k < vfs.size() && primary < 0; ++k) {
    if (!vfs[k].palm && std::count(vfs[k].human_fingers.begin(), vfs[k].human_fingers.end(), 1) > 0) primary = static_cast<int>(k);
  }
  for (std::size_t k = 0; k < vfs.size() && primary < 0; ++k) {
    if (vfs[k].palm) continue;
    for (int f : vfs[k].robot_fingers) {
      if (f >= 0 && f < static_cast<int>(decl.fingers.size()) &&
          decl.fingers[static_cast<std::size_t>(f)].role == RobotFingerRole::kPrimary) {
        primary = static_cast<int>(k);
      }
    }
  }
  for (std::size_t k = 0; k < vfs.size() && primary < 0; ++k) {
    if (!vfs[k].palm && !vfs[k].robot_fingers.empty()) primary = static_cast<int>(k);
  }
  if (primary < 0) {
    estimate.failure = "no virtual finger is played by a robot finger";
    return estimate;
  }
  std::vector<int> order = {primary};
  for (std::size_t k = 0; k < vfs.size(); ++k) {
    if (static_cast<int>(k) != primary && !vfs[k].palm) order.push_back(static_cast<int>(k));
  }

  // Kang §7.8.2 step 1: the plane Π of the human fingertip contacts.
  std::vector<Eigen::Vector3d> human_tips;
  for (int k : order) {
    for (int f : vfs[static_cast<std::size_t>(k)].human_fingers) {
      auto it = tip_of_finger.find(f);
      if (it != tip_of_finger.end()) human_tips.push_back(it->second.p_WQ);
    }
  }
  if (human_tips.size() < 2) {
    estimate.failure = "fewer than 2 human fingertip contacts on the virtual fingers";
    return estimate;
  }
  PointFit plane = FitPoints(human_tips);
  std::size_t plane_count = human_tips.size();
  if (IsCollinear(plane, plane_count)) {
    plane = FitPoints(all_human);  // every contact (all segments) when the fingertips are collinear
    plane_count = all_human.size();
  }
  Eigen::Vector3d plane_normal;
  if (!IsCollinear(plane, plane_count)) {
    plane_normal = plane.eigenvectors.col(0).normalized();
  } else {
    // Documented fallback: the coordinate axis most perpendicular to the contact line.
    const Eigen::Vector3d line = plane.eigenvectors.col(2);
    int axis = 0;
    line.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d a = Eigen::Vector3d::Unit(axis);
    plane_normal = (a - a.dot(line) * line).normalized();
  }
  estimate.plane_normal_W = plane_normal;
  const Eigen::Vector3d human_centroid = FitPoints(human_tips).centroid;

  // Kang §7.8.2 step 3: the hypothesised robot contacts, VF by VF.
  const HandGeometry geometry = CalcHandGeometry(hand);
  // Which robot fingers play each VF: the functional mapping's (a finger listed by two VFs used
  // once, its first VF). The fingers of the non-primary VFs then go round again in the order of
  // their tips along the pivot's y — the human index → little direction of a right hand — the VFs
  // taking them in the order of their lowest human finger, each as many as the mapping gave it: the
  // hand's physical finger order, not its finger names, follows the human's (docs/translator.md).
  std::vector<std::vector<int>> robot_of(vfs.size());
  // A VF whose robot fingers all play an earlier VF (fewer robot fingers than VFs: the gripper's
  // jaw for both of a disc grasp's finger VFs) lends that VF its human fingers: the shared robot
  // finger goes where all of them touch.
  std::vector<std::vector<int>> human_of(vfs.size());
  for (std::size_t k = 0; k < vfs.size(); ++k) human_of[k] = vfs[k].human_fingers;
  {
    std::vector<int> first_vf(decl.fingers.size(), -1);
    for (int k : order) {
      for (int f : vfs[static_cast<std::size_t>(k)].robot_fingers) {
        PBD_DEMAND(f >= 0 && f < static_cast<int>(decl.fingers.size()));
        if (first_vf[static_cast<std::size_t>(f)] < 0) {
          first_vf[static_cast<std::size_t>(f)] = k;
          robot_of[static_cast<std::size_t>(k)].push_back(f);
        }
      }
      const std::vector<int>& listed = vfs[static_cast<std::size_t>(k)].robot_fingers;
      if (robot_of[static_cast<std::size_t>(k)].empty() && !listed.empty() && k != primary) {
        const int host = first_vf[static_cast<std::size_t>(listed.front())];
        if (host != primary) {
          std::vector<int>& h = human_of[static_cast<std::size_t>(host)];
          h.insert(h.end(), vfs[static_cast<std::size_t>(k)].human_fingers.begin(), vfs[static_cast<std::size_t>(k)].human_fingers.end());
        }
      }
    }
    auto by_pivot_y = [&](int a, int b) {
      return geometry.p_PT[static_cast<std::size_t>(a)].y() < geometry.p_PT[static_cast<std::size_t>(b)].y();
    };
    std::vector<int> secondary_vfs(order.begin() + 1, order.end());
    auto lowest_human = [&](int k) {
      const std::vector<int>& h = vfs[static_cast<std::size_t>(k)].human_fingers;
      return h.empty() ? std::numeric_limits<int>::max() : *std::min_element(h.begin(), h.end());
    };
    std::stable_sort(secondary_vfs.begin(), secondary_vfs.end(),
                     [&](int a, int b) { return lowest_human(a) < lowest_human(b); });
    std::vector<int> pool;
    for (int k : secondary_vfs) pool.insert(pool.end(), robot_of[static_cast<std::size_t>(k)].begin(), robot_of[static_cast<std::size_t>(k)].end());
    std::stable_sort(pool.begin(), pool.end(), by_pivot_y);
    std::size_t next = 0;
    for (int k : secondary_vfs) {
      for (int& f : robot_of[static_cast<std::size_t>(k)]) f = pool[next++];
      std::stable_sort(robot_of[static_cast<std::size_t>(k)].begin(), robot_of[static_cast<std::size_t>(k)].end(), by_pivot_y);
    }
    std::stable_sort(robot_of[static_cast<std::size_t>(primary)].begin(), robot_of[static_cast<std::size_t>(primary)].end(), by_pivot_y);
  }
  for (int k : order) {
    const std::vector<int>& robot = robot_of[static_cast<std::size_t>(k)];
    if (robot.empty()) continue;
    std::vector<Eigen::Vector3d> human;
    for (int f : human_of[static_cast<std::size_t>(k)]) {
      auto it = tip_of_finger.find(f);
      if (it != tip_of_finger.end()) human.push_back(it->second.p_WQ);
    }
    if (human.empty()) {
      estimate.failure = "virtual finger " + std::to_string(k) + " has no human contact";
      return estimate;
    }
    std::vector<Eigen::Vector3d> hypotheses;
    const int count = static_cast<int>(robot.size());
    double min_spacing = 0.0;  // robot fingertips side by side must not overlap
    for (int f : robot) min_spacing = std::max(min_spacing, 2.0 * decl.fingers[static_cast<std::size_t>(f)].tip_radius);
    min_spacing += params.fingertip_clearance;
    if (human.size() >= 2) {
      hypotheses = CalcLineSpacedPoints(human, count);
      if (count >= 2) {
        const Eigen::Vector3d first = hypotheses.front();
        const Eigen::Vector3d span = hypotheses.back() - first;
        const double spacing = span.norm() / (count - 1);
        if (spacing < min_spacing && span.norm() > 1e-12) {
          // Spread about the same centre to the robot's spacing.
          const Eigen::Vector3d centre = first + 0.5 * span;
          const Eigen::Vector3d dir = span.normalized();
          for (int i = 0; i < count; ++i) {
            hypotheses[static_cast<std::size_t>(i)] = centre + (static_cast<double>(i) - 0.5 * (count - 1)) * min_spacing * dir;
          }
        }
      }
    } else {
      Eigen::Vector3d across = plane_normal.cross(human.front() - human_centroid);
      if (across.norm() < 1e-9) {
        Eigen::Vector3d t2;
        CalcTangentBasis(plane_normal, &across, &t2);
      }
      across.normalize();
      for (int i = 0; i < count; ++i) {
        const double offset =
            (static_cast<double>(i) - 0.5 * (count - 1)) * std::max(params.single_finger_vf_spacing, min_spacing);
        hypotheses.push_back(human.front() + offset * across);
      }
    }
    for (int i = 0; i < count; ++i) {
      estimate.fingers.push_back(robot[static_cast<std::size_t>(i)]);
      estimate.finger_vfs.push_back(k);
      estimate.hypotheses_W.push_back(hypotheses[static_cast<std::size_t>(i)]);
    }
    if (k == primary) estimate.primary_count = count;
  }

  // The secondary fingers side by side (in pivot-y order, across VFs) no closer than their tips
  // are at the mid posture (less 10 %): a hand larger than the human's cannot bring adjacent
  // fingers as close as the human's without their links meeting, so the hypotheses are spread
  // about their centroid, in Π, until the closest pair is that far apart (at most 1.5 times).
  {
    std::vector<std::size_t> secondary;
    for (std::size_t i = static_cast<std::size_t>(estimate.primary_count); i < estimate.fingers.size(); ++i) secondary.push_back(i);
    std::stable_sort(secondary.begin(), secondary.end(), [&](std::size_t a, std::size_t b) {
      return geometry.p_PT[static_cast<std::size_t>(estimate.fingers[a])].y() < geometry.p_PT[static_cast<std::size_t>(estimate.fingers[b])].y();
    });
    double scale = 1.0;
    for (std::size_t k = 1; k < secondary.size(); ++k) {
      const int a = estimate.fingers[secondary[k - 1]], b = estimate.fingers[secondary[k]];
      const double wanted = 1.1 * (geometry.p_PT[static_cast<std::size_t>(a)] - geometry.p_PT[static_cast<std::size_t>(b)]).norm();
      const double apart = (estimate.hypotheses_W[secondary[k]] - estimate.hypotheses_W[secondary[k - 1]]).norm();
      if (apart > 1e-9) scale = std::max(scale, wanted / apart);
    }
    scale = std::min(scale, 1.5);
    if (scale > 1.0 && secondary.size() >= 2) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (std::size_t i : secondary) centre += estimate.hypotheses_W[i];
      centre /= static_cast<double>(secondary.size());
      for (std::size_t i : secondary) {
        Eigen::Vector3d d = estimate.hypotheses_W[i] - centre;
        d -= d.dot(plane_normal) * plane_normal;
        estimate.hypotheses_W[i] += (scale - 1.0) * d;
      }
    }
  }

  // Kang §7.8.2 steps 2 and 4: cull, then snap to the surface with the edge margin.
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  const std::vector<int> candidates = CullSurfacePoints(points_O, X_OW.linear() * plane_normal, params);
  if (candidates.empty()) {
    estimate.failure = "no object surface point survives the face/edge culling";
    return estimate;
  }
  for (std::size_t i = 0; i < estimate.fingers.size(); ++i) {
    const int index = FindContactSurfacePoint(points_O, candidates, X_OW * estimate.hypotheses_W[i], params);
    const OrientedPoint& p = points_O[static_cast<std::size_t>(index)];
    const Eigen::Vector3d p_W = X_WO * p.p_OP;
    for (std::size_t j = 0; j < estimate.p_W.size(); ++j) {
      const double r_i = decl.fingers[static_cast<std::size_t>(estimate.fingers[i])].tip_radius;
      const double r_j = decl.fingers[static_cast<std::size_t>(estimate.fingers[j])].tip_radius;
      const double apart = (estimate.p_W[j] - p_W).norm();
      if (apart < r_i + r_j) {
        estimate.failure = "the contact points of fingers '" +
                           decl.fingers[static_cast<std::size_t>(estimate.fingers[j])].name + "' and '" +
                           decl.fingers[static_cast<std::size_t>(estimate.fingers[i])].name + "' are " + FormatMillimetres(apart) +
                           " apart, closer than their fingertips (" + FormatMillimetres(r_i + r_j) + ")";
        return estimate;
      }
    }
    estimate.point_indices.push_back(index);
    estimate.p_W.push_back(p_W);
    estimate.n_W.push_back((X_WO.linear() * p.n_O).normalized());
  }
  // Two contact fingers (a gripper's jaws) hold only with an antipodal pair — two point contacts
  // with friction are in force closure only when the line through them lies in both friction
  // cones (Nguyen 1988): of the candidate pairs within 3 cm of the hypotheses whose normals are
  // within 15° of opposite and whose connecting line is within 15° of both inward normals, the
  // pair nearest the hypotheses (least sum of squared distances) replaces the snapped points.
  if (estimate.fingers.size() == 2) {
    const Eigen::Vector3d h0_O = X_OW * estimate.hypotheses_W[0];
    const Eigen::Vector3d h1_O = X_OW * estimate.hypotheses_W[1];
    const double cos15 = std::cos(DegToRad(15.0));
    std::vector<int> near0, near1;
    for (int c : candidates) {
      const Eigen::Vector3d& p = points_O[static_cast<std::size_t>(c)].p_OP;
      if ((p - h0_O).norm() <= 0.03) near0.push_back(c);
      if ((p - h1_O).norm() <= 0.03) near1.push_back(c);
    }
    int best0 = -1, best1 = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int i : near0) {
      const OrientedPoint& a = points_O[static_cast<std::size_t>(i)];
      const double d0 = (a.p_OP - h0_O).squaredNorm();
      if (d0 >= best_cost) continue;
      for (int j : near1) {
        const OrientedPoint& b = points_O[static_cast<std::size_t>(j)];
        const Eigen::Vector3d across = b.p_OP - a.p_OP;
        const double length = across.norm();
        if (length < 1e-9 || a.n_O.dot(b.n_O) > -cos15) continue;
        if (across.dot(-a.n_O) < cos15 * length || across.dot(b.n_O) < cos15 * length) continue;
        const double cost = d0 + (b.p_OP - h1_O).squaredNorm();
        if (cost < best_cost) {
          best_cost = cost;
          best0 = i;
          best1 = j;
        }
      }
    }
    if (best0 >= 0) {
      const int chosen[2] = {best0, best1};
      for (int k = 0; k < 2; ++k) {
        const OrientedPoint& q = points_O[static_cast<std::size_t>(chosen[k])];
        estimate.point_indices[static_cast<std::size_t>(k)] = chosen[k];
        estimate.p_W[static_cast<std::size_t>(k)] = X_WO * q.p_OP;
        estimate.n_W[static_cast<std::size_t>(k)] = (X_WO.linear() * q.n_O).normalized();
      }
    }
  }
  return estimate;
}

namespace {

// One evaluation of the hand pose: the IK posture (and, optionally, the inner optimisation),
// its criterion and how far it is from feasible.
struct PoseEvaluation {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
  std::vector<double> tip_errors;  // per contact finger (m)
  double violation = 0.0;          // 0: feasible (m-ish: tip errors beyond reach + penetrations)
  double compatibility = 0.0;
  double objective = 0.0;          // minimised: −C when feasible, 1 + 1000·violation otherwise
};

// The object poses at which the hand must clear the scene: the grasp, then params.also_X_WO's,
// the hand fixed on the object (X_WB there = X_WO' X_WO⁻¹ X_WB).
struct ScenePose {
  Eigen::Isometry3d move;  // X_WB there = move · X_WB at the grasp
  const std::vector<PrecisionGraspParams::Obstacle>* obstacles;
  std::string where;  // for the reason
};

std::vector<ScenePose> MakeScenePoses(const PrecisionGraspParams& params, const Eigen::Isometry3d& X_WO) {
  std::vector<ScenePose> poses{{Eigen::Isometry3d::Identity(), &params.obstacles, "grasp"}};
  for (const PrecisionGraspParams::ObjectPose& o : params.also_X_WO) poses.push_back({o.X_WO * X_WO.inverse(), &o.obstacles, o.name});
  return poses;
}

class PrecisionOptimizer {
 public:
  PrecisionOptimizer(const RobotModel& hand, const RobotCollisionModel& collision, const CollisionObject& object,
                     const Eigen::Isometry3d& X_WO, const RobotContactEstimate& estimate,
                     const Eigen::Isometry3d& X_WP0, const Eigen::Isometry3d& X_BP, const PrecisionGraspParams& params)
      : hand_(hand), decl_(*hand.hand()), collision_(collision), object_(object), X_WO_(X_WO), estimate_(estimate),
        X_WP0_(X_WP0), X_PB_(X_BP.inverse()), params_(params) {
    for (std::size_t k = 0; k < estimate.fingers.size(); ++k) {
      const RobotFinger& f = decl_.fingers[static_cast<std::size_t>(estimate.fingers[k])];
      // The tip pad's centre sits tip_radius off the surface along the outward normal.
      targets_.push_back(estimate.p_W[k] + f.tip_radius * estimate.n_W[k]);
      tip_links_.push_back(f.tip_link);
    }
    // Links checked against the object during the search: palm, the contact fingers and every
    // other non-finger link (unused fingers are placed afterwards).
    std::vector<bool> unused_link(hand.links().size(), false);
    for (std::size_t f = 0; f < decl_.fingers.size(); ++f) {
      if (std::find(estimate.fingers.begin(), estimate.fingers.end(), static_cast<int>(f)) != estimate.fingers.end()) continue;
      for (int link : decl_.fingers[f].links) unused_link[static_cast<std::size_t>(link)] = true;
    }
    for (std::size_t i = 0; i < hand.links().size(); ++i) {
      if (!unused_link[i]) checked_links_.push_back(static_cast<int>(i));
    }
    lower_ = hand.LowerLimits();
    upper_ = hand.UpperLimits();
    scene_ = MakeScenePoses(params, X_WO);
    ik_params_.max_iterations = params.ik_max_iterations;
    ik_params_.position_tolerance = params.ik_tolerance;
  }

  Eigen::Isometry3d BaseOf(const double* x) const {
    const Eigen::Vector3d t(x[0], x[1], x[2]);
    const Eigen::Vector3d r(x[3], x[4], x[5]);
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    delta.translation() = t;
    if (r.norm() > 0.0) delta.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    return X_WP0_ * delta * X_PB_;
  }

  // Kang §7.8.3 criterion of one contact finger: its block of the grasp Jacobian at the link point
  // that coincides with the contact point.
  double FingerCompatibility(const std::vector<Eigen::Isometry3d>& X_WL, const Eigen::VectorXd& q, std::size_t k) const {
    const RobotFinger& f = decl_.fingers[static_cast<std::size_t>(estimate_.fingers[k])];
    const Eigen::Vector3d p_LC = X_WL[static_cast<std::size_t>(f.tip_link)].inverse() * estimate_.p_W[k];
    return FingerCompatibilityAt(X_WL, q, k, p_LC);
  }

  double FingerCompatibilityAt(const std::vector<Eigen::Isometry3d>& X_WL, const Eigen::VectorXd& q, std::size_t k,
                               const Eigen::Vector3d& p_LC) const {
    return FingerCompatibilityAt(X_WL, q, k, p_LC, nullptr);
  }

  // Also reports the smallest singular value of the finger's 3 × n block (m/rad) when asked.
  double FingerCompatibilityAt(const std::vector<Eigen::Isometry3d>& X_WL, const Eigen::VectorXd& q, std::size_t k,
                               const Eigen::Vector3d& p_LC, double* min_singular) const {
    const RobotFinger& f = decl_.fingers[static_cast<std::size_t>(estimate_.fingers[k])];
    const Eigen::Matrix<double, 6, Eigen::Dynamic> full = hand_.CalcJacobian(X_WL, q, f.tip_link, p_LC);
    Eigen::MatrixXd j(3, static_cast<Eigen::Index>(f.positions.size()));
    for (std::size_t c = 0; c < f.positions.size(); ++c) j.col(static_cast<Eigen::Index>(c)) = full.block<3, 1>(3, f.positions[c]);
    if (min_singular != nullptr) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Eigen::Matrix3d(j * j.transpose()), Eigen::EigenvaluesOnly);
      *min_singular = std::sqrt(std::max(eig.eigenvalues()[0], 0.0));
    }
    return CalcContactCompatibilityIndex(j, {estimate_.n_W[k]}, params_.quality.normal_weight,
                                         params_.quality.tangent_weight);
  }

  // Σ_f C_f, and the smallest singular value over the contact fingers' blocks.
  double Compatibility(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q, double* min_singular) const {
    const std::vector<Eigen::Isometry3d> X_WL = hand_.CalcLinkPoses(q, X_WB);
    double c = 0.0;
    *min_singular = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < estimate_.fingers.size(); ++k) {
      const RobotFinger& f = decl_.fingers[static_cast<std::size_t>(estimate_.fingers[k])];
      const Eigen::Vector3d p_LC = X_WL[static_cast<std::size_t>(f.tip_link)].inverse() * estimate_.p_W[k];
      double sigma = 0.0;
      c += FingerCompatibilityAt(X_WL, q, k, p_LC, &sigma);
      *min_singular = std::min(*min_singular, sigma);
    }
    return c;
  }

  // Fingertip k's residual to its target.
  double TipError(const std::vector<Eigen::Isometry3d>& X_WL, std::size_t k) const {
    const RobotFinger& f = decl_.fingers[static_cast<std::size_t>(estimate_.fingers[k])];
    return (X_WL[static_cast<std::size_t>(f.tip_link)] * f.p_LT - targets_[k]).norm();
  }

  ChainIkResult SolveTips(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q0, const std::vector<int>& fingers,
                          const std::vector<Eigen::Vector3d>& targets, int iterations) const {
    ChainIkParams p = ik_params_;
    p.max_iterations = iterations;
    return SolveFingertipPositions(hand_, fingers, targets, q0, p, X_WB);
  }

  // Kang §7.8.1 inner level for contact finger k (> 3 joints): θ̇ = (I − J⁺J) κ, κ = λ ∂C/∂θ, the tip
  // re-placed on its contact after each step; stops when a limit would be exceeded or |θ̇δt| is
  // below the threshold.
  void OptimizeFinger(const Eigen::Isometry3d& X_WB, std::size_t k, Eigen::VectorXd* q) const {
    const RobotFinger& f = decl_.fingers[static_cast<std::size_t>(estimate_.fingers[k])];
    const int n = static_cast<int>(f.positions.size());
    if (n <= 3) return;
    double eta = -1.0;
    std::vector<Eigen::Isometry3d> X_WL = hand_.CalcLinkPoses(*q, X_WB);
    double c0 = FingerCompatibility(X_WL, *q, k);
    for (int it = 0; it < params_.inner_max_iterations; ++it) {
      const Eigen::Vector3d p_LC = X_WL[static_cast<std::size_t>(f.tip_link)].inverse() * estimate_.p_W[k];
      Eigen::VectorXd grad(n);
      for (int c = 0; c < n; ++c) {
        Eigen::VectorXd qp = *q;
        qp[f.positions[static_cast<std::size_t>(c)]] += params_.gradient_step;
        grad[c] = (FingerCompatibilityAt(hand_.CalcLinkPoses(qp, X_WB), qp, k, p_LC, nullptr) - c0) / params_.gradient_step;
      }
      const Eigen::Matrix<double, 6, Eigen::Dynamic> full = hand_.CalcJacobian(X_WL, *q, f.tip_link, f.p_LT);
      Eigen::MatrixXd j(3, n);
      for (int c = 0; c < n; ++c) j.col(c) = full.block<3, 1>(3, f.positions[static_cast<std::size_t>(c)]);
      const Eigen::Matrix3d jjt = j * j.transpose();
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(jjt);
      if (ldlt.info() != Eigen::Success || std::abs(jjt.determinant()) < 1e-18) return;
      const Eigen::MatrixXd pinv = j.transpose() * ldlt.solve(Eigen::Matrix3d::Identity());  // J⁺ = Jᵀ(JJᵀ)⁻¹
      const Eigen::VectorXd thetadot = (Eigen::MatrixXd::Identity(n, n) - pinv * j) * grad;
      if (eta < 0.0) {
        if (thetadot.norm() < 1e-12) return;
        eta = params_.inner_first_step / thetadot.norm();  // λδt, fixed from here on
      }
      const Eigen::VectorXd step = eta * thetadot;
      if (step.norm() < params_.inner_step_threshold) return;
      Eigen::VectorXd q_new = *q;
      for (int c = 0; c < n; ++c) {
        const int idx = f.positions[static_cast<std::size_t>(c)];
        q_new[idx] += step[c];
        if (q_new[idx] < lower_[idx] || q_new[idx] > upper_[idx]) return;  // a limit would be exceeded
      }
      // The step keeps the tip only to first order: put it back on the contact.
      const ChainIkResult ik = SolveTips(X_WB, q_new, {estimate_.fingers[k]}, {targets_[k]}, 10);
      X_WL = hand_.CalcLinkPoses(ik.q, X_WB);
      double sigma = 0.0;
      const Eigen::Vector3d p_LC_new = X_WL[static_cast<std::size_t>(f.tip_link)].inverse() * estimate_.p_W[k];
      const double c_new = FingerCompatibilityAt(X_WL, ik.q, k, p_LC_new, &sigma);
      if (sigma < params_.min_singular_value) return;  // as close to a singularity as allowed
      if (TipError(X_WL, k) > params_.ik_tolerance * 10.0 || c_new <= c0) {
        eta *= 0.5;  // no gain: a shorter step next time
        X_WL = hand_.CalcLinkPoses(*q, X_WB);
        continue;
      }
      *q = ik.q;
      c0 = c_new;
    }
  }

  // Link penetrations of the checked links (m, ≥ 0), tips allowed tip_link_allowance.
  double Penetration(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q, double* max_depth,
                     int* worst_link) const {
    const PosedRobotHand posed = collision_.Pose(X_WB, q);
    double total = 0.0;
    *max_depth = 0.0;
    *worst_link = -1;
    for (int link : checked_links_) {
      const LinkCollisionShapes& shapes = posed.links[static_cast<std::size_t>(link)];
      if (shapes.segments.empty() && shapes.polyhedra.empty()) continue;
      const LinkObjectProximity prox = CalcLinkObjectProximity(shapes, object_, X_WO_);
      double depth = prox.penetrating ? std::max(-prox.distance, 1e-4) : std::max(0.0, -prox.distance);
      const bool tip = std::find(tip_links_.begin(), tip_links_.end(), link) != tip_links_.end();
      if (tip) depth = std::max(0.0, depth - params_.tip_link_allowance);
      if (depth > *max_depth) {
        *max_depth = depth;
        *worst_link = link;
      }
      total += depth;
    }
    return total;
  }

  // How far the checked links come within support_clearance of the support or of an obstacle, or
  // into them (m, ≥ 0), summed over the links and the object poses (the grasp's, also_X_WO's).
  double SceneShortfall(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q) const {
    double total = 0.0;
    const double margin = params_.support_clearance;
    for (const ScenePose& at : scene_) {
      if (!params_.support_z && at.obstacles->empty()) continue;
      const PosedRobotHand posed = collision_.Pose(at.move * X_WB, q);
      for (int link : checked_links_) {
        const LinkCollisionShapes& shapes = posed.links[static_cast<std::size_t>(link)];
        if (params_.support_z) total += std::max(0.0, margin - CalcLinkSupportGap(shapes, *params_.support_z));
        if (at.obstacles->empty() || (shapes.segments.empty() && shapes.polyhedra.empty())) continue;
        // The link's bounding sphere (W): an obstacle whose box it stays margin clear of is skipped.
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
        double r = 0.0;
        for (const FingerSegment& seg : shapes.segments) {
          lo = lo.cwiseMin(seg.p_A).cwiseMin(seg.p_B);
          hi = hi.cwiseMax(seg.p_A).cwiseMax(seg.p_B);
          r = std::max({r, seg.radius_a, seg.radius_b});
        }
        for (const ConvexPolyhedron& poly : shapes.polyhedra) {
          for (const Eigen::Vector3d& v : poly.vertices) {
            lo = lo.cwiseMin(v);
            hi = hi.cwiseMax(v);
          }
        }
        const Eigen::Vector3d centre = 0.5 * (lo + hi);
        const double radius = 0.5 * (hi - lo).norm() + r;
        for (const PrecisionGraspParams::Obstacle& o : *at.obstacles) {
          const MeshBounds& b = o.object->bounds();
          const Eigen::Vector3d c_O = o.X_WO.inverse() * centre;
          const double box_gap = (b.min - c_O).cwiseMax(c_O - b.max).cwiseMax(0.0).norm();
          if (box_gap - radius > margin) continue;
          total += std::max(0.0, margin - CalcLinkObjectProximity(shapes, *o.object, o.X_WO).distance);
        }
      }
    }
    return total;
  }

  PoseEvaluation Evaluate(const double* x, const Eigen::VectorXd& q_warm, bool inner) const {
    PoseEvaluation e;
    e.X_WB = BaseOf(x);
    const ChainIkResult ik = SolveTips(e.X_WB, q_warm, estimate_.fingers, targets_, params_.ik_max_iterations);
    e.q = ik.q;
    e.tip_errors = ik.position_residuals;
    const double reach = 0.1 * params_.contact_tolerance;
    for (double err : e.tip_errors) e.violation += std::max(0.0, err - reach);
    if (e.violation == 0.0 && inner) {
      for (std::size_t k = 0; k < estimate_.fingers.size(); ++k) OptimizeFinger(e.X_WB, k, &e.q);
    }
    double depth = 0.0;
    int link = -1;
    e.violation += Penetration(e.X_WB, e.q, &depth, &link);
    e.violation += SceneShortfall(e.X_WB, e.q);
    if (e.violation == 0.0) {
      const PosedRobotHand posed = collision_.Pose(e.X_WB, e.q);
      if (!FindFingerCollisions(posed).empty()) e.violation += 1e-3;
    }
    double sigma = 0.0;
    e.compatibility = Compatibility(e.X_WB, e.q, &sigma);
    // The criterion grows without bound towards a singular finger posture: keep away from it.
    e.violation += std::max(0.0, params_.min_singular_value - sigma);
    e.objective = e.violation > 0.0 ? 1.0 + 1000.0 * e.violation : -e.compatibility;
    return e;
  }

  const std::vector<Eigen::Vector3d>& targets() const { return targets_; }

 private:
  const RobotModel& hand_;
  const RobotHandDeclaration& decl_;
  const RobotCollisionModel& collision_;
  const CollisionObject& object_;
  Eigen::Isometry3d X_WO_;
  const RobotContactEstimate& estimate_;
  Eigen::Isometry3d X_WP0_;
  Eigen::Isometry3d X_PB_;
  const PrecisionGraspParams& params_;
  std::vector<Eigen::Vector3d> targets_;
  std::vector<int> tip_links_;
  std::vector<int> checked_links_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  std::vector<ScenePose> scene_;  // the grasp, then one per also_X_WO
  ChainIkParams ik_params_;
};

struct NmState {
  const PrecisionOptimizer* optimizer = nullptr;
  std::optional<PoseEvaluation> best;  // lowest objective so far (its pose in best_x)
  std::vector<double> best_x;
  Eigen::VectorXd q_start;
  bool inner = true;
  bool feasibility_only = false;  // phase 1: minimise the violation, stop when it reaches 0
  int evaluations = 0;
  bool failed = false;
  std::string error;
};

double Objective(const NmState& state, const PoseEvaluation& e) {
  return state.feasibility_only ? e.violation : e.objective;
}

double PrecisionNmObjective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  NmState* state = static_cast<NmState*>(data);
  try {
    const Eigen::VectorXd& warm = state->best ? state->best->q : state->q_start;
    PoseEvaluation e = state->optimizer->Evaluate(x, warm, state->inner);
    ++state->evaluations;
    const double objective = Objective(*state, e);
    if (!state->best || objective < Objective(*state, *state->best)) {
      state->best = std::move(e);
      state->best_x.assign(x, x + 6);
    }
    return objective;
  } catch (const std::exception& ex) {
    state->failed = true;
    state->error = ex.what();
    return std::numeric_limits<double>::infinity();
  }
}

// NLopt's Nelder–Mead (LN_NELDERMEAD) from x; whatever stops it (tolerances, the caps, round-off),
// the best evaluation stays in `state`.
void RunNelderMead(NmState* state, double* x, const double* step, const PrecisionGraspParams& params, int max_evaluations,
                   double max_time) {
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, 6);
  PBD_DEMAND(opt != nullptr);
  nlopt_set_min_objective(opt, PrecisionNmObjective, state);
  nlopt_set_initial_step(opt, step);
  nlopt_set_ftol_rel(opt, params.nm_ftol_rel);
  nlopt_set_xtol_abs1(opt, params.nm_xtol_abs);
  nlopt_set_maxeval(opt, std::max(max_evaluations, 1));
  if (max_time > 0.0) nlopt_set_maxtime(opt, max_time);
  if (state->feasibility_only) nlopt_set_stopval(opt, 0.0);
  double f_min = 0.0;
  nlopt_optimize(opt, x, &f_min);
  nlopt_destroy(opt);
}

}  // namespace

PrecisionGraspResult CalcPrecisionGrasp(const RobotModel& hand, const FunctionalMapping& mapping,
                                        const std::vector<ContactPoint>& human_contacts_W,
                                        const CollisionObject& object, const std::vector<OrientedPoint>& points_O,
                                        const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_O_centre,
                                        const PrecisionGraspParams& params) {
  if (!hand.hand()) throw InputError(hand.name() + ": precision grasp: expected a hand declaration, got none");
  const RobotHandDeclaration& decl = *hand.hand();
  PrecisionGraspResult result;
  MappedGrasp& grasp = result.grasp;
  grasp.kind = RobotGraspKind::kPrecision;
  grasp.functional = mapping;
  grasp.q = hand.MidPositions();
  auto infeasible = [&](const std::string& reason) {
    grasp.feasible = false;
    grasp.reason = reason;
    return result;
  };

  result.estimate = EstimateRobotContacts(hand, mapping, human_contacts_W, points_O, X_WO, params);
  const RobotContactEstimate& estimate = result.estimate;
  if (!estimate.failure.empty()) return infeasible(estimate.failure);
  // The mapping as played: the robot fingers the estimate dealt to each VF (physical order).
  for (std::size_t k = 0; k < grasp.functional.assignments.size(); ++k) {
    VirtualFingerAssignment& a = grasp.functional.assignments[k];
    if (a.palm) continue;
    std::vector<int> played;
    for (std::size_t i = 0; i < estimate.fingers.size(); ++i) {
      if (estimate.finger_vfs[i] == static_cast<int>(k)) played.push_back(estimate.fingers[i]);
    }
    std::vector<int> named = a.robot_fingers, sorted = played;
    std::sort(named.begin(), named.end());
    std::sort(sorted.begin(), sorted.end());
    if (!played.empty() && named != sorted) {
      auto names = [&](const std::vector<int>& fingers) {
        std::string out;
        for (int f : fingers) {
          if (!out.empty()) out += ", ";
          out += decl.fingers[static_cast<std::size_t>(f)].name;
        }
        return out;
      };
      std::string note = "VF ";
      note += std::to_string(k);
      note += " played by ";
      note += names(played);
      note += " (the mapping named ";
      note += names(a.robot_fingers);
      note += "): the robot fingers follow the human finger order";
      grasp.functional.notes.push_back(note);
      a.robot_fingers = played;
    }
  }
  if (estimate.fingers.size() < 2) return infeasible("a fingertip precision grasp needs at least 2 contact fingers");
  if (estimate.primary_count == 0 || estimate.primary_count >= static_cast<int>(estimate.fingers.size())) {
    return infeasible("a fingertip precision grasp needs the primary and another virtual finger");
  }

  // Kang §7.8.1: F_c from p_c0 (the primary VF's contact) and the others.
  Eigen::Vector3d p_c0 = Eigen::Vector3d::Zero();
  for (int i = 0; i < estimate.primary_count; ++i) p_c0 += estimate.p_W[static_cast<std::size_t>(i)];
  p_c0 /= estimate.primary_count;
  const std::vector<Eigen::Vector3d> p_ci(estimate.p_W.begin() + estimate.primary_count, estimate.p_W.end());
  try {
    const Eigen::Vector3d p_W_inside = X_WO * p_O_centre;
    result.contact_frame = CalcContactFrame(p_c0, p_ci, estimate.plane_normal_W, &p_W_inside);
  } catch (const InputError& e) {
    return infeasible(e.what());
  }

  // Kang §7.8.1, Fig. 77: the pivot frame at a fixed transform from F_c: its axes (x, y, z) =
  // (l, m, n), its origin d behind c along −n, d the mid posture's mean tip height over the palm.
  const HandGeometry geometry = CalcHandGeometry(hand);
  double d = 0.0;
  for (int f : estimate.fingers) d += geometry.p_PT[static_cast<std::size_t>(f)].z();
  d = std::max(d / static_cast<double>(estimate.fingers.size()), params.min_pivot_offset);
  Eigen::Isometry3d X_CP = Eigen::Isometry3d::Identity();
  X_CP.translation() = Eigen::Vector3d(0.0, 0.0, -d);
  result.X_WP_initial = result.contact_frame.X_WC() * X_CP;

  const RobotCollisionModel collision = RobotCollisionModel::Make(hand);
  const PrecisionOptimizer optimizer(hand, collision, object, X_WO, estimate, result.X_WP_initial, geometry.X_BP, params);

  // Kang §7.8.1 phase 1: from the initial pose, search its neighbourhood (Nelder–Mead on the
  // violation alone, stopping at the first kinematically feasible, collision-free pose).
  NmState state;
  state.optimizer = &optimizer;
  state.q_start = hand.MidPositions();
  const double step[6] = {params.nm_initial_translation, params.nm_initial_translation, params.nm_initial_translation,
                          params.nm_initial_rotation,    params.nm_initial_rotation,    params.nm_initial_rotation};
  double x[6] = {0, 0, 0, 0, 0, 0};
  const auto start = std::chrono::steady_clock::now();
  state.inner = false;
  state.feasibility_only = true;
  {
    const PoseEvaluation initial = optimizer.Evaluate(x, state.q_start, false);
    ++state.evaluations;
    state.best = initial;
    state.best_x.assign(x, x + 6);
  }
  if (state.best->violation > 0.0) RunNelderMead(&state, x, step, params, params.nm_max_evaluations / 2, params.nm_max_time / 2);
  if (state.best->violation == 0.0) {
    std::copy(state.best_x.begin(), state.best_x.end(), x);
    result.initial_compatibility = state.best->compatibility;
    // Kang §7.8.1 phase 2: Nelder–Mead on −C over the pose, the inner level in every evaluation.
    state.inner = true;
    state.feasibility_only = false;
    const PoseEvaluation found = *state.best;
    state.best = optimizer.Evaluate(x, found.q, true);
    ++state.evaluations;
    if (found.objective < state.best->objective) state.best = found;  // the inner level never loses
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int left = params.nm_max_evaluations - state.evaluations;
    const double time_left = params.nm_max_time > 0.0 ? std::max(params.nm_max_time - elapsed, 1e-3) : 0.0;
    if (left > 0) RunNelderMead(&state, x, step, params, left, time_left);
  }
  if (state.failed) throw InternalError("precision grasp: objective failed: " + state.error);
  result.evaluations = state.evaluations;
  grasp.iterations = state.evaluations;
  PBD_DEMAND(state.best.has_value());
  const PoseEvaluation& best = *state.best;
  grasp.X_WB = best.X_WB;
  grasp.q = best.q;
  result.compatibility = best.compatibility;

  // Unused fingers: of their lower, mid and upper postures the one farthest from the object.
  const Eigen::VectorXd lower = hand.LowerLimits();
  const Eigen::VectorXd upper = hand.UpperLimits();
  for (std::size_t f = 0; f < decl.fingers.size(); ++f) {
    if (std::find(estimate.fingers.begin(), estimate.fingers.end(), static_cast<int>(f)) != estimate.fingers.end()) continue;
    const RobotFinger& finger = decl.fingers[f];
    double best_clearance = -std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_q = grasp.q;
    for (double s : {0.0, 0.5, 1.0}) {
      Eigen::VectorXd q = grasp.q;
      for (int idx : finger.positions) q[idx] = lower[idx] + s * (upper[idx] - lower[idx]);
      const PosedRobotHand posed = collision.Pose(grasp.X_WB, q);
      double clearance = std::numeric_limits<double>::infinity();
      for (int link : finger.links) {
        const LinkCollisionShapes& shapes = posed.links[static_cast<std::size_t>(link)];
        clearance = std::min(clearance, CalcLinkObjectProximity(shapes, object, X_WO).distance);
        // The table counts as the object does (at the grasp; the search kept the others clear).
        if (params.support_z) clearance = std::min(clearance, CalcLinkSupportGap(shapes, *params.support_z));
      }
      if (clearance > best_clearance + 1e-9) {
        best_clearance = clearance;
        best_q = q;
      }
    }
    grasp.q = best_q;
  }

  // Contacts: the surface point nearest each fingertip pad — or, where the tip link's own shapes
  // (a flat jaw, a box pad) come nearer the object than the pad sphere does, the point where that
  // link meets the surface, with its normal: a parallel jaw touches a cylinder where its face is
  // tangent, not where its tip point is.
  const std::vector<Eigen::Isometry3d> X_WL = hand.CalcLinkPoses(grasp.q, grasp.X_WB);
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  const PosedRobotHand posed_contacts = collision.Pose(grasp.X_WB, grasp.q);
  std::string reason;
  for (std::size_t k = 0; k < estimate.fingers.size(); ++k) {
    const RobotFinger& f = decl.fingers[static_cast<std::size_t>(estimate.fingers[k])];
    const Eigen::Vector3d p_WT = X_WL[static_cast<std::size_t>(f.tip_link)] * f.p_LT;
    const SurfaceDistance sd = object.CalcPointDistance(X_OW * p_WT);
    RobotContact contact;
    contact.finger = estimate.fingers[k];
    contact.link = f.tip_link;
    contact.p_WC = X_WO * sd.p_OQ;
    contact.n_W = (X_WO.linear() * sd.n_O).normalized();
    contact.gap = sd.distance - f.tip_radius;
    const LinkCollisionShapes& tip_shapes = posed_contacts.links[static_cast<std::size_t>(f.tip_link)];
    if (!tip_shapes.polyhedra.empty()) {
      const LinkObjectProximity link = CalcLinkObjectProximity(tip_shapes, object, X_WO);
      if (!link.penetrating && link.distance < contact.gap - 1e-6) {
        contact.p_WC = link.p_W_object;
        contact.n_W = link.n_W.normalized();
        contact.gap = link.distance;
      }
    }
    grasp.contacts.push_back(contact);
    const double error = (p_WT - optimizer.targets()[k]).norm();
    if (reason.empty() && error > params.contact_tolerance) {
      reason = "fingertip of '" + f.name + "' cannot reach its contact point (" + FormatMillimetres(error) + " away)";
    }
    if (reason.empty() && std::abs(contact.gap) > params.contact_tolerance) {
      reason = "fingertip of '" + f.name + "' is " + FormatMillimetres(std::abs(contact.gap)) + " from the object surface";
    }
  }
  // Penetration of every link (tips: beyond the allowance).
  const PosedRobotHand posed = collision.Pose(grasp.X_WB, grasp.q);
  for (std::size_t link = 0; link < hand.links().size(); ++link) {
    const LinkCollisionShapes& shapes = posed.links[link];
    if (shapes.segments.empty() && shapes.polyhedra.empty()) continue;
    const LinkObjectProximity prox = CalcLinkObjectProximity(shapes, object, X_WO);
    const double depth = prox.penetrating ? std::max(-prox.distance, 0.0) : std::max(0.0, -prox.distance);
    grasp.max_penetration = std::max(grasp.max_penetration, depth);
    bool tip = false;
    for (int f : estimate.fingers) tip = tip || decl.fingers[static_cast<std::size_t>(f)].tip_link == static_cast<int>(link);
    const double allowed = tip ? params.tip_link_allowance : 0.0;
    if (reason.empty() && (depth > allowed || (!tip && prox.penetrating))) {
      reason = "link '" + hand.links()[link].name + "' penetrates the object (" + FormatMillimetres(depth) + ")";
    }
  }
  // Clear of the scene at the grasp and at the object's other poses, the hand fixed on the object.
  for (const ScenePose& scene : MakeScenePoses(params, X_WO)) {
    if (!reason.empty()) break;
    if (!params.support_z && scene.obstacles->empty()) continue;
    const PosedRobotHand at = collision.Pose(scene.move * grasp.X_WB, grasp.q);
    for (std::size_t link = 0; link < hand.links().size() && reason.empty(); ++link) {
      const std::string& name = hand.links()[link].name;
      const double gap = params.support_z ? CalcLinkSupportGap(at.links[link], *params.support_z) : 0.0;
      if (gap < 0.0) reason = "link '" + name + "' is " + FormatMillimetres(-gap) + " under the table at the " + scene.where;
      for (const PrecisionGraspParams::Obstacle& o : *scene.obstacles) {
        const LinkObjectProximity prox = CalcLinkObjectProximity(at.links[link], *o.object, o.X_WO);
        if (reason.empty() && (prox.penetrating || prox.distance < 0.0)) {
          reason = "link '" + name + "' meets object '" + o.name + "' at the " + scene.where;
        }
      }
    }
  }
  if (reason.empty() && !hand.WithinLimits(grasp.q)) reason = "joint limits exceeded";
  if (reason.empty()) {
    const std::vector<std::pair<int, int>> pairs = FindFingerCollisions(posed);
    if (!pairs.empty()) {
      reason = "links '" + hand.links()[static_cast<std::size_t>(pairs.front().first)].name + "' and '" +
               hand.links()[static_cast<std::size_t>(pairs.front().second)].name + "' of two fingers collide";
    }
  }
  const Eigen::Vector3d p_W_centre = X_WO * p_O_centre;
  grasp.quality = CalcRobotGraspQuality(hand, grasp, p_W_centre, CalcObjectRadius(object.mesh(), p_O_centre),
                                        params.quality);
  grasp.feasible = reason.empty();
  grasp.reason = reason;
  return result;
}

}  // namespace pbd

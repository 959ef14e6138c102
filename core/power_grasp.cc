#include "core/power_grasp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace pbd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Deg(double rad) { return FormatNumber(std::round(RadToDeg(rad) * 10) / 10) + "°"; }

// Rigid motion about point p: X ← T(p) R T(−p) X.
Eigen::Isometry3d RotateAbout(const Eigen::Isometry3d& X, const Eigen::Vector3d& p,
                              const Eigen::Matrix3d& R) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  M.linear() = R;
  M.translation() = p - R * p;
  return M * X;
}

Eigen::Isometry3d Translate(const Eigen::Isometry3d& X, const Eigen::Vector3d& t) {
  Eigen::Isometry3d Y = X;
  Y.translation() += t;
  return Y;
}

// A finger stopped by the table this far from the object (m) did not reach it.
constexpr double kTableBlockedDistance = 0.01;

// State of the planner shared by the phases.
class Planner {
 public:
  Planner(const RobotCollisionModel& cm, const FunctionalMapping& mapping, const PowerGraspObject& object,
          const PowerGraspParams& params)
      : cm_(cm),
        model_(cm.model()),
        hand_(*cm.model().hand()),
        mapping_(mapping),
        object_(object),
        params_(params) {
    points_W_.reserve(object.points->size());
    for (const OrientedPoint& p : *object.points) {
      OrientedPoint w = p;
      w.p_OP = object.X_WO * p.p_OP;
      w.n_O = object.X_WO.linear() * p.n_O;
      points_W_.push_back(w);
    }
    for (std::size_t l = 0; l < cm.links().size(); ++l) {
      const LinkCollisionShapes& s = cm.links()[l];
      if (s.segments.empty() && s.polyhedra.empty()) continue;
      shaped_links_.push_back(static_cast<int>(l));
      if (s.role == RobotLinkRole::kPalm) palm_links_.push_back(static_cast<int>(l));
    }
  }

  MappedGrasp Run(const PowerGraspCue& cue);
  /// Fingers whose wrapping the table stopped while they were still farther than
  /// kTableBlockedDistance from the object (the last Run).
  int table_blocked_fingers() const { return table_blocked_fingers_; }
  /// The last Run's grasp ended with a link under the table.
  bool under_table() const { return under_table_; }

 private:
  void PoseHand() { posed_ = cm_.Pose(X_WB_, q_); }
  Eigen::Isometry3d PivotPose() const {
    return posed_.X_WL[static_cast<std::size_t>(hand_.pivot_link)] * hand_.X_LP;
  }
  LinkObjectProximity Proximity(int link) {
    return CalcLinkObjectProximity(posed_.links[static_cast<std::size_t>(link)], *object_.collision,
                                   object_.X_WO, points_W_);
  }
  // The link's clearance above the support plane (m; +inf without one).
  double SupportGap(int link) const {
    if (!object_.support_z) return kInf;
    return CalcLinkSupportGap(posed_.links[static_cast<std::size_t>(link)], *object_.support_z);
  }
  const std::string& LinkName(int link) const { return model_.links()[static_cast<std::size_t>(link)].name; }
  // The palm links plus the finger links no flexing joint moves (e.g. finger bases on spread
  // joints): what the approach and adjustment phases treat as the palm.
  void FindPalmLikeLinks() {
    palm_like_ = palm_links_;
    for (int l : shaped_links_) {
      if (cm_.links()[static_cast<std::size_t>(l)].role != RobotLinkRole::kFinger) continue;
      bool flexed = false;
      for (int k : model_.CalcPathFromRoot(l)) {
        const int j = model_.links()[static_cast<std::size_t>(k)].parent_joint;
        if (j < 0) continue;
        const RobotJoint& joint = model_.joints()[static_cast<std::size_t>(j)];
        const int source = joint.mimic ? joint.mimic->source_joint : j;
        const int pos = model_.joints()[static_cast<std::size_t>(source)].position_index;
        if (pos >= 0 && closing_[static_cast<std::size_t>(pos)] != 0) flexed = true;
      }
      if (!flexed) palm_like_.push_back(l);
    }
    std::sort(palm_like_.begin(), palm_like_.end());
  }
  bool IsPalmLike(int link) const { return std::binary_search(palm_like_.begin(), palm_like_.end(), link); }
  // Kang §7.7.3 Fig. 75: d = −Σ_{n_j·r_j>0} ω_j r_j, r_j = p − q_j (from q_j to p), ω_j = |r_j|⁻².
  Eigen::Vector3d CalcAttraction(const Eigen::Vector3d& p) const {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const OrientedPoint& q : points_W_) {
      const Eigen::Vector3d r = p - q.p_OP;
      const double r2 = r.squaredNorm();
      if (r2 <= 1e-18 || q.n_O.dot(r) <= 0) continue;
      d -= r / r2;
    }
    return d;
  }
  // Repels the (rigid) hand along the normals of the surfaces it penetrates until free (§7.7.2).
  bool Repulse(std::string* blocker);
  bool Align(const PowerGraspCue& cue, std::string* reason);
  static constexpr int kFailed = 0, kPalmTouched = 1, kCradled = 2;
  int Approach(std::string* reason);
  void Adjust();
  void Wrap();
  MappedGrasp Finish(MappedGrasp grasp);

  const RobotCollisionModel& cm_;
  const RobotModel& model_;
  const RobotHandDeclaration& hand_;
  const FunctionalMapping& mapping_;
  const PowerGraspObject& object_;
  const PowerGraspParams& params_;
  std::vector<OrientedPoint> points_W_;
  std::vector<int> shaped_links_, palm_links_, palm_like_;
  Eigen::Isometry3d X_WB_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_;
  std::vector<int> closing_;
  PosedRobotHand posed_;
  int iterations_ = 0;
  int table_blocked_fingers_ = 0;
  bool under_table_ = false;
};

bool Planner::Repulse(std::string* blocker) {
  for (int it = 0; it <= params_.max_repulsion_steps; ++it) {
    Eigen::Vector3d push = Eigen::Vector3d::Zero();
    double deepest = 0;
    int deepest_link = -1;
    for (int l : shaped_links_) {
      const LinkObjectProximity p = Proximity(l);
      if (p.distance >= 0 && !p.penetrating) continue;
      push += p.n_W;
      if (-p.distance >= deepest) {
        deepest = -p.distance;
        deepest_link = l;
      }
    }
    if (deepest_link < 0) return true;
    if (it == params_.max_repulsion_steps || push.norm() < 1e-12) {
      *blocker = LinkName(deepest_link);
      return false;
    }
    ++iterations_;
    // Kang §7.7.2: translate (orientation kept) along the contacting surfaces' normals.
    X_WB_ = Translate(X_WB_, std::max(params_.step, deepest + params_.target_gap) * push.normalized());
    PoseHand();
  }
  return false;
}

// Kang §7.7.2: the pivot frame's z (pointing away from the palm, towards what the palm will touch)
// is turned onto the human approach vector, the translation of ΔT = T_g T_{g−k}⁻¹ taken about the
// hand's own position (p_g − p_{g−k}), by the minimal rotation about the pivot point, in steps.
bool Planner::Align(const PowerGraspCue& cue, std::string* reason) {
  std::string blocker;
  if (!Repulse(&blocker)) {
    *reason = "no collision-free start: link '" + blocker + "' still penetrates the object after repulsion";
    return false;
  }
  const Eigen::Vector3d v = cue.X_WH_grasp.translation() - cue.X_WH_before.translation();
  if (v.norm() < 1e-9) return true;  // the hand did not move: keep its orientation
  const Eigen::Vector3d z = PivotPose().linear().col(2);
  const Eigen::Quaterniond full = Eigen::Quaterniond::FromTwoVectors(z, v.normalized());
  const double angle = Eigen::AngleAxisd(full).angle();
  const int steps = std::max(1, static_cast<int>(std::ceil(angle / params_.rotation_step)));
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond done = identity;
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Quaterniond target = identity.slerp(static_cast<double>(i) / steps, full);
    const Eigen::Matrix3d R = (target * done.inverse()).toRotationMatrix();
    done = target;
    X_WB_ = RotateAbout(X_WB_, PivotPose().translation(), R);
    PoseHand();
    ++iterations_;
    if (!Repulse(&blocker)) {
      *reason = "no collision-free approach alignment: link '" + blocker +
                "' still penetrates the object at " + Deg(angle * i / steps) + " of " + Deg(angle);
      return false;
    }
  }
  return true;
}

// Kang §7.7.3 approach phase: M = δ d/|d| until the palm touches, advanced conservatively (never
// further than the nearest link's gap) so that nothing penetrates. An extended finger link that
// touches first repels the motion (its component into the contact normal is removed, §7.7.2's
// repulsion), so the hand slides along it; when it can slide no further, the object is cradled by
// the open fingers if two touching links oppose (then wrapping follows), else no palm grasp exists.
int Planner::Approach(std::string* reason) {
  double travel = 0;
  for (int it = 0;
       it < 4 * params_.max_repulsion_steps + static_cast<int>(params_.max_approach_distance / params_.step);
       ++it) {
    double palm_gap = kInf, free_gap = kInf;
    std::vector<std::pair<int, Eigen::Vector3d>> touching;  // flexing finger links and normals
    for (int l : shaped_links_) {
      const LinkObjectProximity p = Proximity(l);
      if (IsPalmLike(l)) palm_gap = std::min(palm_gap, p.distance);
      if (!IsPalmLike(l) && p.distance <= params_.touch_gap) {
        touching.emplace_back(l, p.n_W);
      } else {
        free_gap = std::min(free_gap, p.distance);
      }
    }
    if (palm_gap <= params_.touch_gap) return kPalmTouched;
    if (travel >= params_.max_approach_distance) {
      *reason = "palm never reached the object within " + FormatMillimetres(params_.max_approach_distance) + " of approach";
      return kFailed;
    }
    const Eigen::Vector3d d = CalcAttraction(PivotPose().translation());
    if (d.norm() < 1e-12) {
      *reason = "palm never reached the object: no object surface faces the pivot point";
      return kFailed;
    }
    Eigen::Vector3d M = d.normalized();
    for (int pass = 0; pass < 3; ++pass)
      for (const auto& [l, n] : touching)
        if (M.dot(n) < 0) M -= M.dot(n) * n;
    const auto stalled = [&]() {
      for (std::size_t i = 0; i < touching.size(); ++i)
        for (std::size_t j = i + 1; j < touching.size(); ++j)
          if (touching[i].second.dot(touching[j].second) < std::cos(params_.opposing_angle)) return kCradled;
      *reason = "finger link '" + LinkName(touching.front().first) +
                "' touched the object before the palm (the object does not fit the open hand)";
      return kFailed;
    };
    if (!touching.empty() && M.norm() < 0.1) return stalled();
    const double s = std::min(params_.step, free_gap - params_.target_gap);
    const Eigen::Isometry3d before = X_WB_;
    X_WB_ = Translate(X_WB_, s * M);
    ++iterations_;
    PoseHand();
    bool sank = false;  // a sliding link must not sink below the target gap
    for (const auto& tl : touching) sank = sank || Proximity(tl.first).distance < 0.5 * params_.target_gap;
    if (sank) {
      X_WB_ = before;
      PoseHand();
      return stalled();
    }
    travel += s * M.norm();
  }
  *reason = "palm never reached the object: the approach stalled";
  return kFailed;
}

// Kang §7.7.3 adjustment phase: rotation about the pivot by Q̂, Q = Σ_{q_j ∈ P} Q_j,
// Q_j = [cos ½θ_j, (m_j/|r_j|) sin ½θ_j], θ_j = δ/|r_j| (capped at rotation_step), m_j = −r_j × n_j; with
// the translation δ(d̂ + n̂_c): the object's pull d̂ on the pivot and the contacts' push n̂_c.
void Planner::Adjust() {
  // The rotation step is halved whenever the rotation reverses (the hand rocks on the object), the
  // translation step whenever the translation reverses (the pivot crosses the contact patch).
  double step = params_.step, step_t = params_.step;
  Eigen::Vector3d previous_axis = Eigen::Vector3d::Zero(), previous_t = Eigen::Vector3d::Zero();
  const double min_step = params_.step / 64;
  for (int it = 0; it < params_.max_adjustment_steps && (step >= min_step || step_t >= min_step); ++it) {
    const Eigen::Vector3d p = PivotPose().translation();
    Eigen::Vector4d Q = Eigen::Vector4d::Zero();  // (w, x, y, z)
    Eigen::Vector3d push = Eigen::Vector3d::Zero();
    int contacts = 0;
    for (int l : palm_like_) {
      for (const IncludedPoint& ip :
           FindIncludedPoints(posed_.links[static_cast<std::size_t>(l)], points_W_, params_.touch_gap)) {
        const OrientedPoint& q = points_W_[static_cast<std::size_t>(ip.index)];
        const Eigen::Vector3d r = p - q.p_OP;
        push += q.n_O;
        ++contacts;
        if (r.norm() < 1e-9) {
          Q[0] += 1;
          continue;
        }
        // m_j / |r_j|: the axis scaled by sin∠(r_j, n_j), dimensionless (m_j itself is in metres).
        const Eigen::Vector3d m = -r.cross(q.n_O) / r.norm();
        const double theta = std::min(step / r.norm(), params_.rotation_step);
        Q[0] += std::cos(0.5 * theta);
        Q.tail<3>() += m * std::sin(0.5 * theta);
      }
    }
    if (contacts == 0) return;
    Eigen::Quaterniond Qh = Eigen::Quaterniond(Q[0], Q[1], Q[2], Q[3]).normalized();
    const Eigen::AngleAxisd aa(Qh);
    const double angle = aa.angle();
    if (angle > 1e-12 && aa.axis().dot(previous_axis) < 0) {
      step *= 0.5;
      Qh = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * angle, aa.axis()));
    }
    if (angle > 1e-12) previous_axis = aa.axis();
    if (step < min_step) Qh = Eigen::Quaterniond::Identity();
    const Eigen::Vector3d d = CalcAttraction(p);
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    if (d.norm() > 1e-12) t += d.normalized();
    if (push.norm() > 1e-12) t += push.normalized();
    if (t.dot(previous_t) < 0) step_t *= 0.5;
    previous_t = t;
    t *= step_t < min_step ? 0.0 : step_t;
    if (angle < params_.adjustment_converged_angle && t.norm() < 0.05 * params_.step) return;
    ++iterations_;
    const Eigen::Isometry3d before = X_WB_;
    X_WB_ = Translate(RotateAbout(X_WB_, p, Qh.toRotationMatrix()), t);
    PoseHand();
    std::string blocker;
    std::string reason;
    if (!Repulse(&blocker) || Approach(&reason) == kFailed) {  // keep touching, never penetrating
      X_WB_ = before;
      PoseHand();
      return;
    }
  }
}

// Kang §7.7.3 wrapping phase: for each finger playing a VF, flex its joints from proximal to distal
// until the joint's link touches (gap ≤ touch_gap), by conservative advancement (a step no larger
// than the moved links' smallest gap over their largest lever arm), never penetrating; a joint that
// reaches its limit first stays there; a step into another finger (§7.6) is undone and ends it.
void Planner::Wrap() {
  std::vector<int> fingers;
  for (const VirtualFingerAssignment& a : mapping_.assignments)
    for (int f : a.robot_fingers) fingers.push_back(f);
  std::sort(fingers.begin(), fingers.end());
  fingers.erase(std::unique(fingers.begin(), fingers.end()), fingers.end());
  const Eigen::VectorXd lower = model_.LowerLimits(), upper = model_.UpperLimits();
  table_blocked_fingers_ = 0;
  for (int f : fingers) {
    const RobotFinger& finger = hand_.fingers[static_cast<std::size_t>(f)];
    bool table_blocked = false;
    for (int pos : finger.positions) {
      const int sign = closing_[static_cast<std::size_t>(pos)];
      if (sign == 0) continue;
      const int joint = model_.position_joints()[static_cast<std::size_t>(pos)];
      const RobotJoint& J = model_.joints()[static_cast<std::size_t>(joint)];
      // The links this joint moves: finger links below its child (or a mimic follower's child).
      // Every finger link it moves (a mimic follower may move another finger: a gripper's jaws).
      std::vector<int> moved;
      const int own_link = J.child_link;
      std::vector<int> finger_links;
      for (const RobotFinger& any : hand_.fingers)
        finger_links.insert(finger_links.end(), any.links.begin(), any.links.end());
      for (int l : finger_links) {
        const std::vector<int> path = model_.CalcPathFromRoot(l);
        bool below = std::find(path.begin(), path.end(), own_link) != path.end();
        for (std::size_t j = 0; j < model_.joints().size() && !below; ++j) {
          const RobotJoint& mj = model_.joints()[j];
          if (mj.mimic && mj.mimic->source_joint == joint)
            below = std::find(path.begin(), path.end(), mj.child_link) != path.end();
        }
        const LinkCollisionShapes& s = cm_.links()[static_cast<std::size_t>(l)];
        if (below && !(s.segments.empty() && s.polyhedra.empty())) moved.push_back(l);
      }
      if (moved.empty()) continue;
      double mimic_gain = 1;
      for (const RobotJoint& mj : model_.joints())
        if (mj.mimic && mj.mimic->source_joint == joint) mimic_gain += std::abs(mj.mimic->multiplier);
      const double limit = sign > 0 ? upper[pos] : lower[pos];
      for (int it = 0; it < params_.max_wrap_steps_per_joint; ++it) {
        const double remaining = std::abs(limit - q_[pos]);
        if (remaining <= 1e-12) break;
        double min_gap = kInf, own_gap = kInf, object_gap = kInf, table_gap = kInf;
        for (int l : moved) {
          const double to_object = Proximity(l).distance, to_table = SupportGap(l);
          const double g = std::min(to_object, to_table);
          min_gap = std::min(min_gap, g);
          object_gap = std::min(object_gap, to_object);
          table_gap = std::min(table_gap, to_table);
          if (l == own_link) own_gap = g;
        }
        if (own_gap <= params_.touch_gap || min_gap <= params_.touch_gap) {  // touched
          table_blocked = table_blocked || (table_gap <= params_.touch_gap && object_gap > kTableBlockedDistance);
          break;
        }
        // Lever: the largest distance of the moved shapes from the joint axis (revolute).
        const Eigen::Isometry3d X_WJ = posed_.X_WL[static_cast<std::size_t>(J.parent_link)] * J.X_PJ;
        const Eigen::Vector3d o = X_WJ.translation(), a = X_WJ.linear() * J.axis_J;
        double lever = 1.0;
        if (J.type == RobotJointType::kRevolute) {
          lever = 1e-6;
          for (int l : moved) {
            const LinkCollisionShapes& s = posed_.links[static_cast<std::size_t>(l)];
            for (const FingerSegment& seg : s.segments)
              for (const auto& [c, r] :
                   {std::make_pair(seg.p_A, seg.radius_a), std::make_pair(seg.p_B, seg.radius_b)})
                lever = std::max(lever, ((c - o) - (c - o).dot(a) * a).norm() + r);
            for (const ConvexPolyhedron& poly : s.polyhedra)
              for (const Eigen::Vector3d& c : poly.vertices)
                lever = std::max(lever, ((c - o) - (c - o).dot(a) * a).norm());
          }
        }
        lever *= mimic_gain;
        const double max_step =
            J.type == RobotJointType::kRevolute ? params_.wrap_max_angle_step : params_.wrap_max_slide_step;
        const double s = std::min({max_step, (min_gap - params_.target_gap) / lever, remaining});
        if (s <= 1e-9) break;
        const double previous = q_[pos];
        q_[pos] += sign * s;
        if (std::abs(limit - q_[pos]) < 1e-12) q_[pos] = limit;
        ++iterations_;
        PoseHand();
        bool hit = false;
        for (int l : moved) hit = hit || CheckFingerLinkCollides(posed_, l);
        if (hit) {
          q_[pos] = previous;
          PoseHand();
          break;
        }
      }
    }
    if (table_blocked) ++table_blocked_fingers_;
  }
}

MappedGrasp Planner::Finish(MappedGrasp grasp) {
  grasp.X_WB = X_WB_;
  grasp.q = q_;
  PoseHand();
  double max_pen = 0;
  int deepest = -1;
  for (int l : shaped_links_) {
    const LinkObjectProximity p = Proximity(l);
    if (-p.distance > max_pen || (p.penetrating && deepest < 0)) {
      max_pen = std::max(max_pen, -p.distance);
      deepest = l;
    }
    const LinkCollisionShapes& s = posed_.links[static_cast<std::size_t>(l)];
    const auto duplicate = [&](const Eigen::Vector3d& x) {  // one contact per spot (adjacent links)
      for (const RobotContact& c : grasp.contacts)
        if ((c.p_WC - x).norm() < params_.contact_tolerance) return true;
      return false;
    };
    if (s.role == RobotLinkRole::kFinger && p.distance <= params_.contact_tolerance) {
      // A link lying along a face touches along a line: report the line's two ends (the first and
      // last of four pieces of each segment within contact_tolerance), else the nearest point.
      std::vector<LinkObjectProximity> along;
      for (const FingerSegment& seg : s.segments) {
        constexpr int kPieces = 4;
        for (int k = 0; k < kPieces; ++k) {
          LinkCollisionShapes piece;
          piece.link = l;
          FingerSegment sub = seg;
          const double t0 = static_cast<double>(k) / kPieces, t1 = static_cast<double>(k + 1) / kPieces;
          sub.p_A = seg.p_A + t0 * (seg.p_B - seg.p_A);
          sub.p_B = seg.p_A + t1 * (seg.p_B - seg.p_A);
          sub.radius_a = seg.radius_a + t0 * (seg.radius_b - seg.radius_a);
          sub.radius_b = seg.radius_a + t1 * (seg.radius_b - seg.radius_a);
          piece.segments.push_back(sub);
          const LinkObjectProximity pp = CalcLinkObjectProximity(piece, *object_.collision, object_.X_WO);
          if (pp.distance <= params_.contact_tolerance) along.push_back(pp);
        }
      }
      // A line contact: its ends apart by at least 4 × contact_tolerance on one flat face (normals
      // within 5°); a curved surface touches at the nearest point only.
      // A polyhedron (a box jaw) flush with a face: its corners within contact_tolerance.
      for (const ConvexPolyhedron& poly : s.polyhedra) {
        for (const Eigen::Vector3d& v : poly.vertices) {
          const SurfaceDistance sd = object_.collision->CalcPointDistance(object_.X_WO.inverse() * v);
          if (sd.penetrating || sd.distance > params_.contact_tolerance) continue;
          LinkObjectProximity pp;
          pp.link = l;
          pp.distance = sd.distance;
          pp.p_W_object = object_.X_WO * sd.p_OQ;
          pp.p_W_link = v;
          pp.n_W = object_.X_WO.linear() * sd.n_O;
          along.push_back(pp);
        }
      }
      std::vector<LinkObjectProximity> chosen = {p};
      if (along.size() >= 2 && !s.polyhedra.empty()) chosen = along;
      if (along.size() >= 2 && s.polyhedra.empty() &&
          (along.front().p_W_object - along.back().p_W_object).norm() >= 4 * params_.contact_tolerance &&
          along.front().n_W.dot(along.back().n_W) > std::cos(DegToRad(5.0)))
        chosen = {along.front(), along.back()};
      for (const LinkObjectProximity& cp : chosen) {
        if (duplicate(cp.p_W_object)) continue;
        RobotContact c;
        c.finger = s.finger;
        c.link = l;
        c.p_WC = cp.p_W_object;
        c.n_W = cp.n_W;
        c.gap = cp.distance;
        grasp.contacts.push_back(c);
      }
    }
    if (s.role == RobotLinkRole::kPalm && p.distance <= params_.contact_tolerance) {
      // Up to four spread palm contacts: the nearest point, then farthest-point picks among the
      // object points within contact_tolerance of the palm.
      const std::vector<IncludedPoint> inc = FindIncludedPoints(s, points_W_, params_.contact_tolerance);
      std::vector<RobotContact> picked;
      RobotContact first;
      first.link = l;
      first.p_WC = p.p_W_object;
      first.n_W = p.n_W;
      first.gap = p.distance;
      picked.push_back(first);
      while (picked.size() < 4 && !inc.empty()) {
        double best = 0;
        int best_j = -1;
        for (std::size_t j = 0; j < inc.size(); ++j) {
          double dmin = kInf;
          for (const RobotContact& c : picked)
            dmin = std::min(dmin, (points_W_[static_cast<std::size_t>(inc[j].index)].p_OP - c.p_WC).norm());
          if (dmin > best) {
            best = dmin;
            best_j = static_cast<int>(j);
          }
        }
        if (best_j < 0 || best < 2 * params_.contact_tolerance) break;
        const OrientedPoint& op =
            points_W_[static_cast<std::size_t>(inc[static_cast<std::size_t>(best_j)].index)];
        RobotContact c;
        c.link = l;
        c.p_WC = op.p_OP;
        c.n_W = op.n_O;
        c.gap = std::max(inc[static_cast<std::size_t>(best_j)].distance, p.distance);
        picked.push_back(c);
      }
      grasp.contacts.insert(grasp.contacts.end(), picked.begin(), picked.end());
    }
  }
  grasp.max_penetration = max_pen;
  grasp.iterations = iterations_;
  // Quality about the object's bounds centre (core/grasp_quality).
  const MeshBounds& b = object_.collision->bounds();
  const Eigen::Vector3d centre_O = 0.5 * (b.min + b.max);
  if (!grasp.contacts.empty())
    grasp.quality =
        CalcRobotGraspQuality(model_, grasp, object_.X_WO * centre_O,
                              CalcObjectRadius(object_.collision->mesh(), centre_O), params_.quality);
  if (max_pen > params_.penetration_tolerance) {
    grasp.feasible = false;
    grasp.reason = "link '" + LinkName(deepest) + "' penetrates the object by " + FormatMillimetres(max_pen);
    return grasp;
  }
  // The table: the approach and adjustment do not know it (only the wrapping stops at it), so a
  // link the approach left under it makes the grasp infeasible.
  for (int l : shaped_links_) {
    const double gap = SupportGap(l);
    if (gap < -params_.penetration_tolerance) {
      grasp.feasible = false;
      grasp.reason = "link '" + LinkName(l) + "' is " + FormatMillimetres(-gap) + " under the table";
      under_table_ = true;
      return grasp;
    }
  }
  if (!model_.WithinLimits(q_)) {
    grasp.feasible = false;
    grasp.reason = "joint limits violated";
    return grasp;
  }
  bool opposing = false;
  const double cos_opp = std::cos(params_.opposing_angle);
  for (std::size_t i = 0; i < grasp.contacts.size() && !opposing; ++i)
    for (std::size_t j = i + 1; j < grasp.contacts.size() && !opposing; ++j)
      opposing = grasp.contacts[i].link != grasp.contacts[j].link &&
                 grasp.contacts[i].n_W.dot(grasp.contacts[j].n_W) < cos_opp;
  if (!opposing) {
    grasp.feasible = false;
    grasp.reason = "fewer than 2 opposing contacts (" + std::to_string(grasp.contacts.size()) + " contacts)";
    return grasp;
  }
  if (!grasp.quality.force_closure) {
    grasp.feasible = false;
    grasp.reason = "no force closure (Ferrari-Canny epsilon = 0)";
    return grasp;
  }
  grasp.feasible = true;
  return grasp;
}

MappedGrasp Planner::Run(const PowerGraspCue& cue) {
  MappedGrasp grasp;
  grasp.kind = RobotGraspKind::kPower;
  grasp.functional = mapping_;
  under_table_ = false;
  q_ = CalcExtendedPosture(model_, &closing_);
  FindPalmLikeLinks();
  X_WB_ = cue.X_WH_grasp * cue.X_HB;  // Kang §7.5: fixed pose relative to the human hand
  PoseHand();
  std::string reason;
  const auto fail = [&](const std::string& why) {
    grasp.feasible = false;
    grasp.reason = why;
    grasp.X_WB = X_WB_;
    grasp.q = q_;
    grasp.iterations = iterations_;
    return grasp;
  };
  if (!Align(cue, &reason)) return fail(reason);
  if (Approach(&reason) == kFailed) return fail(reason);
  Adjust();
  Wrap();
  return Finish(grasp);
}

void CheckPowerParam(bool ok, const std::string& what, double value) {
  if (!ok)
    throw InputError("power grasp: " + what + ": expected a finite value > 0, got " + FormatNumber(value));
}

}  // namespace

// Kang §7.7.3 "full extension": from the reference posture (every joint at 0, clamped into its
// limits), a finger joint whose fingertip velocity lies mostly along the pivot's y is a spread
// joint (kept at the reference); any other flexes, closing in the direction whose fingertip
// velocity has a positive component along g = s x̂ + ẑ (pivot frame; s = +1 for a primary finger,
// −1 for a secondary one: primaries close towards the secondaries and all curl away from the palm),
// and starts at the opposite ("open") limit.
Eigen::VectorXd CalcExtendedPosture(const RobotModel& model, std::vector<int>* closing) {
  PBD_DEMAND(model.hand().has_value());
  const RobotHandDeclaration& hand = *model.hand();
  const Eigen::VectorXd lower = model.LowerLimits(), upper = model.UpperLimits();
  const Eigen::VectorXd q_ref = Eigen::VectorXd::Zero(model.num_positions()).cwiseMax(lower).cwiseMin(upper);
  Eigen::VectorXd q = q_ref;
  std::vector<int> sign(static_cast<std::size_t>(model.num_positions()), 0);
  const std::vector<Eigen::Isometry3d> X_BL = model.CalcLinkPoses(q_ref);
  const Eigen::Matrix3d R_PB =
      (X_BL[static_cast<std::size_t>(hand.pivot_link)] * hand.X_LP).linear().transpose();
  for (const RobotFinger& f : hand.fingers) {
    const Eigen::Vector3d g(f.role == RobotFingerRole::kPrimary ? 1.0 : -1.0, 0.0, 1.0);
    const Eigen::Vector3d tip = X_BL[static_cast<std::size_t>(f.tip_link)] * f.p_LT;
    for (int pos : f.positions) {
      if (sign[static_cast<std::size_t>(pos)] != 0)
        continue;  // shared (mimic) positions: first finger decides
      const double h = 1e-4 * std::max(1.0, upper[pos] - lower[pos]);
      Eigen::VectorXd q_h = q_ref;
      const bool up = q_ref[pos] + h <= upper[pos];
      q_h[pos] += up ? h : -h;
      const Eigen::Vector3d v =
          R_PB * (model.CalcLinkPoses(q_h)[static_cast<std::size_t>(f.tip_link)] * f.p_LT - tip) *
          (up ? 1.0 : -1.0);
      const double in_plane = std::hypot(v.x(), v.z());
      if (in_plane < 1e-12 || std::abs(v.y()) >= in_plane) continue;  // a spread joint
      const int s = v.dot(g) >= 0 ? 1 : -1;
      sign[static_cast<std::size_t>(pos)] = s;
      q[pos] = s > 0 ? lower[pos] : upper[pos];
    }
  }
  if (closing) *closing = sign;
  return q;
}

MappedGrasp CalcPowerGrasp(const RobotCollisionModel& collision_model, const FunctionalMapping& mapping,
                           const PowerGraspObject& object, const PowerGraspCue& cue,
                           const PowerGraspParams& params) {
  if (object.collision == nullptr)
    throw InputError("power grasp: object: expected a collision model, got none");
  if (object.points == nullptr || object.points->empty())
    throw InputError("power grasp: object: expected oriented surface points, got none");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  CheckPowerParam(positive(params.step), "step", params.step);
  CheckPowerParam(positive(params.rotation_step), "rotation_step", params.rotation_step);
  CheckPowerParam(positive(params.touch_gap), "touch_gap", params.touch_gap);
  CheckPowerParam(positive(params.target_gap) && params.target_gap < params.touch_gap, "target_gap (< touch_gap)",
             params.target_gap);
  CheckPowerParam(positive(params.contact_tolerance), "contact_tolerance", params.contact_tolerance);
  CheckPowerParam(positive(params.max_approach_distance), "max_approach_distance", params.max_approach_distance);
  CheckPowerParam(positive(params.wrap_max_angle_step), "wrap_max_angle_step", params.wrap_max_angle_step);
  CheckPowerParam(positive(params.wrap_max_slide_step), "wrap_max_slide_step", params.wrap_max_slide_step);
  for (const auto& [name, value] :
       {std::make_pair("max_repulsion_steps", params.max_repulsion_steps),
        std::make_pair("max_adjustment_steps", params.max_adjustment_steps),
        std::make_pair("max_wrap_steps_per_joint", params.max_wrap_steps_per_joint)})
    if (value < 0)
      throw InputError(std::string("power grasp: ") + name + ": expected a count >= 0, got " +
                       std::to_string(value));
  PBD_DEMAND(collision_model.model().hand().has_value());
  Planner planner(collision_model, mapping, object, params);
  MappedGrasp grasp = planner.Run(cue);
  // Our addition (docs/translator.md "The power grasp and the table"): §7.7.2 turns the palm's
  // normal to the approach, and an approach that came down towards the table can leave a link
  // under it or fingers that meet it before the object. Then the alignment is tried again with
  // the approach's downward part halved, and level; the feasible grasp with the fewest such
  // fingers serves (ties: the larger ε), the first one if none is feasible.
  const Eigen::Vector3d v = cue.X_WH_grasp.translation() - cue.X_WH_before.translation();
  int best_blocked = planner.table_blocked_fingers();
  const bool table_trouble = best_blocked > 0 || planner.under_table();
  if (!table_trouble || !object.support_z || !(v.z() < 0.0)) return grasp;
  for (double keep : {0.5, 0.0}) {
    Eigen::Vector3d v2 = v;
    v2.z() *= keep;
    if (v2.norm() < 1e-9) continue;
    PowerGraspCue levelled = cue;
    levelled.X_WH_before.translation() = cue.X_WH_grasp.translation() - v2;
    Planner retry(collision_model, mapping, object, params);
    MappedGrasp g = retry.Run(levelled);
    const int blocked = retry.table_blocked_fingers();
    const bool better = !grasp.feasible || blocked < best_blocked ||
                        (blocked == best_blocked && g.quality.epsilon > grasp.quality.epsilon);
    if (g.feasible && better) {
      g.functional.notes.push_back("palm aligned with the approach's downward part " +
                                   std::string(keep > 0 ? "halved" : "removed") +
                                   " (the table was in the fingers' way)");
      grasp = std::move(g);
      best_blocked = blocked;
    }
  }
  return grasp;
}

}  // namespace pbd

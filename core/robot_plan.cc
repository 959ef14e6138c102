#include "core/robot_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "core/demonstration.h"
#include "core/error.h"

namespace pbd {
namespace {

// A state of the plan before time parameterisation.
struct PlanState {
  Eigen::VectorXd q_arm;
  Eigen::VectorXd q_hand;
  double nominal_dt = 0;   // s from the previous state (before velocity scaling)
  int subtask = 0;
  std::string phase;
  int frame = -1;          // recording frame followed, -1 planned
  int scene_frame = 0;     // frame whose object poses the clearance check uses
  bool holding = false;    // the grasped object is excluded from the clearance
  bool after_skill = false;  // reached through a skill call: no interpolation from the previous state
};

class SubtaskFailure {
 public:
  explicit SubtaskFailure(std::string reason) : reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

Eigen::Isometry3d Translated(const Eigen::Isometry3d& X, const Eigen::Vector3d& d_W) {
  Eigen::Isometry3d out = X;
  out.translation() += d_W;
  return out;
}

// The direction the hand approaches along at the grasp (unit, W): the pivot frame's z (Kang §7.7.1:
// away from the palm, towards the object being grasped).
Eigen::Vector3d ApproachDirection(const ArmHandSystem& system, const MappedGrasp& grasp) {
  const RobotHandDeclaration& hand = *system.hand->hand();
  const std::vector<Eigen::Isometry3d> X_WL = system.hand->CalcLinkPoses(grasp.q, grasp.X_WB);
  const Eigen::Isometry3d X_WP = X_WL[static_cast<std::size_t>(hand.pivot_link)] * hand.X_LP;
  return X_WP.linear().col(2).normalized();
}

// Points of the robot whose displacement bounds the motion between two states: every link origin
// of the arm and hand and every fingertip.
std::vector<Eigen::Vector3d> TracePoints(const ArmHandSystem& system, const Eigen::VectorXd& q_arm,
                                         const Eigen::VectorXd& q_hand) {
  std::vector<Eigen::Vector3d> points;
  const std::vector<Eigen::Isometry3d> X_WL_arm = system.arm->CalcLinkPoses(q_arm, system.X_WA);
  for (const Eigen::Isometry3d& X : X_WL_arm) points.push_back(X.translation());
  const Eigen::Isometry3d X_WB = CalcHandBasePose(system, q_arm);
  const std::vector<Eigen::Isometry3d> X_WL_hand = system.hand->CalcLinkPoses(q_hand, X_WB);
  for (const Eigen::Isometry3d& X : X_WL_hand) points.push_back(X.translation());
  for (const RobotFinger& finger : system.hand->hand()->fingers) {
    points.push_back(X_WL_hand[static_cast<std::size_t>(finger.tip_link)] * finger.p_LT);
  }
  return points;
}

class Planner {
 public:
  Planner(const ArmHandSystem& system, const PlanInput& input, const ClearanceFunction& clearance,
          const PlanParams& params)
      : system_(system), input_(input), clearance_(clearance), params_(params) {}

  RobotPlan Run() {
    RobotPlan plan;
    plan.arm_joint_names = system_.arm->PositionNames();
    plan.hand_joint_names = system_.hand->PositionNames();
    std::vector<PlanState> states;
    PlanState start;
    start.q_arm = system_.q_arm_home;
    start.q_hand = input_.subtasks.empty() ? system_.hand->MidPositions() : input_.subtasks.front().q_hand_open;
    start.phase = "pregrasp";
    start.scene_frame = 0;
    states.push_back(start);
    std::vector<std::pair<std::size_t, SkillCall>> skills;  // state index the skill ends at
    for (const SubtaskPlanInput& sub : input_.subtasks) {
      SubtaskPlanSummary summary;
      summary.subtask = sub.subtask;
      const std::size_t first_new = states.size();
      min_clearance_ = std::numeric_limits<double>::infinity();
      max_repulsion_ = 0;
      checked_ = 0;
      try {
        // The start itself (the plan has nothing else to check it against).
        if (states.size() == 1) {
          recording_ = true;
          const double c = Clearance(states.front());
          recording_ = false;
          if (c < params_.min_clearance) {
            char mm[32];
            std::snprintf(mm, sizeof mm, "%.1f", c * 1000.0);
            throw SubtaskFailure(std::string("collision at the start configuration (clearance ") + mm + " mm)");
          }
        }
        PlanSubtask(sub, &states, &skills);
        recording_ = true;
        CheckSegment(states, first_new);
        recording_ = false;
        summary.feasible = true;
      } catch (const SubtaskFailure& failure) {
        recording_ = false;
        summary.feasible = false;
        summary.reason = failure.reason();
      }
      summary.min_clearance = std::isfinite(min_clearance_) ? min_clearance_ : 0.0;
      summary.max_repulsion = max_repulsion_;
      summary.checked_states = checked_;
      plan.subtasks.push_back(summary);
      if (!summary.feasible) {
        plan.feasible = false;
        plan.reason = "subtask " + std::to_string(sub.subtask) + ": " + summary.reason;
        return plan;
      }
    }
    plan.feasible = true;
    Parameterise(states, skills, &plan);
    return plan;
  }

 private:
  std::optional<Eigen::VectorXd> SolveArm(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q_near) const {
    const Eigen::Isometry3d X_AF = system_.X_WA.inverse() * X_WB * system_.X_FB.inverse();
    std::optional<Eigen::VectorXd> q = system_.ik(X_AF, q_near);
    if (q && (q->size() != system_.arm->num_positions() || !q->allFinite() || !system_.arm->WithinLimits(*q, 1e-9))) {
      return std::nullopt;
    }
    return q;
  }

  Eigen::VectorXd SolveArmOrFail(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q_near,
                                 const std::string& what) const {
    std::optional<Eigen::VectorXd> q = SolveArm(X_WB, q_near);
    if (!q) {
      char where[96];
      std::snprintf(where, sizeof where, " (hand base at %.3f, %.3f, %.3f m)", X_WB.translation().x(),
                    X_WB.translation().y(), X_WB.translation().z());
      throw SubtaskFailure(what + " unreachable by the arm" + where);
    }
    return *q;
  }

  double Clearance(const PlanState& s, Eigen::Vector3d* away_W = nullptr) {
    ++checked_;
    Eigen::Vector3d away = Eigen::Vector3d::Zero();
    const double c = clearance_(s.q_arm, s.q_hand, s.scene_frame, s.holding, &away);
    if (away_W != nullptr) *away_W = away;
    if (recording_) min_clearance_ = std::min(min_clearance_, c);
    return c;
  }

  void PlanSubtask(const SubtaskPlanInput& sub, std::vector<PlanState>* states,
                   std::vector<std::pair<std::size_t, SkillCall>>* skills) {
    if (!sub.grasp.feasible) throw SubtaskFailure("grasp mapping infeasible: " + sub.grasp.reason);
    const int g = sub.grasp_frame;
    const int u = sub.ungrasp_frame;
    const Eigen::Isometry3d& X_WB_grasp = sub.grasp.X_WB;
    const Eigen::Vector3d approach_W = ApproachDirection(system_, sub.grasp);
    const Eigen::Isometry3d X_HB =
        input_.X_WH[static_cast<std::size_t>(g)].inverse() * X_WB_grasp;  // Kang §7.5: fixed relative to the hand
    const Eigen::Isometry3d X_WB_pre = Translated(X_WB_grasp, -params_.approach_distance * approach_W);

    // Kang §7.5: planned backwards from the grasp — grasp, approach start, then the human path.
    const Eigen::VectorXd& q_before = states->back().q_arm;
    const Eigen::VectorXd q_grasp = SolveArmOrFail(X_WB_grasp, q_before, "grasp pose");
    const Eigen::VectorXd q_pre = SolveArmOrFail(X_WB_pre, q_grasp, "approach start");

    const int path_begin = prev_ungrasp_ < 0 ? 0 : prev_ungrasp_ + 1;
    struct Waypoint {
      PlanState state;
      Eigen::Isometry3d X_WB;  // the human-following pose before repulsion
      double pushed = 0;       // m along `away`
      Eigen::Vector3d away = Eigen::Vector3d::Zero();  // repulsion direction (unit, W)
    };
    std::vector<Waypoint> backwards;  // latest first
    Eigen::VectorXd q_next = q_pre;
    constexpr int kMaxDropped = 5;
    int dropped_in_a_row = 0;
    for (int f = g - 1; f >= path_begin; --f) {
      Waypoint w;
      w.X_WB = input_.X_WH[static_cast<std::size_t>(f)] * X_HB;
      // Follow the human only while it is farther from the grasp than the approach start.
      if ((w.X_WB.translation() - X_WB_grasp.translation()).norm() <= params_.approach_distance + 1e-9) continue;
      PlanState& s = w.state;
      s.q_hand = sub.q_hand_open;
      s.subtask = sub.subtask;
      s.phase = "pregrasp";
      s.frame = f;
      s.scene_frame = f;
      // Repulsion (Kang §7.7.2): away from the surface the hand meets, along its normal (the
      // direction fixed at the first contact, so the waypoint moves along one line).
      w.away = -approach_W;
      bool placed = false;
      bool direction_set = false;
      while (w.pushed <= params_.max_repulsion + 1e-12) {
        std::optional<Eigen::VectorXd> q = SolveArm(Translated(w.X_WB, w.pushed * w.away), q_next);
        // Continuity: a configuration that jumps from the next one (another IK branch) is not a
        // way along the human's path.
        if (q && (*q - q_next).cwiseAbs().maxCoeff() > params_.max_joint_step) q.reset();
        if (q) {
          s.q_arm = *q;
          Eigen::Vector3d away;
          if (Clearance(s, &away) >= params_.min_clearance) {
            placed = true;
            break;
          }
          if (!direction_set && away.norm() > 0.5) w.away = away.normalized();
          direction_set = true;
        }
        w.pushed += params_.check_step;
      }
      if (!placed) {
        // Dropped; the path interpolates across it. After kMaxDropped in a row the human's path is
        // left: the transit from the previous state joins the earliest waypoint kept.
        if (++dropped_in_a_row >= kMaxDropped) break;
        continue;
      }
      dropped_in_a_row = 0;
      q_next = s.q_arm;
      backwards.push_back(w);
    }
    // A segment between two clear waypoints may still cut a corner of an obstacle: push both ends
    // further back together (the approach start stays) until the segment is clear or the limit.
    const auto push = [&](Waypoint* w, const Eigen::VectorXd& q_near) {
      if (w->pushed + params_.check_step > params_.max_repulsion + 1e-12) return false;
      std::optional<Eigen::VectorXd> q =
          SolveArm(Translated(w->X_WB, (w->pushed + params_.check_step) * w->away), q_near);
      if (!q) return false;
      w->pushed += params_.check_step;
      w->state.q_arm = *q;
      return true;
    };
    PlanState approach_start;
    approach_start.q_arm = q_pre;
    approach_start.q_hand = sub.q_hand_open;
    approach_start.scene_frame = g;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t k = 0; k < backwards.size(); ++k) {
        Waypoint& early = backwards[k];
        Waypoint* late = k == 0 ? nullptr : &backwards[k - 1];
        const PlanState& late_state = late != nullptr ? late->state : approach_start;
        if (SegmentClearance(early.state, late_state) >= params_.min_clearance) continue;
        const bool moved_early = push(&early, early.state.q_arm);
        const bool moved_late = late != nullptr && push(late, late->state.q_arm);
        changed = changed || moved_early || moved_late;
      }
    }
    for (const Waypoint& w : backwards) max_repulsion_ = std::max(max_repulsion_, w.pushed);
    // Transit from where the robot is to the first waypoint (or the approach start): lifted by
    // transit_height, across, and down, so the joint-space moves stay clear of the table.
    const double t_prev = input_.t[static_cast<std::size_t>(std::max(path_begin, 0))];
    double t_last = t_prev;
    {
      PlanState first = backwards.empty() ? approach_start : backwards.back().state;
      first.subtask = sub.subtask;
      first.phase = "pregrasp";
      first.frame = -1;
      first.scene_frame = backwards.empty() ? g : backwards.back().state.frame;
      AppendTransit(first, sub.subtask, states);
    }
    for (auto it = backwards.rbegin(); it != backwards.rend(); ++it) {
      it->state.nominal_dt = input_.t[static_cast<std::size_t>(it->state.frame)] - t_last;
      t_last = input_.t[static_cast<std::size_t>(it->state.frame)];
      states->push_back(it->state);
    }
    PlanState pre;
    pre.q_arm = q_pre;
    pre.q_hand = sub.q_hand_open;
    pre.subtask = sub.subtask;
    pre.phase = "approach";
    pre.scene_frame = g;
    pre.nominal_dt = std::max(input_.t[static_cast<std::size_t>(g)] - t_last, 0.0) * 0.5;
    states->push_back(pre);
    PlanState at;
    at = pre;
    at.q_arm = q_grasp;
    at.nominal_dt = params_.approach_duration;
    states->push_back(at);
    PlanState closed = at;
    closed.q_hand = sub.grasp.q;
    closed.phase = "grasp";
    closed.frame = g;
    closed.holding = true;
    closed.nominal_dt = params_.close_duration;
    states->push_back(closed);

    // Manipulation: the hand keeps its grasp on the object and follows the object's motion.
    const Eigen::Isometry3d X_OB = sub.X_WO.front().inverse() * X_WB_grasp;
    Eigen::VectorXd q_prev = q_grasp;
    for (int f = g + 1; f <= u; ++f) {
      const ScrewHint* hint = nullptr;
      for (const ScrewHint& h : sub.screw_hints) {
        if (f > h.first_frame && f <= h.last_frame) hint = &h;
      }
      if (hint != nullptr && f < hint->last_frame) continue;  // inside a skill: no raw replay
      const Eigen::Isometry3d X_WB = sub.X_WO[static_cast<std::size_t>(f - g)] * X_OB;
      PlanState s = closed;
      s.phase = hint != nullptr ? "skill" : "manipulation";
      s.frame = f;
      s.scene_frame = f;
      s.q_arm = SolveArmOrFail(X_WB, q_prev, "manipulation pose at frame " + std::to_string(f));
      if (hint != nullptr) {
        SkillCall call;
        call.name = "turn_screw";
        call.subtask = sub.subtask;
        call.duration = input_.t[static_cast<std::size_t>(hint->last_frame)] -
                        input_.t[static_cast<std::size_t>(hint->first_frame)];
        call.axis_W = hint->axis_W.normalized();
        call.point_W = sub.X_WO[static_cast<std::size_t>(hint->first_frame - g)].translation();
        call.turns = hint->turns;
        call.frequency_hz = hint->frequency_hz;
        s.after_skill = true;
        s.nominal_dt = call.duration;
        skills->emplace_back(states->size(), call);
      } else {
        s.nominal_dt = input_.t[static_cast<std::size_t>(f)] - input_.t[static_cast<std::size_t>(f - 1)];
      }
      q_prev = s.q_arm;
      states->push_back(s);
    }
    // Ungrasp: open the hand in place, then depart straight back along the approach direction.
    PlanState open = states->back();
    open.q_hand = sub.q_hand_open;
    open.phase = "ungrasp";
    open.frame = u;
    open.scene_frame = u;
    open.after_skill = false;
    open.nominal_dt = params_.open_duration;
    states->push_back(open);
    const Eigen::Isometry3d X_WB_release = CalcHandBasePose(system_, open.q_arm);
    const Eigen::Vector3d approach_release = X_WB_release.linear() * X_WB_grasp.linear().transpose() * approach_W;
    PlanState depart = open;
    depart.phase = "depart";
    depart.frame = -1;
    depart.holding = false;
    depart.q_arm = SolveArmOrFail(Translated(X_WB_release, -params_.depart_distance * approach_release), open.q_arm,
                                  "departure pose");
    depart.nominal_dt = params_.depart_duration;
    states->push_back(depart);
    prev_ungrasp_ = u;
  }

  // Via states from states->back() towards `to` (not included), the first of these whose segments
  // (from → vias → to) are all clear: (1) the hand raised to transit_height above the higher of the
  // two poses, first over where it is, then over where it goes, (2) the same at half that height,
  // (3) none (the direct move), (4) in joint space, the arm folded to its home posture where it is
  // (the waist, joint 0, kept), the waist turned there to the target's, then down to it, (5) the
  // same by way of the pose over the target. When the poses are within transit_height of each
  // other, none. When no candidate is clear, the first (the collision is then reported by
  // CheckSegment). A clear choice's segments, up to the state the caller appends next (`to`), are
  // recorded in checked_segments_ and not checked again.
  void AppendTransit(const PlanState& to, int subtask, std::vector<PlanState>* states) {
    const PlanState from = states->back();
    const Eigen::Isometry3d X_from = CalcHandBasePose(system_, from.q_arm);
    const Eigen::Isometry3d X_to = CalcHandBasePose(system_, to.q_arm);
    if ((X_from.translation() - X_to.translation()).norm() <= params_.transit_height) return;
    // The candidates' via states; an empty list is the direct move.
    std::vector<std::vector<Eigen::VectorXd>> candidates;
    std::optional<Eigen::VectorXd> q_over_first;  // over the target, at the first height it is reachable
    const double top = std::max(X_from.translation().z(), X_to.translation().z());
    for (const double height : {params_.transit_height, 0.5 * params_.transit_height}) {
      Eigen::Isometry3d X_up = X_from;
      X_up.translation().z() = top + height;
      Eigen::Isometry3d X_over = X_to;
      X_over.translation().z() = top + height;
      const std::optional<Eigen::VectorXd> q_up = SolveArm(X_up, from.q_arm);
      const std::optional<Eigen::VectorXd> q_over = SolveArm(X_over, to.q_arm);
      if (q_over && !q_over_first) q_over_first = q_over;
      if (q_up && q_over) candidates.push_back({*q_up, *q_over});
    }
    candidates.emplace_back();  // direct
    if (system_.q_arm_home.size() == from.q_arm.size() && from.q_arm.size() > 1) {
      Eigen::VectorXd fold_here = system_.q_arm_home, fold_there = system_.q_arm_home;
      fold_here[0] = from.q_arm[0];
      fold_there[0] = to.q_arm[0];
      candidates.push_back({fold_here, fold_there});
      if (q_over_first) candidates.push_back({fold_here, fold_there, *q_over_first});
    }
    PlanState via = from;
    via.subtask = subtask;
    via.phase = "pregrasp";
    via.frame = -1;
    via.holding = false;
    via.after_skill = false;
    via.nominal_dt = 0;  // the velocity limits set the time
    via.q_hand = to.q_hand;
    const auto states_of = [&](const std::vector<Eigen::VectorXd>& qs) {
      std::vector<PlanState> out(qs.size(), via);
      for (std::size_t k = 0; k < qs.size(); ++k) out[k].q_arm = qs[k];
      if (!out.empty()) out.back().scene_frame = to.scene_frame;
      return out;
    };
    std::vector<PlanState> chosen = states_of(candidates.front());
    double chosen_lowest = std::numeric_limits<double>::infinity();
    bool found = false;
    for (const std::vector<Eigen::VectorXd>& qs : candidates) {
      std::vector<PlanState> c = states_of(qs);
      c.push_back(to);
      double lowest = SegmentClearance(from, c.front());
      for (std::size_t k = 1; lowest >= params_.min_clearance && k < c.size(); ++k) {
        lowest = std::min(lowest, SegmentClearance(c[k - 1], c[k]));
      }
      if (lowest >= params_.min_clearance) {
        c.pop_back();
        chosen = std::move(c);
        chosen_lowest = lowest;
        found = true;
        break;
      }
    }
    // CheckSegment skips a clear choice: its smallest clearance goes into the summary here.
    if (found) min_clearance_ = std::min(min_clearance_, chosen_lowest);
    if (found) {
      for (std::size_t k = 0; k <= chosen.size(); ++k) checked_segments_.insert(states->size() + k);
    }
    states->insert(states->end(), chosen.begin(), chosen.end());
  }

  // Kang §7.5: the smallest clearance between two states at a resolution of check_step /
  // check_angle (stops at the first state below min_clearance).
  double SegmentClearance(const PlanState& a, const PlanState& b) {
    const Eigen::VectorXd dq_arm = b.q_arm - a.q_arm;
    const Eigen::VectorXd dq_hand = b.q_hand - a.q_hand;
    double max_angle = dq_arm.size() > 0 ? dq_arm.cwiseAbs().maxCoeff() : 0.0;
    for (int j = 0; j < dq_hand.size(); ++j) {
      const int joint = system_.hand->position_joints()[static_cast<std::size_t>(j)];
      if (system_.hand->joints()[static_cast<std::size_t>(joint)].type == RobotJointType::kRevolute) {
        max_angle = std::max(max_angle, std::abs(dq_hand[j]));
      }
    }
    const std::vector<Eigen::Vector3d> pa = TracePoints(system_, a.q_arm, a.q_hand);
    const std::vector<Eigen::Vector3d> pb = TracePoints(system_, b.q_arm, b.q_hand);
    double max_step = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) max_step = std::max(max_step, (pb[i] - pa[i]).norm());
    const int steps = std::max(1, static_cast<int>(std::ceil(std::max(max_angle / params_.check_angle,
                                                                      max_step / params_.check_step))));
    double lowest = std::numeric_limits<double>::infinity();
    for (int s = 1; s <= steps; ++s) {
      const double w = static_cast<double>(s) / steps;
      PlanState mid = w < 0.5 ? a : b;
      mid.q_arm = a.q_arm + w * dq_arm;
      mid.q_hand = a.q_hand + w * dq_hand;
      mid.holding = a.holding && b.holding;
      lowest = std::min(lowest, Clearance(mid));
      if (lowest < params_.min_clearance) break;
    }
    return lowest;
  }

  void CheckSegment(const std::vector<PlanState>& states, std::size_t first) {
    for (std::size_t k = std::max<std::size_t>(first, 1); k < states.size(); ++k) {
      const PlanState& b = states[k];
      if (b.after_skill) continue;  // the skill moves the robot between these states
      if (checked_segments_.count(k) != 0) continue;  // a transit's move, checked when chosen
      const double c = SegmentClearance(states[k - 1], b);
      if (c < params_.min_clearance) {
        char mm[32];
        std::snprintf(mm, sizeof mm, "%.1f", c * 1000.0);
        throw SubtaskFailure("collision in the " + b.phase + " (clearance " + mm + " mm" +
                             (b.frame >= 0 ? " near frame " + std::to_string(b.frame) : std::string()) + ")");
      }
    }
  }

  // Times within the velocity limits, then velocities by central differences (zero at the ends and
  // around skill calls).
  void Parameterise(const std::vector<PlanState>& states, std::vector<std::pair<std::size_t, SkillCall>>& skills,
                    RobotPlan* plan) const {
    const Eigen::VectorXd v_arm = system_.arm->VelocityLimits() * params_.velocity_scale;
    const Eigen::VectorXd v_hand = system_.hand->VelocityLimits() * params_.velocity_scale;
    std::vector<double> t(states.size(), 0.0);
    for (std::size_t k = 1; k < states.size(); ++k) {
      double dt = std::max(states[k].nominal_dt, 0.0);
      if (!states[k].after_skill) {
        const Eigen::VectorXd da = (states[k].q_arm - states[k - 1].q_arm).cwiseAbs();
        const Eigen::VectorXd dh = (states[k].q_hand - states[k - 1].q_hand).cwiseAbs();
        for (int j = 0; j < da.size(); ++j) dt = std::max(dt, da[j] / v_arm[j]);
        for (int j = 0; j < dh.size(); ++j) dt = std::max(dt, dh[j] / v_hand[j]);
      }
      t[k] = t[k - 1] + std::max(dt, 1e-3);
    }
    for (auto& [index, call] : skills) call.t_start = t[index - 1];
    plan->points.reserve(states.size());
    for (std::size_t k = 0; k < states.size(); ++k) {
      TrajectoryPoint p;
      p.t = t[k];
      p.q_arm = states[k].q_arm;
      p.q_hand = states[k].q_hand;
      p.subtask = states[k].subtask;
      p.phase = states[k].phase;
      p.frame = states[k].frame;
      const bool stop = k == 0 || k + 1 == states.size() || states[k].after_skill ||
                        (k + 1 < states.size() && states[k + 1].after_skill);
      if (stop) {
        p.qd_arm = Eigen::VectorXd::Zero(p.q_arm.size());
        p.qd_hand = Eigen::VectorXd::Zero(p.q_hand.size());
      } else {
        // Central difference: within the larger of the two neighbouring segments' speeds.
        p.qd_arm = (states[k + 1].q_arm - states[k - 1].q_arm) / (t[k + 1] - t[k - 1]);
        p.qd_hand = (states[k + 1].q_hand - states[k - 1].q_hand) / (t[k + 1] - t[k - 1]);
      }
      plan->points.push_back(std::move(p));
    }
    for (auto& [index, call] : skills) plan->skills.push_back(call);
    plan->duration = t.back();
  }

  const ArmHandSystem& system_;
  const PlanInput& input_;
  const ClearanceFunction& clearance_;
  const PlanParams& params_;
  int prev_ungrasp_ = -1;
  double min_clearance_ = 0;
  // Clearance() records into min_clearance_ only while the trajectory itself is checked (the start,
  // CheckSegment), not for the repulsion's and the transit's trial states.
  bool recording_ = false;
  // Indices k of states whose segment from state k − 1 was found clear when chosen (a transit).
  std::set<std::size_t> checked_segments_;
  double max_repulsion_ = 0;
  int checked_ = 0;
};

void CheckPlanInput(const ArmHandSystem& system, const PlanInput& input, const PlanParams& params) {
  const char* ctx = "robot plan";
  if (system.arm == nullptr || system.hand == nullptr) throw InputError(std::string(ctx) + ": arm and hand models: expected both, got a missing model");
  if (!system.arm->arm()) throw InputError(std::string(ctx) + ": arm '" + system.arm->name() + "': expected an arm declaration (flange), got none");
  if (!system.hand->hand()) throw InputError(std::string(ctx) + ": hand '" + system.hand->name() + "': expected a hand declaration, got none");
  if (!system.ik) throw InputError(std::string(ctx) + ": arm inverse kinematics: expected a solver, got none");
  if (system.q_arm_home.size() != system.arm->num_positions() || !system.q_arm_home.allFinite()) {
    throw InputError(std::string(ctx) + ": home configuration: expected " + std::to_string(system.arm->num_positions()) +
                     " finite values, got " + std::to_string(system.q_arm_home.size()));
  }
  if (!IsFiniteRigid(system.X_WA) || !IsFiniteRigid(system.X_FB)) {
    throw InputError(std::string(ctx) + ": arm base / hand mount: expected rigid transforms, got a non-rigid one");
  }
  const std::size_t n = input.t.size();
  if (n < 2 || input.X_WH.size() != n) {
    throw InputError(std::string(ctx) + ": recording: expected ≥ 2 frames with a hand pose each, got " +
                     std::to_string(n) + " times and " + std::to_string(input.X_WH.size()) + " poses");
  }
  for (std::size_t f = 0; f < n; ++f) {
    if (!std::isfinite(input.t[f]) || (f > 0 && !(input.t[f] > input.t[f - 1]))) {
      throw InputError(std::string(ctx) + ": frame " + std::to_string(f) + ": time: expected finite and increasing, got " + FormatNumber(input.t[f]));
    }
    if (!IsFiniteRigid(input.X_WH[f])) throw InputError(std::string(ctx) + ": frame " + std::to_string(f) + ": hand pose: expected a rigid transform");
  }
  int prev_u = -1;
  for (const SubtaskPlanInput& s : input.subtasks) {
    const std::string sub = std::string(ctx) + ": subtask " + std::to_string(s.subtask);
    if (s.grasp_frame <= prev_u || s.grasp_frame < 2 || s.ungrasp_frame <= s.grasp_frame ||
        s.ungrasp_frame >= static_cast<int>(n)) {
      throw InputError(sub + ": frames: expected " + std::to_string(std::max(prev_u + 1, 2)) + " ≤ g < u < " +
                       std::to_string(n) + ", got g " + std::to_string(s.grasp_frame) + ", u " + std::to_string(s.ungrasp_frame));
    }
    if (static_cast<int>(s.X_WO.size()) != s.ungrasp_frame - s.grasp_frame + 1) {
      throw InputError(sub + ": object poses: expected " + std::to_string(s.ungrasp_frame - s.grasp_frame + 1) +
                       " (frames g..u), got " + std::to_string(s.X_WO.size()));
    }
    for (const Eigen::Isometry3d& X : s.X_WO) {
      if (!IsFiniteRigid(X)) throw InputError(sub + ": object pose: expected a rigid transform");
    }
    if (s.q_hand_open.size() != system.hand->num_positions() || !s.q_hand_open.allFinite()) {
      throw InputError(sub + ": open hand posture: expected " + std::to_string(system.hand->num_positions()) + " finite values");
    }
    if (s.grasp.feasible && (s.grasp.q.size() != system.hand->num_positions() || !s.grasp.q.allFinite() ||
                             !IsFiniteRigid(s.grasp.X_WB))) {
      throw InputError(sub + ": grasp: expected " + std::to_string(system.hand->num_positions()) +
                       " finite hand positions and a rigid hand pose");
    }
    for (const ScrewHint& h : s.screw_hints) {
      if (h.first_frame < s.grasp_frame || h.last_frame > s.ungrasp_frame || h.last_frame <= h.first_frame ||
          !std::isfinite(h.turns) || !(h.axis_W.norm() > 0.5)) {
        throw InputError(sub + ": screw hint: expected frames inside [g, u], finite turns and a unit axis");
      }
    }
    prev_u = s.ungrasp_frame;
  }
  if (!(params.check_step > 0) || !(params.check_angle > 0) || !(params.velocity_scale > 0) || params.velocity_scale > 1 ||
      !(params.approach_distance >= 0) || !(params.depart_distance >= 0) || !(params.max_repulsion >= 0)) {
    throw InputError(std::string(ctx) + ": parameters: expected positive steps, velocity scale in (0, 1] and non-negative distances");
  }
}

}  // namespace

Eigen::Isometry3d CalcHandBasePose(const ArmHandSystem& system, const Eigen::VectorXd& q_arm) {
  const RobotArmDeclaration& arm = *system.arm->arm();
  const std::vector<Eigen::Isometry3d> X_WL = system.arm->CalcLinkPoses(q_arm, system.X_WA);
  return X_WL[static_cast<std::size_t>(arm.flange_link)] * arm.X_LF * system.X_FB;
}

RobotPlan PlanRobotTask(const ArmHandSystem& system, const PlanInput& input, const ClearanceFunction& clearance,
                        const PlanParams& params) {
  CheckPlanInput(system, input, params);
  PBD_DEMAND(static_cast<bool>(clearance));
  Planner planner(system, input, clearance, params);
  return planner.Run();
}

}  // namespace pbd

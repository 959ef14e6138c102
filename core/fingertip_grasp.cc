#include "core/fingertip_grasp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <nlopt.h>

#include "core/error.h"
#include "core/hand_contacts.h"
#include "core/units.h"

namespace pbd {
namespace {

// The joints a digit's tip position depends on that the solver moves: the thumb's four, a
// finger's abduction, MCP and PIP (its DIP follows the PIP, EstimateDipFromPip).
std::vector<int> DigitUnknowns(int digit) {
  if (digit == 0) return {kThumbCmcFlex, kThumbCmcAbd, kThumbMcp, kThumbIp};
  const int base = kIndexAbd + 4 * (digit - 1);
  return {base, base + 1, base + 2};
}

void CoupleDip(int digit, HandJoints* q) {
  if (digit == 0) return;
  const int pip = kIndexPip + 4 * (digit - 1);
  (*q)[pip + 1] = EstimateDipFromPip((*q)[pip]);
}

void Clamp(const HandModel& model, const std::vector<int>& joints, HandJoints* q) {
  for (int j : joints) (*q)[j] = std::clamp((*q)[j], model.limit(j).lower, model.limit(j).upper);
}

// The centre of a digit's fingertip cap: the distal capsule's axis end (H).
const Eigen::Vector3d& TipCentre(const HandPose& pose, int digit) {
  return pose.segments[static_cast<size_t>(digit * kSegmentsPerDigit + kSegmentsPerDigit - 1)].p_HB;
}

// Where a target puts its digit's tip cap centre (O): the cap touching the surface point, off it
// by the clearance along the normal.
Eigen::Vector3d TipTarget(const HandModel& model, const FingertipTarget& t, double clearance) {
  return t.p_O + (model.segment(t.digit * kSegmentsPerDigit + kSegmentsPerDigit - 1).radius + clearance) * t.n_O;
}

// Damped least squares on the tip cap centre of one digit (H), from `q`; returns its error (m).
double SolveDigit(const HandModel& model, int digit, const Eigen::Vector3d& target_H, HandJoints* q,
                  HandPose* pose) {
  const std::vector<int> joints = DigitUnknowns(digit);
  const int n = static_cast<int>(joints.size());
  CoupleDip(digit, q);
  model.CalcForwardKinematics(*q, pose);
  Eigen::Vector3d r = TipCentre(*pose, digit) - target_H;
  constexpr double kStep = 1e-6;
  constexpr double kDamping = 1e-3;  // m: keeps steps bounded near singular postures
  for (int it = 0; it < 40 && r.norm() > 1e-5; ++it) {
    Eigen::MatrixXd J(3, n);
    for (int k = 0; k < n; ++k) {
      HandJoints qk = *q;
      qk[joints[static_cast<size_t>(k)]] += kStep;
      CoupleDip(digit, &qk);
      model.CalcForwardKinematics(qk, pose);
      J.col(k) = (TipCentre(*pose, digit) - target_H - r) / kStep;
    }
    const Eigen::Matrix3d A = J * J.transpose() + kDamping * kDamping * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd dx = -J.transpose() * A.ldlt().solve(r);
    const double scale = std::min(1.0, DegToRad(20) / std::max(dx.cwiseAbs().maxCoeff(), 1e-12));
    for (int k = 0; k < n; ++k) (*q)[joints[static_cast<size_t>(k)]] += scale * dx[k];
    Clamp(model, joints, q);
    CoupleDip(digit, q);
    model.CalcForwardKinematics(*q, pose);
    r = TipCentre(*pose, digit) - target_H;
  }
  return r.norm();
}

// The lowest point of a capsule or of the palm above the support plane (m).
double SupportClearance(const HandPose& pose, const Eigen::Isometry3d& X_OH, const Eigen::Hyperplane<double, 3>& plane) {
  double c = std::numeric_limits<double>::infinity();
  for (const PosedSegment& s : pose.segments) {
    c = std::min(c, std::min(plane.signedDistance(X_OH * s.p_HA), plane.signedDistance(X_OH * s.p_HB)) - s.radius);
  }
  for (const PalmPiece& piece : pose.palm) {
    for (const Eigen::Vector3d& v : piece.p_HV) c = std::min(c, plane.signedDistance(X_OH * v));
  }
  return c;
}

const char* DigitName(int digit) {
  static const std::array<const char*, kNumDigits> names{"thumb", "index", "middle", "ring", "little"};
  return names[static_cast<size_t>(digit)];
}

std::string PartName(const HandPartProximity& p) {
  if (p.finger == 0) return "the palm";
  static const std::array<const char*, kSegmentsPerDigit> segments{"proximal", "middle", "distal"};
  return std::string(DigitName(p.finger - 1)) + " " + segments[static_cast<size_t>(p.segment)] + " segment";
}

void CheckFingertipTargets(const std::vector<FingertipTarget>& targets, std::array<bool, kNumDigits>* is_target) {
  if (targets.size() < 3) {
    throw InputError("fingertip grasp: targets: expected at least 3, got " + std::to_string(targets.size()));
  }
  for (const FingertipTarget& t : targets) {
    if (t.digit < 0 || t.digit >= kNumDigits) {
      throw InputError("fingertip grasp: digit: expected 0 (thumb) to 4 (little), got " + std::to_string(t.digit));
    }
    if ((*is_target)[static_cast<size_t>(t.digit)]) {
      throw InputError(std::string("fingertip grasp: the ") + DigitName(t.digit) + " has two targets");
    }
    if (!t.p_O.allFinite() || !t.n_O.allFinite() || std::abs(t.n_O.norm() - 1.0) > 1e-6) {
      throw InputError(std::string("fingertip grasp: the ") + DigitName(t.digit) +
                       "'s target: expected a finite point and a unit normal");
    }
    (*is_target)[static_cast<size_t>(t.digit)] = true;
  }
}

// One hand pose tried: the digits solved for their tips, and how far the result is from a grasp.
struct PoseTrial {
  HandJoints q = HandJoints::Zero();
  double worst_tip_error = 0.0;  // m
  double clearance = 0.0;        // nearest non-target part (m)
  std::string nearest;           // its name
  bool penetrating = false;
  double support = std::numeric_limits<double>::infinity();  // lowest part above the support (m)
  double tip_excess = 0.0;       // a target digit's distal segment beyond the tolerance (m)
  // The nearest segment behind a target tip (FingertipGraspParams::allow_behind_tip), m.
  double behind_tip_min = std::numeric_limits<double>::infinity();
  double penalty = 0.0;          // 0: a grasp with every margin held
};

class FingertipSearch {
 public:
  FingertipSearch(const HandModel& model, const CollisionObject& object, const std::vector<FingertipTarget>& targets,
                  const HandJoints& q_nominal, const FingertipGraspParams& params)
      : model_(model), object_(object), targets_(targets), q_nominal_(q_nominal), params_(params) {
    CheckFingertipTargets(targets_, &is_target_);
    contact_params_.tolerance = params_.tolerance + params_.margin + 0.01;  // exact distances up to here
  }

  // The digits solved on X_OH and the penalty (mm²): squared tip errors beyond the reach
  // tolerance, squared shortfalls of every other part below tolerance + margin + 1 mm (the
  // optimum keeps a millimetre in hand), of the target distal segments beyond the tolerance, of
  // the support clearance, of a target distal segment nearer than 0.5 mm; 1 more for a penetration.
  PoseTrial Evaluate(const Eigen::Isometry3d& X_OH) const {
    PoseTrial trial;
    trial.q = q_nominal_;
    const Eigen::Isometry3d X_HO = X_OH.inverse();
    auto mm2 = [](double m) { return 1e6 * m * m; };
    for (const FingertipTarget& t : targets_) {
      const Eigen::Vector3d target_H = X_HO * TipTarget(model_, t, params_.tip_clearance);
      // Starts: the nominal posture's digit, then its joints at 30 % and 60 % of their ranges.
      double best_error = std::numeric_limits<double>::infinity();
      HandJoints best_q = trial.q;
      for (double s : {-1.0, 0.3, 0.6}) {
        HandJoints q = trial.q;
        if (s >= 0) {
          for (int j : DigitUnknowns(t.digit)) q[j] = model_.limit(j).lower + s * (model_.limit(j).upper - model_.limit(j).lower);
        }
        const double e = SolveDigit(model_, t.digit, target_H, &q, &pose_);
        if (e < best_error - 1e-9) {
          best_error = e;
          best_q = q;
        }
        if (best_error <= params_.reach_tolerance) break;
      }
      trial.q = best_q;
      trial.worst_tip_error = std::max(trial.worst_tip_error, best_error);
      trial.penalty += mm2(std::max(0.0, best_error - 0.5 * params_.reach_tolerance));
    }
    model_.CalcForwardKinematics(trial.q, &pose_);
    if (params_.support_O) {
      trial.support = SupportClearance(pose_, X_OH, *params_.support_O);
      trial.penalty += mm2(std::max(0.0, params_.support_clearance + 0.001 - trial.support));
    }
    const HandContacts contacts =
        CalcHandContacts(model_, trial.q, X_OH, object_, Eigen::Isometry3d::Identity(), contact_params_);
    trial.penetrating = contacts.penetrating;
    if (trial.penetrating) trial.penalty += 1.0;
    trial.clearance = std::numeric_limits<double>::infinity();
    const double wanted = params_.tolerance + params_.margin + 0.001;
    for (const HandPartProximity& part : contacts.parts) {
      const bool tip = part.finger > 0 && part.segment == kSegmentsPerDigit - 1 && is_target_[static_cast<size_t>(part.finger - 1)];
      if (tip) {
        trial.tip_excess = std::max(trial.tip_excess, part.distance - params_.tolerance);
        trial.penalty += mm2(std::max(0.0, part.distance - params_.tolerance)) + mm2(std::max(0.0, 0.0005 - part.distance));
        continue;
      }
      if (params_.allow_behind_tip && part.behind_tip && is_target_[static_cast<size_t>(part.finger - 1)]) {
        trial.behind_tip_min = std::min(trial.behind_tip_min, part.distance);
        continue;
      }
      trial.penalty += mm2(std::max(0.0, wanted - part.distance));
      if (part.distance < trial.clearance) {
        trial.clearance = part.distance;
        trial.nearest = PartName(part);
      }
    }
    return trial;
  }

  bool Acceptable(const PoseTrial& t) const {
    return t.worst_tip_error <= params_.reach_tolerance && !t.penetrating && t.tip_excess <= 0.0 &&
           t.support >= params_.support_clearance && t.clearance >= params_.tolerance + params_.margin &&
           t.behind_tip_min > 2.0 * kTouchingDistance;
  }

 private:
  const HandModel& model_;
  const CollisionObject& object_;
  const std::vector<FingertipTarget>& targets_;
  HandJoints q_nominal_;
  FingertipGraspParams params_;
  std::array<bool, kNumDigits> is_target_{};
  HandContactParams contact_params_;
  mutable HandPose pose_;
};

struct NmState {
  const FingertipSearch* search = nullptr;
  Eigen::Isometry3d X_start = Eigen::Isometry3d::Identity();
  int evaluations = 0;
};

// x = (t, r): X_OH = Trans(t) · X_start · Rot(r), t in O (m), r a rotation vector in H (rad).
Eigen::Isometry3d PoseOf(const Eigen::Isometry3d& X_start, const double* x) {
  Eigen::Isometry3d X = X_start;
  const Eigen::Vector3d r(x[3], x[4], x[5]);
  if (r.norm() > 0) X.linear() = X_start.linear() * Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  X.translation() += Eigen::Vector3d(x[0], x[1], x[2]);
  return X;
}

double FingertipNmObjective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  NmState* state = static_cast<NmState*>(data);
  ++state->evaluations;
  return state->search->Evaluate(PoseOf(state->X_start, x)).penalty;
}

}  // namespace

HandJoints MakeClawPosture() {
  HandJoints q = HandJoints::Zero();
  q[kThumbCmcAbd] = DegToRad(65);
  q[kThumbMcp] = DegToRad(10);
  q[kThumbIp] = DegToRad(20);
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = DegToRad(30);
    q[kIndexPip + 4 * f] = DegToRad(90);
  }
  CoupleDipsToPips(&q);
  return q;
}

FingertipGrasp SolveFingertipGrasp(const HandModel& model, const CollisionObject& object,
                                   const std::vector<FingertipTarget>& targets, const HandJoints& q_nominal,
                                   const FingertipGraspParams& params) {
  const FingertipSearch search(model, object, targets, q_nominal, params);
  // The start: the nominal posture placed with its anchor digit's tip on that digit's point and
  // its distal segment end-on to the surface (along −n), the hand's radial axis y_H turned
  // towards `up_O` × n (level across the surface).
  const HandPose pose = model.CalcForwardKinematics(q_nominal);
  const FingertipTarget* anchor = &targets.front();
  for (const FingertipTarget& t : targets) {
    if (t.digit == params.anchor_digit) anchor = &t;
  }
  const PosedSegment& distal = pose.segments[static_cast<size_t>(anchor->digit * kSegmentsPerDigit + 2)];
  const Eigen::Vector3d a_H = (distal.p_HB - distal.p_HA).normalized();
  const Eigen::Vector3d y_H = (Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(a_H) * a_H).normalized();
  Eigen::Matrix3d F_H;
  F_H << a_H, y_H, a_H.cross(y_H);
  Eigen::Vector3d side = params.up_O.cross(anchor->n_O);
  if (side.norm() < 1e-9) side = anchor->n_O.unitOrthogonal();
  side.normalize();
  Eigen::Matrix3d F_O;
  F_O << -anchor->n_O, side, (-anchor->n_O).cross(side);
  Eigen::Isometry3d X_fit = Eigen::Isometry3d::Identity();
  X_fit.linear() = F_O * F_H.transpose();
  X_fit.translation() = TipTarget(model, *anchor, params.tip_clearance) - X_fit.linear() * TipCentre(pose, anchor->digit);

  FingertipGrasp result;
  PoseTrial best = search.Evaluate(X_fit);
  Eigen::Isometry3d X_best = X_fit;
  int evaluations = 1;
  // Nelder–Mead (NLopt) on the penalty over the hand pose, from the fit and from the fit pitched
  // ±15° about H's y, until a start ends on an acceptable pose (or reaches penalty 0).
  for (double pitch : {0.0, 15.0, -15.0}) {
    if (best.penalty <= 0.0) break;
    NmState state;
    state.search = &search;
    state.X_start = X_fit;
    state.X_start.linear() = X_fit.linear() * Eigen::AngleAxisd(DegToRad(pitch), Eigen::Vector3d::UnitY()).toRotationMatrix();
    double x[6] = {0, 0, 0, 0, 0, 0};
    const double step[6] = {0.01, 0.01, 0.01, 0.15, 0.15, 0.15};
    nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, 6);
    nlopt_set_min_objective(opt, FingertipNmObjective, &state);
    nlopt_set_initial_step(opt, step);
    nlopt_set_stopval(opt, 0.0);
    nlopt_set_xtol_abs1(opt, 1e-5);
    nlopt_set_maxeval(opt, params.max_evaluations);
    double f = 0.0;
    nlopt_optimize(opt, x, &f);
    nlopt_destroy(opt);
    evaluations += state.evaluations;
    const Eigen::Isometry3d X = PoseOf(state.X_start, x);
    const PoseTrial trial = search.Evaluate(X);
    if (trial.penalty < best.penalty) {
      best = trial;
      X_best = X;
    }
    if (search.Acceptable(best)) break;  // the next starts are for when this one fails
  }
  result.X_OH = X_best;
  result.q = best.q;
  result.clearance = best.clearance;
  result.max_tip_error = best.worst_tip_error;
  result.evaluations = evaluations;
  result.found = search.Acceptable(best);
  if (!result.found) {
    std::string why;
    if (best.worst_tip_error > params.reach_tolerance) {
      why = "a tip stays " + FormatNumber(std::round(best.worst_tip_error * 10000) / 10) + " mm short of its point";
    } else if (best.penetrating) {
      why = "the hand penetrates the object";
    } else if (best.support < params.support_clearance) {
      why = "the hand dips under the support";
    } else if (best.tip_excess > 0.0) {
      why = "a fingertip stays off the object";
    } else if (!(best.behind_tip_min > 2.0 * kTouchingDistance)) {
      why = "a segment behind a tip comes within " + FormatNumber(std::round(best.behind_tip_min * 10000) / 10) + " mm";
    } else {
      why = best.nearest + " comes within " + FormatNumber(std::round(best.clearance * 10000) / 10) + " mm";
    }
    result.reason = "no hand pose found in " + std::to_string(evaluations) + " tried: at best " + why;
  }
  return result;
}

}  // namespace pbd

#include "sessions/translation.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <map>

#include "core/chain_ik.h"
#include "core/error.h"
#include "core/functional_mapping.h"
#include "core/grasp_quality.h"
#include "core/grasp_taxonomy.h"
#include "core/puma560.h"
#include "core/surface_sampling.h"
#include "io/assets.h"
#include "io/content_hash.h"
#include "io/model_reference.h"
#include "io/robot_description.h"
#include "sessions/review.h"

namespace pbd {
namespace {

using Clock = std::chrono::steady_clock;

// Every digit of a double (a digest key: equal text ⇔ equal value).
std::string ExactText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::filesystem::path ResolveRobotFile(const std::string& name) {
  if (name.find('/') == std::string::npos && name.find(".json") == std::string::npos) {
    return ResolveAsset("robots/" + name + ".robot.json");
  }
  return name;
}

// The pivot frame of a robot hand in its base frame (Kang §7.7.1), at the mid posture (the palm
// links do not move with the fingers in the bundled hands; for others this fixes one posture).
Eigen::Isometry3d CalcPivotInBase(const RobotModel& hand) {
  const RobotHandDeclaration& decl = *hand.hand();
  const std::vector<Eigen::Isometry3d> X_BL = hand.CalcLinkPoses(hand.MidPositions());
  return X_BL[static_cast<std::size_t>(decl.pivot_link)] * decl.X_LP;
}

// The PUMA 560 parameters of an arm model: Corke's, with the model's flange offset d6 beyond the
// wrist centre (the flange in the frame of the last joint's link, along its z).
Puma560Params Puma560ParamsOf(const RobotModel& arm) {
  Puma560Params params;
  if (arm.num_positions() != 6 || !arm.arm()) return params;
  const RobotArmDeclaration& decl = *arm.arm();
  const int last = arm.joints()[static_cast<std::size_t>(arm.position_joints()[5])].child_link;
  const std::vector<Eigen::Isometry3d> X = arm.CalcLinkPoses(Eigen::VectorXd::Zero(6));
  const Eigen::Isometry3d X_LF =
      X[static_cast<std::size_t>(last)].inverse() * X[static_cast<std::size_t>(decl.flange_link)] * decl.X_LF;
  params.d6 = X_LF.translation().z();
  return params;
}

// Does the model reproduce the closed-form PUMA 560 kinematics (base to flange), up to a fixed
// base offset X_AB0 (a pedestal)?
bool MatchesPuma560(const RobotModel& arm, Eigen::Isometry3d* X_AB0) {
  if (arm.num_positions() != 6 || !arm.arm()) return false;
  const Puma560Params params = Puma560ParamsOf(arm);
  const RobotArmDeclaration& decl = *arm.arm();
  const Puma560Vector q0 = Puma560Vector::Zero();
  const Eigen::Isometry3d X_AF0 = arm.CalcLinkPoses(q0)[static_cast<std::size_t>(decl.flange_link)] * decl.X_LF;
  const Eigen::Isometry3d X_A_B0 = X_AF0 * CalcPuma560Fk(params, q0).inverse();
  const double test_q[3][6] = {{0.3, -0.4, 0.5, 0.2, -0.7, 1.1}, {-1.0, 0.8, -0.6, 1.4, 0.5, -2.0}, {2.0, 0.1, 0.2, -1.0, 1.2, 0.3}};
  for (const auto& values : test_q) {
    Puma560Vector q;
    for (int i = 0; i < 6; ++i) q[i] = values[i];
    const Eigen::Isometry3d X_AF = arm.CalcLinkPoses(q)[static_cast<std::size_t>(decl.flange_link)] * decl.X_LF;
    const Eigen::Isometry3d expected = X_A_B0 * CalcPuma560Fk(params, q);
    if ((X_AF.translation() - expected.translation()).norm() > 1e-6 ||
        (X_AF.linear() - expected.linear()).norm() > 1e-6) {
      return false;
    }
  }
  *X_AB0 = X_A_B0;
  return true;
}

struct ObjectData {
  const TriangleMesh* mesh = nullptr;
  const CollisionObject* collision = nullptr;
  std::vector<OrientedPoint> points_O;
  Eigen::Vector3d p_O_centre = Eigen::Vector3d::Zero();
};

// The table top (W z, m): the lowest corner of any object model's bounds over the recording
// (objects rest on it); +inf without object models.
double CalcTableHeight(const Demonstration& demo, const PipelineInputs& inputs) {
  double z = std::numeric_limits<double>::infinity();
  for (const Frame& f : demo.frames) {
    for (const ObjectPose& p : f.objects) {
      for (std::size_t i = 0; i < inputs.objects.size(); ++i) {
        if (inputs.objects[i].id != p.object_id || inputs.objects[i].mesh.vertices.empty()) continue;
        const MeshBounds b = CalcMeshBounds(inputs.objects[i].mesh);
        for (int c = 0; c < 8; ++c) {  // the bounds' corners: exact for an upright object
          const Eigen::Vector3d v((c & 1) ? b.max.x() : b.min.x(), (c & 2) ? b.max.y() : b.min.y(),
                                  (c & 4) ? b.max.z() : b.min.z());
          z = std::min(z, (p.X_WO * v).z());
        }
      }
    }
  }
  return z;
}

const Eigen::Isometry3d* FindObjectPose(const Frame& frame, const std::string& id) {
  for (const ObjectPose& p : frame.objects) {
    if (p.object_id == id) return &p.X_WO;
  }
  return nullptr;
}

// Smallest distance (m) of a posed robot's collision shapes to the scene at one frame: objects
// (exact where their bounds come within `near`), and the support plane z = table_z for every link
// when not holding. Objects are excluded by index.
class SceneClearance {
 public:
  SceneClearance(const RobotSystem& robot, const ArmHandSystem& system, const Demonstration& demo,
                 const PipelineInputs& inputs, double table_z)
      : robot_(robot), system_(system), demo_(demo), inputs_(inputs), table_z_(table_z) {
    const RobotModel& arm = robot.arm();
    fixed_arm_links_.assign(arm.links().size(), false);
    for (std::size_t l = 0; l < arm.links().size(); ++l) {
      bool moves = false;
      for (int k : arm.CalcPathFromRoot(static_cast<int>(l))) {
        const int j = arm.links()[static_cast<std::size_t>(k)].parent_joint;
        if (j >= 0 && arm.joints()[static_cast<std::size_t>(j)].type != RobotJointType::kFixed) moves = true;
      }
      fixed_arm_links_[l] = !moves;
    }
  }

  std::size_t IndexOf(const std::string& id) const {
    for (std::size_t i = 0; i < inputs_.objects.size(); ++i) {
      if (inputs_.objects[i].id == id) return i;
    }
    return inputs_.objects.size();
  }

  /// The smallest clearance of the arm's fixed links (its base) to every object at every frame.
  double BaseClearance() const {
    PosedRobotHand arm;
    arm.X_WL = system_.arm->CalcLinkPoses(system_.q_arm_home, system_.X_WA);
    arm.links = robot_.arm_collision().links();
    robot_.arm_collision().UpdateShapes(&arm);
    double lowest = std::numeric_limits<double>::infinity();
    for (const Frame& f : demo_.frames) {
      for (const ObjectPose& p : f.objects) {
        const std::size_t i = IndexOf(p.object_id);
        if (i >= inputs_.collision.size() || inputs_.collision[i] == nullptr) continue;
        for (const LinkCollisionShapes& link : arm.links) {
          if (!fixed_arm_links_[static_cast<std::size_t>(link.link)]) continue;
          if (BoundsDistance(link, *inputs_.collision[i], p.X_WO) > kNear) continue;
          lowest = std::min(lowest, CalcLinkObjectProximity(link, *inputs_.collision[i], p.X_WO).distance);
        }
      }
    }
    return lowest;
  }

  /// The object held during the subtask being planned (excluded while holding).
  void SetHeld(std::size_t index) { held_ = index; }

  /// `what` (optional) receives the nearest pair, e.g. "hand link 'index_2' to object 'peg'".
  double operator()(const Eigen::VectorXd& q_arm, const Eigen::VectorXd& q_hand, int frame, bool holding,
                    std::string* what = nullptr, Eigen::Vector3d* away_W = nullptr) const {
    if (away_W != nullptr) away_W->setZero();
    const Frame& f = demo_.frames[static_cast<std::size_t>(frame)];
    const auto note = [&](double value, double before, const PosedRobotHand* posed, const LinkCollisionShapes& link,
                          const std::string& other) {
      if (what != nullptr && value < before) {
        const RobotModel& model = posed == nullptr ? robot_.hand() : robot_.arm();
        *what = std::string(posed == nullptr ? "hand" : "arm") + " link '" +
                model.links()[static_cast<std::size_t>(link.link)].name + "' to " + other;
      }
    };
    double lowest = std::numeric_limits<double>::infinity();
    const std::vector<Eigen::Isometry3d> X_WL_arm = system_.arm->CalcLinkPoses(q_arm, system_.X_WA);
    const Eigen::Isometry3d X_WB = CalcHandBasePose(system_, q_arm);
    const PosedRobotHand hand = robot_.hand_collision().Pose(X_WB, q_hand);
    PosedRobotHand arm;
    arm.X_WL = X_WL_arm;
    arm.links = robot_.arm_collision().links();
    robot_.arm_collision().UpdateShapes(&arm);
    for (const PosedRobotHand* posed : {&hand, static_cast<const PosedRobotHand*>(&arm)}) {
      for (const LinkCollisionShapes& link : posed->links) {
        // The arm's fixed base (its pedestal stands beside the table, on the floor) is checked
        // once, when the base is placed (BaseClearance).
        if (posed == &arm && fixed_arm_links_[static_cast<std::size_t>(link.link)]) continue;
        // The table's plane: always for the arm, for the hand except while it holds the object.
        const PosedRobotHand* tag = posed == &arm ? posed : nullptr;
        if ((posed == &arm || !holding) && std::isfinite(table_z_)) {
          const double c = PlaneClearance(link);
          note(c, lowest, tag, link, "the table");
          if (away_W != nullptr && c < lowest) *away_W = Eigen::Vector3d::UnitZ();
          lowest = std::min(lowest, c);
        }
        for (const ObjectPose& p : f.objects) {
          const std::size_t i = IndexOf(p.object_id);
          if (i >= inputs_.collision.size() || inputs_.collision[i] == nullptr) continue;
          if (holding && i == held_) continue;
          const double bound = BoundsDistance(link, *inputs_.collision[i], p.X_WO);
          double c = bound;
          if (bound <= kNear) {
            const LinkObjectProximity prox = CalcLinkObjectProximity(link, *inputs_.collision[i], p.X_WO);
            c = prox.distance;
            if (away_W != nullptr && c < lowest) *away_W = prox.n_W;
          }
          note(c, lowest, tag, link, "object '" + p.object_id + "'");
          lowest = std::min(lowest, c);
        }
      }
    }
    return lowest;
  }

 private:
  // m: exact distances only where the bounds come this close. The bound is a lower bound of the
  // distance, so 0 decides every collision exactly; the clearance reported above 0 is then a lower
  // bound (docs/translator.md "Collision checking").
  static constexpr double kNear = 0.0;
  static constexpr double kTableContactAllowance = 0.002;  // m: a finger may touch the table

  double PlaneClearance(const LinkCollisionShapes& link) const {
    double lowest = std::numeric_limits<double>::infinity();
    for (const FingerSegment& s : link.segments) {
      lowest = std::min({lowest, s.p_A.z() - s.radius_a - table_z_, s.p_B.z() - s.radius_b - table_z_});
    }
    // A hand link may rest on the table within the grasp's contact tolerance.
    if (link.role != RobotLinkRole::kOther) lowest += kTableContactAllowance;
    for (const ConvexPolyhedron& p : link.polyhedra) {
      for (const Eigen::Vector3d& v : p.vertices) lowest = std::min(lowest, v.z() - table_z_);
    }
    return lowest;
  }

  // A lower bound of the link-to-object distance: the link's shapes' distance to the object's bounds.
  static double BoundsDistance(const LinkCollisionShapes& link, const CollisionObject& object,
                               const Eigen::Isometry3d& X_WO) {
    const Eigen::Isometry3d X_OW = X_WO.inverse();
    double lowest = std::numeric_limits<double>::infinity();
    for (const FingerSegment& s : link.segments) {
      // The segment cut into pieces ≤ 1 cm: each piece is within half its length of its midpoint.
      const Eigen::Vector3d a = X_OW * s.p_A;
      const Eigen::Vector3d b = X_OW * s.p_B;
      const double r = std::max(s.radius_a, s.radius_b);
      const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.01)));
      const double half = 0.5 * (b - a).norm() / pieces;
      for (int k = 0; k < pieces; ++k) {
        const Eigen::Vector3d mid = a + ((k + 0.5) / pieces) * (b - a);
        lowest = std::min(lowest, object.CalcBoundsDistance(mid) - half - r);
      }
    }
    for (const ConvexPolyhedron& p : link.polyhedra) {
      for (const Eigen::Vector3d& v : p.vertices) {
        // Any point of a convex polyhedron is within its diameter of a vertex; vertices alone are
        // a bound only together with the diameter.
        lowest = std::min(lowest, object.CalcBoundsDistance(X_OW * v) - PolyhedronDiameter(p));
      }
    }
    return lowest;
  }

  static double PolyhedronDiameter(const ConvexPolyhedron& p) {
    double d = 0;
    for (std::size_t i = 0; i < p.vertices.size(); ++i) {
      for (std::size_t j = i + 1; j < p.vertices.size(); ++j) d = std::max(d, (p.vertices[i] - p.vertices[j]).norm());
    }
    return d;
  }

  const RobotSystem& robot_;
  const ArmHandSystem& system_;
  const Demonstration& demo_;
  const PipelineInputs& inputs_;
  double table_z_ = 0;
  std::vector<bool> fixed_arm_links_;
  std::size_t held_ = std::numeric_limits<std::size_t>::max();
};

}  // namespace

std::unique_ptr<RobotSystem> RobotSystem::Load(const RobotSystemOptions& options) {
  std::unique_ptr<RobotSystem> robot(new RobotSystem());
  robot->options_ = options;
  const std::filesystem::path arm_path = ResolveRobotFile(options.arm);
  const std::filesystem::path hand_path = ResolveRobotFile(options.hand);
  robot->arm_ = std::make_unique<RobotModel>(LoadRobot(arm_path));
  robot->hand_ = std::make_unique<RobotModel>(LoadRobot(hand_path));
  if (!robot->arm_->arm()) {
    throw InputError(arm_path.string() + ": arm: expected an arm declaration (flange link), got none");
  }
  if (!robot->hand_->hand()) {
    throw InputError(hand_path.string() + ": hand: expected a hand declaration (fingers, palm, pivot), got none");
  }
  if (!(options.mount_standoff >= 0) || !std::isfinite(options.mount_standoff)) {
    throw InputError("robot system: mount standoff: expected a finite distance ≥ 0 m, got " +
                     FormatNumber(options.mount_standoff));
  }
  robot->arm_name_ = robot->arm_->name();
  robot->hand_name_ = robot->hand_->name();
  robot->hand_collision_ = std::make_unique<RobotCollisionModel>(RobotCollisionModel::Make(*robot->hand_));
  robot->arm_collision_ = std::make_unique<RobotCollisionModel>(RobotCollisionModel::Make(*robot->arm_));
  // Mounts (docs/translator.md "Mounting the hand"): the flange on one side s of the hand, facing
  // it (flange z = −s), `mount_standoff` beyond the hand's extent on that side at mid posture.
  const Eigen::Isometry3d X_BP = CalcPivotInBase(*robot->hand_);
  const Eigen::Matrix3d& R = X_BP.linear();
  const RobotModel& hand = *robot->hand_;
  const std::vector<Eigen::Isometry3d> X_BL = hand.CalcLinkPoses(hand.MidPositions());
  struct MountSide {
    const char* name;
    Eigen::Vector3d side_B;     // s, unit, in B
    Eigen::Vector3d x_axis_B;   // the flange's x, ⟂ s
  };
  const MountSide sides[3] = {{"wrist", -R.col(0), R.col(2)}, {"back", -R.col(2), R.col(0)}, {"thumb-side", -R.col(1), R.col(2)}};
  bool known = options.mount.empty();
  for (const MountSide& m : sides) {
    if (!options.mount.empty() && options.mount != m.name) continue;
    known = true;
    double extent = 0;
    for (std::size_t l = 0; l < X_BL.size(); ++l) {
      extent = std::max(extent, (X_BL[l].translation() - X_BP.translation()).dot(m.side_B));
    }
    for (const RobotFinger& f : hand.hand()->fingers) {
      extent = std::max(extent, (X_BL[static_cast<std::size_t>(f.tip_link)] * f.p_LT - X_BP.translation()).dot(m.side_B));
    }
    Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
    X_BF.linear().col(2) = -m.side_B;
    X_BF.linear().col(0) = m.x_axis_B;
    X_BF.linear().col(1) = X_BF.linear().col(2).cross(m.x_axis_B);
    X_BF.translation() = X_BP.translation() + (extent + options.mount_standoff) * m.side_B;
    robot->mounts_.emplace_back(m.name, X_BF.inverse());
  }
  if (!known) {
    throw InputError("robot system: mount '" + options.mount + "': expected one of wrist, back, thumb-side");
  }
  Eigen::Isometry3d X_AB0;
  robot->closed_form_ik_ = MatchesPuma560(*robot->arm_, &X_AB0);
  return robot;
}

ArmHandSystem RobotSystem::MakeArmHandSystem(const Eigen::Isometry3d& X_WA, int mount) const {
  PBD_DEMAND(mount >= 0 && mount < static_cast<int>(mounts_.size()));
  ArmHandSystem system;
  system.arm = arm_.get();
  system.hand = hand_.get();
  system.X_WA = X_WA;
  system.X_FB = mounts_[static_cast<std::size_t>(mount)].second;
  system.q_arm_home = arm_->MidPositions();
  const RobotModel* arm = arm_.get();
  if (closed_form_ik_) {
    Eigen::Isometry3d X_AB0;
    MatchesPuma560(*arm_, &X_AB0);
    // A comfortable PUMA home: elbow up, wrist down over the table.
    Puma560Vector home;
    home << 0, DegToRad(-30), DegToRad(-150), 0, DegToRad(-45), 0;  // forearm forward, wrist pointing down
    system.q_arm_home = home;
    const Eigen::Isometry3d X_B0A = X_AB0.inverse();
    Puma560Params params = Puma560ParamsOf(*arm_);
    // The model's limits rule (they are what WithinLimits checks).
    params.lower = arm_->LowerLimits();
    params.upper = arm_->UpperLimits();
    system.ik = [X_B0A, params](const Eigen::Isometry3d& X_AF, const Eigen::VectorXd& q_near) -> std::optional<Eigen::VectorXd> {
      const Puma560IkSolutions solutions = CalcPuma560Ik(params, X_B0A * X_AF);
      const std::optional<Puma560Solution> best = SelectNearestPuma560Solution(solutions, q_near.head<6>());
      if (!best) return std::nullopt;
      return Eigen::VectorXd(best->q);
    };
  } else {
    const RobotArmDeclaration decl = *arm_->arm();
    system.ik = [arm, decl](const Eigen::Isometry3d& X_AF, const Eigen::VectorXd& q_near) -> std::optional<Eigen::VectorXd> {
      const ChainIkResult r = SolveChainIkPose(*arm, decl.flange_link, decl.X_LF, X_AF, q_near);
      if (!r.converged || r.max_position_residual > 1e-5 || r.max_orientation_residual > 1e-4) return std::nullopt;
      return r.q;
    };
  }
  return system;
}

Eigen::Isometry3d CalcHumanToRobotHand(const HandModel& human, const RobotModel& hand) {
  const HandPose pose = human.CalcForwardKinematics(HandJoints::Zero());
  const Eigen::Vector3d z = pose.n_HP.normalized();
  // Thumb base (CMC) to the middle finger's MCP, in the palm plane: "from the thumb to the fingers".
  const Eigen::Vector3d across = pose.p_HJ[2][0] - pose.p_HJ[0][0];
  Eigen::Vector3d x = across - across.dot(z) * z;
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX() - z.x() * z;
  x.normalize();
  Eigen::Isometry3d X_HP = Eigen::Isometry3d::Identity();
  X_HP.linear().col(0) = x;
  X_HP.linear().col(1) = z.cross(x);
  X_HP.linear().col(2) = z;
  // Kang §7.7.1: the pivot is "a point on the surface of the palm between the fingers" — on the
  // human palm, the point of its volar plane (through p_HP) at the MCP row, midway across it.
  X_HP.translation() = pose.p_HP;
  X_HP.translation().x() = 0.5 * (pose.p_HJ[1][0].x() + pose.p_HJ[4][0].x());
  return X_HP * CalcPivotInBase(hand).inverse();
}

TaskTranslation TranslateTask(const RobotSystem& robot, const PipelineInputs& inputs, const SessionResults& results,
                              const TranslationParams& params, const TranslationReuse* reuse,
                              TranslationRunReport* report) {
  TaskTranslation out;
  out.arm_name = robot.arm_name();
  out.hand_name = robot.hand_name();
  TranslationRunReport local_report;
  TranslationRunReport& run = report != nullptr ? *report : local_report;
  run = {};
  if (reuse != nullptr) {
    out.robot_digest = reuse->robot_digest;
    // The plan reads the robot and every human result (the recording, the overrides, the
    // parameters, pbd: the human digest) — and nothing else (the defaults of TranslationParams
    // are pbd's, in its version).
    out.plan_digest = CalcContentHash(std::string("plan|").append(reuse->robot_digest).append("|").append(reuse->human_digest));
  }
  const TaskTranslation* previous =
      reuse != nullptr && reuse->previous != nullptr && reuse->previous->robot_digest == reuse->robot_digest ? reuse->previous
                                                                                                             : nullptr;
  const Demonstration demo = MakeDemonstrationWithObjectMotion(inputs.demo, results);
  const int n = static_cast<int>(demo.frames.size());
  std::map<std::size_t, ObjectData> objects;
  const auto object_data = [&](std::size_t i) -> const ObjectData& {
    auto it = objects.find(i);
    if (it != objects.end()) return it->second;
    ObjectData d;
    d.mesh = &inputs.objects[i].mesh;
    d.collision = inputs.collision[i].get();
    SurfaceSamplingParams sampling;
    sampling.spacing = params.surface_spacing;
    d.points_O = CalcOrientedSurfacePoints(*d.mesh, sampling);
    const MeshBounds b = CalcMeshBounds(*d.mesh);
    d.p_O_centre = 0.5 * (b.min + b.max);
    return objects.emplace(i, std::move(d)).first->second;
  };
  const Eigen::Isometry3d X_HB = CalcHumanToRobotHand(inputs.hand, robot.hand());
  const double table_z = CalcTableHeight(demo, inputs);
  const Eigen::VectorXd q_open = CalcExtendedPosture(robot.hand());

  PlanInput plan_input;
  for (const Frame& f : demo.frames) {
    plan_input.t.push_back(f.t);
    plan_input.X_WH.push_back(f.X_WH);
  }
  std::string failure;
  for (const SubtaskResult& sub : results.subtasks) {
    SubtaskTranslation st;
    st.subtask = sub.subtask;
    st.object_id = sub.object.id;
    st.grasp_label = GraspTypeId(sub.label.type);
    const auto start = Clock::now();
    std::size_t object_index = inputs.objects.size();
    for (std::size_t i = 0; i < inputs.objects.size(); ++i) {
      if (inputs.objects[i].id == sub.object.id) object_index = i;
    }
    if (sub.ungrasp_frame >= n || sub.grasp_frame < 0 || sub.grasp_frame >= sub.ungrasp_frame) {
      throw InputError("translator: subtask " + std::to_string(sub.subtask) + ": frames " +
                       std::to_string(sub.grasp_frame) + ".." + std::to_string(sub.ungrasp_frame) +
                       ": expected inside the recording's " + std::to_string(n) + " frames");
    }
    if (reuse != nullptr) {
      // What this mapping reads: the robot, the subtask's own inputs, the label in force, where
      // the object is at the recognition frame (earlier subtasks may have moved it) and the table.
      std::string key = "mapping|";
      for (const std::string& part : {reuse->robot_digest, sub.input_digest, st.grasp_label,
                                      std::to_string(sub.label.n_fingers), ExactText(table_z)}) {
        key.append(part).append("|");
      }
      // ... and where it is released (the hand keeps above the table there too).
      for (int frame : {sub.grasp ? sub.grasp->frame : -1, sub.ungrasp_frame}) {
        if (frame < 0 || frame >= n) continue;
        if (const Eigen::Isometry3d* X = FindObjectPose(demo.frames[static_cast<std::size_t>(frame)], sub.object.id)) {
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 4; ++c) key.append(",").append(ExactText(X->matrix()(r, c)));
          }
        }
      }
      st.input_digest = CalcContentHash(key);
    }
    const SubtaskTranslation* stored = nullptr;
    if (previous != nullptr) {
      for (const SubtaskTranslation& p : previous->subtasks) {
        if (p.subtask == sub.subtask && p.input_digest == st.input_digest) stored = &p;
      }
    }
    if (stored != nullptr) {
      st = *stored;
      st.mapping_ms = 0;
      run.reused.push_back(sub.subtask);
    } else if (sub.object.id.empty() || object_index == inputs.objects.size() || inputs.collision[object_index] == nullptr) {
      st.grasp.feasible = false;
      st.grasp.reason = "no grasped object with a model";
    } else if (!sub.grasp) {
      st.grasp.feasible = false;
      st.grasp.reason = "no recognised grasp";
    } else {
      const GraspRecognition& rec = *sub.grasp;
      st.grasp_frame = rec.frame;
      const ObjectData& obj = object_data(object_index);
      const Eigen::Isometry3d* X_WO = FindObjectPose(demo.frames[static_cast<std::size_t>(rec.frame)], sub.object.id);
      if (X_WO == nullptr) {
        st.grasp.feasible = false;
        st.grasp.reason = "object '" + sub.object.id + "' has no pose at the recognition frame";
      } else {
        const FunctionalMapping mapping = MapVirtualFingers(*robot.hand().hand(), rec.best);
        if (IsPowerGrasp(sub.label.type)) {
          PowerGraspObject object;
          object.collision = obj.collision;
          object.points = &obj.points_O;
          object.X_WO = *X_WO;
          if (std::isfinite(table_z)) object.support_z = table_z;
          PowerGraspCue cue;
          // Kang §7.7.2: ΔT = T_g T_{g−k}^{-1} with k = 2 — at the recording's rate. The hand is
          // nearly still around g (it is grasping), so at higher rates 2 frames give noise: k grows
          // until the hand had moved ≥ kMinApproachTravel (docs/translator.md "Approach vector").
          constexpr double kMinApproachTravel = 0.02;  // m
          cue.X_WH_grasp = demo.frames[static_cast<std::size_t>(rec.frame)].X_WH;
          const Eigen::Vector3d p_g = demo.frames[static_cast<std::size_t>(sub.grasp_frame)].X_WH.translation();
          int k = std::max(sub.grasp_frame - 2, 0);
          while (k > 0 && (demo.frames[static_cast<std::size_t>(k)].X_WH.translation() - p_g).norm() < kMinApproachTravel) --k;
          cue.X_WH_before = demo.frames[static_cast<std::size_t>(k)].X_WH;
          // The approach direction from g−k to g, carried to the recognition frame's pose.
          cue.X_WH_before.translation() = cue.X_WH_grasp.translation() - (p_g - demo.frames[static_cast<std::size_t>(k)].X_WH.translation());
          cue.X_HB = X_HB;
          st.grasp = CalcPowerGrasp(robot.hand_collision(), mapping, object, cue, params.power);
        } else {
          // The hand keeps above the table where it grasps and, holding the object, where it lets
          // go (docs/translator.md "Precision grasps and the scene").
          PrecisionGraspParams precision = params.precision;
          if (std::isfinite(table_z)) precision.support_z = table_z;
          const auto others_at = [&](int frame) {
            std::vector<PrecisionGraspParams::Obstacle> others;
            for (std::size_t i = 0; i < inputs.objects.size(); ++i) {
              if (i == object_index || inputs.collision[i] == nullptr) continue;
              if (const Eigen::Isometry3d* X = FindObjectPose(demo.frames[static_cast<std::size_t>(frame)], inputs.objects[i].id)) {
                others.push_back({inputs.collision[i].get(), *X, inputs.objects[i].id});
              }
            }
            return others;
          };
          precision.obstacles = others_at(rec.frame);
          if (const Eigen::Isometry3d* X_WO_u = FindObjectPose(demo.frames[static_cast<std::size_t>(sub.ungrasp_frame)], sub.object.id)) {
            precision.also_X_WO.push_back({*X_WO_u, "release", others_at(sub.ungrasp_frame)});
          }
          st.grasp = CalcPrecisionGrasp(robot.hand(), mapping, rec.contacts, *obj.collision, obj.points_O, *X_WO,
                                        obj.p_O_centre, precision)
                         .grasp;
        }
      }
    }
    if (stored == nullptr) run.remapped.push_back(sub.subtask);
    st.mapping_ms = MsSince(start);
    if (!st.grasp.feasible && failure.empty()) {
      failure = "subtask " + std::to_string(sub.subtask) + ": grasp mapping infeasible: " + st.grasp.reason;
    }
    // The planner's subtask: the grasp moved from the recognition frame to the grasp frame with the object.
    SubtaskPlanInput si;
    si.subtask = sub.subtask;
    si.grasp_frame = sub.grasp_frame;
    si.ungrasp_frame = sub.ungrasp_frame;
    si.object_id = sub.object.id;
    si.grasp = st.grasp;
    si.q_hand_open = q_open;
    if (st.grasp.feasible && st.grasp.kind == RobotGraspKind::kPrecision) {
      // A fingertip grasp opens a quarter of the way to the extended posture, not all the way:
      // the fingers clear the object yet stay near it, so a grasp low on an object does not swing
      // them through the table (docs/translator.md "From a session").
      si.q_hand_open = st.grasp.q + 0.25 * (q_open - st.grasp.q);
    }
    if (st.grasp.feasible) {
      for (int f = sub.grasp_frame; f <= sub.ungrasp_frame; ++f) {
        const Eigen::Isometry3d* X = FindObjectPose(demo.frames[static_cast<std::size_t>(f)], sub.object.id);
        si.X_WO.push_back(X != nullptr ? *X : si.X_WO.empty() ? Eigen::Isometry3d::Identity() : si.X_WO.back());
      }
      const Eigen::Isometry3d& X_WO_r = *FindObjectPose(demo.frames[static_cast<std::size_t>(st.grasp_frame)], sub.object.id);
      si.grasp.X_WB = si.X_WO.front() * X_WO_r.inverse() * st.grasp.X_WB;
      for (const RepetitiveMotionSummary& r : sub.repetitive_motion) {
        ScrewHint h;
        h.first_frame = std::max(r.first_frame, sub.grasp_frame);
        h.last_frame = std::min(r.last_frame, sub.ungrasp_frame);
        h.turns = r.turns;
        h.frequency_hz = r.frequency_hz;
        h.axis_W = r.axis_W;
        if (h.last_frame > h.first_frame) si.screw_hints.push_back(h);
      }
    } else {
      si.X_WO.assign(static_cast<std::size_t>(sub.ungrasp_frame - sub.grasp_frame + 1), Eigen::Isometry3d::Identity());
    }
    plan_input.subtasks.push_back(si);
    out.subtasks.push_back(std::move(st));
  }
  if (!failure.empty()) {
    out.plan.feasible = false;
    out.plan.reason = failure;
    return out;
  }
  if (plan_input.subtasks.empty()) {
    out.plan.feasible = false;
    out.plan.reason = "no subtasks to plan";
    return out;
  }
  if (previous != nullptr && run.remapped.empty() && previous->plan_digest == out.plan_digest) {
    // Nothing the plan read has changed: the stored plan stands.
    out.X_WA = previous->X_WA;
    out.arm_placed_automatically = previous->arm_placed_automatically;
    out.mount = previous->mount;
    out.mount_index = previous->mount_index;
    out.plan = previous->plan;
    run.replanned = false;
    return out;
  }

  // Arm placement (docs/translator.md "Arm placement"): the given base, else the best of a ring of
  // bases around the task (12 azimuths × 3 distances × 3 heights, each facing the task's centre):
  // the one from which every grasp, approach start and release pose is reachable with the largest
  // smallest joint-limit margin (a fraction of each joint's range).
  const auto start = Clock::now();
  std::vector<Eigen::Isometry3d> bases;
  if (robot.options().X_WA) {
    bases.push_back(*robot.options().X_WA);
  } else {
    out.arm_placed_automatically = true;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const SubtaskPlanInput& s : plan_input.subtasks) centre += s.grasp.X_WB.translation();
    centre /= static_cast<double>(plan_input.subtasks.size());
    for (int a = 0; a < 12; ++a) {
      const double azimuth = a * M_PI / 6.0;
      for (double distance : {0.45, 0.30, 0.60}) {
        for (double up : {0.30, 0.45, 0.60}) {
          // Heights above the table (the shoulder clear of it), else above the grasps' centre.
          const double z = (std::isfinite(table_z) ? table_z : centre.z()) + up;
          Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
          X.translation() = Eigen::Vector3d(centre.x() + distance * std::cos(azimuth),
                                            centre.y() + distance * std::sin(azimuth), z);
          X.linear() = Eigen::AngleAxisd(azimuth + M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // facing the centre
          bases.push_back(X);
        }
      }
    }
  }
  const RobotHandDeclaration& decl = *robot.hand().hand();
  const Eigen::Isometry3d X_BPivot =
      robot.hand().CalcLinkPoses(robot.hand().MidPositions())[static_cast<std::size_t>(decl.pivot_link)] * decl.X_LP;
  const Eigen::VectorXd lower = robot.arm().LowerLimits();
  const Eigen::VectorXd range = robot.arm().UpperLimits() - lower;
  struct Candidate {
    int mount;
    Eigen::Isometry3d X_WA;
    double margin;
  };
  std::vector<Candidate> candidates;
  int reaching = 0, base_clear = 0, clear = 0;
  std::string first_collision;
  double best_failure = -std::numeric_limits<double>::infinity();
  for (int mount = 0; mount < static_cast<int>(robot.mounts().size()); ++mount) {
  for (const Eigen::Isometry3d& X_WA : bases) {
    const ArmHandSystem system = robot.MakeArmHandSystem(X_WA, mount);
    bool ok = true;
    double margin = 1;
    Eigen::VectorXd q = system.q_arm_home;
    struct KeyState {
      Eigen::VectorXd q_arm;
      const SubtaskPlanInput* subtask;
      bool holding;
      int frame;
      const char* what;  // which key pose, for the reason
    };
    std::vector<KeyState> keys;
    for (const SubtaskPlanInput& s : plan_input.subtasks) {
      const Eigen::Isometry3d X_OB = s.X_WO.front().inverse() * s.grasp.X_WB;
      const Eigen::Isometry3d at[2] = {s.grasp.X_WB, s.X_WO.back() * X_OB};  // grasp, release
      for (int which = 0; which < 2 && ok; ++which) {
        Eigen::Isometry3d X_WB_pre = at[which];
        X_WB_pre.translation() -= params.plan.approach_distance * (at[which].linear() * X_BPivot.linear().col(2));
        const Eigen::Isometry3d targets[2] = {at[which], X_WB_pre};
        for (int t = 0; t < 2; ++t) {
          const std::optional<Eigen::VectorXd> sol = system.ik(X_WA.inverse() * targets[t] * system.X_FB.inverse(), q);
          if (!sol) {
            ok = false;
            break;
          }
          q = *sol;
          static constexpr const char* kKeyName[2][2] = {{"grasp", "approach start"}, {"release", "depart start"}};
          keys.push_back({q, &s, t == 0, which == 0 ? s.grasp_frame : s.ungrasp_frame, kKeyName[which][t]});
          for (int j = 0; j < q.size(); ++j) {
            margin = std::min(margin, std::min(q[j] - lower[j], lower[j] + range[j] - q[j]) / range[j]);
          }
        }
      }
      if (!ok) break;
    }
    if (!ok) continue;
    ++reaching;
    // The base clear of the objects, and the arm and hand clear of the scene at every key state.
    SceneClearance check(robot, system, demo, inputs, table_z);
    if (check.BaseClearance() <= 0.0) continue;
    ++base_clear;
    // The candidate whose worst key state is the least bad names the obstacle in the reason.
    double worst = std::numeric_limits<double>::infinity();
    std::string worst_what;
    for (const KeyState& k : keys) {
      check.SetHeld(check.IndexOf(k.subtask->object_id));
      const Eigen::VectorXd& q_hand = k.holding ? k.subtask->grasp.q : k.subtask->q_hand_open;
      std::string what;
      const double c = check(k.q_arm, q_hand, k.frame, k.holding, &what);
      if (c < worst) {
        worst = c;
        char mm[32];
        std::snprintf(mm, sizeof mm, "%.1f", c * 1000.0);
        worst_what = "at the " + std::string(k.what) + " of subtask " +
                     std::to_string(k.subtask->subtask) + " (frame " + std::to_string(k.frame) + "), " + what + ": " +
                     mm + " mm";
      }
      if (c < params.plan.min_clearance) ok = false;
    }
    if (!ok && worst > best_failure) {
      best_failure = worst;
      first_collision = "the best candidate, " + worst_what;
    }
    if (!ok) continue;
    ++clear;
    candidates.push_back({mount, X_WA, margin});
  }
  }
  if (candidates.empty()) {
    out.plan.feasible = false;
    out.plan.reason = (robot.options().X_WA ? std::string("the arm's given base does not serve the task")
                                            : std::string("no arm base placement serves the task")) +
                      ": of " + std::to_string(bases.size() * robot.mounts().size()) + " base and mount choice(s), " +
                      std::to_string(reaching) + " reach every grasp, release and approach pose, " +
                      std::to_string(base_clear) + " of those stand clear of the objects, " + std::to_string(clear) +
                      " keep the arm and hand clear of the scene there" +
                      (first_collision.empty() ? std::string() : " (" + first_collision + ")");
    out.planning_ms = MsSince(start);
    return out;
  }
  // The first mount that serves; within it the largest joint-limit margin first. Up to
  // kMaxPlanAttempts candidates are planned in full; the first feasible plan is kept, else the
  // first one's failure is reported.
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.mount != b.mount ? a.mount < b.mount : a.margin > b.margin;
  });
  constexpr std::size_t kMaxPlanAttempts = 4;
  std::vector<std::size_t> held_at(static_cast<std::size_t>(n), std::numeric_limits<std::size_t>::max());
  for (std::size_t attempt = 0; attempt < std::min(kMaxPlanAttempts, candidates.size()); ++attempt) {
    const Candidate& c = candidates[attempt];
    ArmHandSystem system = robot.MakeArmHandSystem(c.X_WA, c.mount);
    // The start ("ready") configuration: the hand 0.25 m above the first grasp, its orientation —
    // or, where the arm cannot reach that, the highest of 0.20, 0.15, 0.10 m it can (else the arm's
    // home). Solved near the first grasp's configuration, so the start is on the grasp's IK branch.
    if (const std::optional<Eigen::VectorXd> q_grasp = system.ik(
            c.X_WA.inverse() * plan_input.subtasks.front().grasp.X_WB * system.X_FB.inverse(), system.q_arm_home)) {
      for (const double height : {0.25, 0.20, 0.15, 0.10}) {
        Eigen::Isometry3d X_WB_ready = plan_input.subtasks.front().grasp.X_WB;
        X_WB_ready.translation().z() += height;
        if (const std::optional<Eigen::VectorXd> ready =
                system.ik(c.X_WA.inverse() * X_WB_ready * system.X_FB.inverse(), *q_grasp)) {
          system.q_arm_home = *ready;
          break;
        }
      }
    }
    SceneClearance scene(robot, system, demo, inputs, table_z);
    // The held object changes per subtask: the clearance looks it up by the subtask the frame is in.
    for (const SubtaskPlanInput& s : plan_input.subtasks) {
      const std::size_t i = scene.IndexOf(s.object_id);
      for (int f = s.grasp_frame; f <= s.ungrasp_frame; ++f) held_at[static_cast<std::size_t>(f)] = i;
    }
    std::string last_collision;
    const double min_clearance = params.plan.min_clearance;
    ClearanceFunction clearance = [&](const Eigen::VectorXd& q_arm, const Eigen::VectorXd& q_hand, int frame,
                                      bool holding, Eigen::Vector3d* away_W) {
      scene.SetHeld(held_at[static_cast<std::size_t>(frame)]);
      std::string what;
      const double c = scene(q_arm, q_hand, frame, holding, &what, away_W);
      if (c < min_clearance) last_collision = what;
      return c;
    };
    RobotPlan plan = PlanRobotTask(system, plan_input, clearance, params.plan);
    if (!plan.feasible && plan.reason.find("collision") != std::string::npos && !last_collision.empty()) {
      plan.reason += ": " + last_collision;
    }
    if (attempt == 0 || plan.feasible) {
      out.plan = std::move(plan);
      out.X_WA = c.X_WA;
      out.mount_index = c.mount;
      out.mount = robot.mounts()[static_cast<std::size_t>(c.mount)].first;
    }
    if (out.plan.feasible) break;
  }
  out.planning_ms = MsSince(start);
  return out;
}

void CheckTranslationFits(const RobotSystem& robot, const TaskTranslation& t, const std::string& source) {
  const int arm_n = robot.arm().num_positions();
  const int hand_n = robot.hand().num_positions();
  const auto fail = [&](const std::string& what) {
    throw InputError(source + ": " + what + " (" + robot.arm_name() + ": " + std::to_string(arm_n) + " positions, " +
                     robot.hand_name() + ": " + std::to_string(hand_n) + ")");
  };
  if (t.mount_index < 0 || t.mount_index >= static_cast<int>(robot.mounts().size())) fail("mount index out of range");
  for (const SubtaskTranslation& s : t.subtasks) {
    if (s.grasp.feasible && s.grasp.q.size() != hand_n) {
      fail("subtask " + std::to_string(s.subtask) + ": the grasp has " + std::to_string(s.grasp.q.size()) + " hand positions");
    }
    for (const RobotContact& c : s.grasp.contacts) {
      if (c.link < -1 || c.link >= static_cast<int>(robot.hand().links().size())) {
        fail("subtask " + std::to_string(s.subtask) + ": a contact names link " + std::to_string(c.link));
      }
    }
  }
  for (const TrajectoryPoint& p : t.plan.points) {
    if (p.q_arm.size() != arm_n || p.q_hand.size() != hand_n) fail("a trajectory state does not have one position per joint");
  }
}

RobotSystemOptions ResolveRobotTarget(const RobotTarget& target, const std::filesystem::path& session_dir,
                                      const std::string& source, const std::string& field) {
  const auto resolve = [&](const std::string& name, const char* which) {
    if (name.find('/') == std::string::npos && name.find(".json") == std::string::npos) return name;  // bundled
    return ResolveSessionPath(session_dir, name, source, field + "." + which).string();
  };
  RobotSystemOptions o;
  o.arm = resolve(target.arm, "arm");
  o.hand = resolve(target.hand, "hand");
  o.mount = target.mount;
  if (target.arm_base) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = *target.arm_base;
    o.X_WA = X;
  }
  return o;
}

std::string CalcRobotDigest(const RobotTarget& target, const RobotSystemOptions& resolved) {
  std::string key = "robot|";
  for (const std::string& part : {target.arm, target.hand, target.mount}) key.append(part).append("|");
  if (target.arm_base) {
    for (int i = 0; i < 3; ++i) key.append(ExactText((*target.arm_base)[i])).append(",");
  }
  for (const std::string& name : {resolved.arm, resolved.hand}) {
    for (const std::filesystem::path& file : ListRobotFiles(ResolveRobotFile(name))) {
      key.append("|").append(file.filename().string()).append("=").append(CalcFileHash(file));
    }
  }
  return CalcContentHash(key);
}

}  // namespace pbd

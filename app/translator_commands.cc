#include "app/translator_commands.h"

#include <iostream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "io/commands_json.h"
#include "io/file_util.h"
#include "render/renderer.h"
#include "sessions/translation_views.h"
#include "sessions/workflow.h"

namespace pbd::app {

struct TranslatorCommands {
  CLI::App* plan = nullptr;
  std::string session, out, arm = "puma560", hand = "utah_mit_hand", arm_base, mount, renderer = "egl";
  bool no_images = false;
};

RobotSystemOptions MakeRobotSystemOptions(const std::string& arm, const std::string& hand, const std::string& arm_base,
                                          const std::string& mount) {
  RobotSystemOptions o;
  o.arm = arm;
  o.hand = hand;
  o.mount = mount;
  if (!arm_base.empty()) {
    std::vector<double> v;
    std::stringstream ss(arm_base);
    std::string item;
    while (std::getline(ss, item, ',')) {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != item.size() || item.empty() || !std::isfinite(x)) {
        throw InputError("--arm-base '" + arm_base + "': expected x,y,z in metres, got '" + item + "'");
      }
      v.push_back(x);
    }
    if (v.size() != 3) throw InputError("--arm-base '" + arm_base + "': expected x,y,z in metres (3 numbers)");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    o.X_WA = X;
  }
  return o;
}

std::vector<RobotTarget> MakeRobotTargets(const std::vector<std::string>& hands, const std::string& arm,
                                          const std::string& arm_base, const std::string& mount) {
  std::vector<RobotTarget> targets;
  for (const std::string& hand : hands) {
    if (hand.empty()) throw InputError("--robot: expected robot hands (bundled names or robot files), got an empty name");
    const RobotSystemOptions o = MakeRobotSystemOptions(arm, hand, arm_base, mount);
    RobotTarget t;
    t.arm = arm;
    t.hand = hand;
    t.mount = mount;
    if (o.X_WA) t.arm_base = o.X_WA->translation();
    targets.push_back(t);
  }
  return targets;
}

std::shared_ptr<TranslatorCommands> AddTranslatorCommands(CLI::App* app) {
  auto c = std::make_shared<TranslatorCommands>();
  c->plan = app->add_subcommand(
      "plan", "Map a session's grasps onto a robot hand and plan the arm's motion (Kang §7), for review before acceptance.");
  c->plan->add_option("session", c->session, "Session file")->required();
  c->plan->add_option("-o,--out", c->out, "Folder for plan.json and the grasp images (none: summary only)");
  c->plan->add_option("--arm", c->arm, "Arm: a robot file or a bundled name (puma560)")->capture_default_str();
  c->plan->add_option("--hand", c->hand,
                      "Hand: a robot file or a bundled name (utah_mit_hand, salisbury_hand, parallel_jaw_gripper)")
      ->capture_default_str();
  c->plan->add_option("--arm-base", c->arm_base, "Arm base position x,y,z in W (m); default: placed automatically");
  c->plan->add_option("--mount", c->mount, "How the hand sits on the flange: wrist, back or thumb-side (default: the first that serves)");
  c->plan->add_option("--renderer", c->renderer, "egl or embree")->capture_default_str();
  c->plan->add_flag("--no-images", c->no_images, "Write plan.json only");
  return c;
}

int RunTranslatorCommand(const TranslatorCommands& c) {
  if (!c.plan->parsed()) return -1;
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load(MakeRobotSystemOptions(c.arm, c.hand, c.arm_base, c.mount));
  const StoredSession stored = LoadSession(c.session);
  const PipelineInputs inputs = LoadSessionInputs(stored);
  const TaskTranslation t = TranslateTask(*robot, inputs, stored.session.results);
  std::cout << "robot: " << t.arm_name << " + " << t.hand_name << (robot->closed_form_ik() ? " (closed-form arm IK)" : " (numerical arm IK)")
            << "\n";
  // Manipulability √det(JJᵀ) spans many decades (12 contact rows of metre-scale entries: ~1e-14),
  // and is 0 when the contact rows outnumber the joints: three significant digits, not a fixed point.
  const auto FormatSignificant = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    return std::string(text);
  };
  for (const SubtaskTranslation& st : t.subtasks) {
    std::cout << "subtask " << st.subtask << ": " << st.grasp_label << " on '" << st.object_id << "' → "
              << RobotGraspKindName(st.grasp.kind) << " grasp, ";
    if (st.grasp.feasible) {
      std::cout << st.grasp.contacts.size() << " contacts, ε " << FormatFixed(st.grasp.quality.epsilon, 3) << ", manipulability "
                << FormatSignificant(st.grasp.quality.manipulability) << ", penetration " << FormatFixed(st.grasp.max_penetration * 1000, 2)
                << " mm";
    } else {
      std::cout << "infeasible: " << st.grasp.reason;
    }
    std::cout << " (" << FormatFixed(st.mapping_ms, 1) << " ms)\n";
  }
  if (t.plan.feasible) {
    std::cout << "plan: feasible, " << t.plan.points.size() << " states, " << FormatFixed(t.plan.duration, 2) << " s, "
              << t.plan.skills.size() << " skill call(s); arm base at " << FormatFixed(t.X_WA.translation().x(), 3) << ", "
              << FormatFixed(t.X_WA.translation().y(), 3) << ", " << FormatFixed(t.X_WA.translation().z(), 3) << " m"
              << (t.arm_placed_automatically ? " (automatic)" : "") << ", hand mounted " << t.mount << " (" << FormatFixed(t.planning_ms, 0) << " ms)\n";
  } else {
    std::cout << "plan: infeasible: " << t.plan.reason << "\n";
  }
  if (!c.out.empty()) {
    std::vector<MappedGrasp> grasps;
    for (const SubtaskTranslation& st : t.subtasks) grasps.push_back(st.grasp);
    const std::filesystem::path dir = c.out;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir.string() + ": cannot create the folder: " + ec.message());
    WriteFileAtomic(dir / "plan.json", WriteRobotPlanJson(t.arm_name, t.hand_name, t.plan, grasps));
    std::cout << "wrote " << (dir / "plan.json").string() << "\n";
    if (!c.no_images) {
      const TranslationImages images =
          WriteTranslationImages(*robot, t, inputs, stored.session.results, dir, render::ParseRendererKind(c.renderer));
      for (const std::filesystem::path& f : images.files) std::cout << "wrote " << f.string() << "\n";
    }
  }
  return t.plan.feasible ? 0 : 4;
}

}  // namespace pbd::app

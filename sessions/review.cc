#include "sessions/review.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <system_error>

#include "core/contact_web.h"
#include "core/error.h"
#include "core/units.h"
#include "core/virtual_finger.h"
#include "io/commands_json.h"
#include "io/file_util.h"
#include "io/review_html.h"
#include "io/session_json.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/panels.h"
#include "render/video.h"
#include "sessions/contact_web_scene.h"
#include "sessions/grasp_hierarchy_panel.h"
#include "sessions/grasp_report.h"
#include "sessions/review_panels.h"
#include "sessions/view_legends.h"
#include "sessions/scene_builder.h"
#include "sessions/scene_drawer.h"
#include "sessions/translation.h"
#include "sessions/translation_views.h"
#include "sessions/segment_report.h"
#include "sessions/workflow.h"

namespace pbd {
namespace {

// The SegmentationResult the panels draw: the breakpoints in force (with their confidence) and the
// frame classification they imply.
SegmentationResult MakeDisplayedSegmentation(const MotionProfiles& profiles, const SessionResults& r) {
  SegmentationResult out;
  out.candidates = r.candidates;
  out.warnings = r.segmentation_warnings;
  if (r.breakpoints.empty()) return out;
  std::vector<int> frames;
  for (const Breakpoint& b : r.breakpoints) frames.push_back(b.frame);
  out.best = MakeSegmentation(profiles, frames, r.objective);
  out.best.breakpoints = r.breakpoints;
  return out;
}

// The report of a stored grasp: its contact web and virtual fingers re-derived from the stored
// contacts (deterministic), with the stored classification and oppositions.
GraspReport MakeStoredGraspReport(const GraspRecognition& g, const std::string& name) {
  GraspReport report;
  report.path = name;
  report.name = name;
  report.web = MakeContactWeb(g.contacts, name);
  report.mapping = CalcVirtualFingerMapping(report.web);
  report.classification = g.classification;
  report.thumb_abduction = g.classification.thumb_abduction;
  report.oppositions = g.oppositions;
  return report;
}


// A scene holding only the grasped object and the hand (other objects dropped), for close-ups.
render::Scene KeepOnly(const render::Scene& scene, const std::string& object_id) {
  render::Scene out = scene;
  out.meshes.erase(std::remove_if(out.meshes.begin(), out.meshes.end(),
                                  [&](const render::SceneMesh& m) {
                                    return !m.name.empty() && m.name.rfind("palm piece", 0) != 0 && m.name != object_id;
                                  }),
                   out.meshes.end());
  return out;
}

ReviewFlagLevel Level(bool alert) { return alert ? ReviewFlagLevel::kAlert : ReviewFlagLevel::kWarning; }

}  // namespace

// The recognition frame's hand pose after the §6.3.1 adjustment: rotated by the stored angle about
// the stored axis through the palm frame's origin (the sensor point the pipeline uses).
Eigen::Isometry3d AdjustedHandPose(const Eigen::Isometry3d& X_WH, const GraspRecognition& g) {
  if (g.adjustment_angle == 0) return X_WH;
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = Eigen::AngleAxisd(g.adjustment_angle, g.adjustment_axis.normalized()).toRotationMatrix();
  const Eigen::Vector3d p = X_WH.translation();
  Eigen::Isometry3d out = X_WH;
  out.linear() = R.linear() * X_WH.linear();
  out.translation() = p;
  return out;
}

std::string FormatRangeAnalysis(const RangeAnalysis& range) {
  auto mm = [](double m) { return FormatFixed(1000 * m, 2) + " mm"; };
  if (range.version == 1 && range.poses.size() == 2) {
    const RangePose& before = range.poses[0];
    const RangePose& after = range.poses[1];
    return "Version 1 (Kang §6.3.1): localised before the task (frame " + std::to_string(before.frame) + ", " +
           std::to_string(before.points) + " range points, RMS " + mm(before.rms) + "); after it carried by the hand to " +
           mm((after.X_WO_initial.translation() - after.X_WO.translation()).norm()) + " from where the after image puts it (RMS " +
           mm(after.rms) + ")";
  }
  double lo = std::numeric_limits<double>::infinity(), hi = 0, pen = 0, moved = 0;
  int kept = 0;
  for (const RangePose& p : range.poses) {
    if (!p.refined) {
      ++kept;
      continue;
    }
    lo = std::min(lo, p.rms);
    hi = std::max(hi, p.rms);
    pen = std::max(pen, p.penetration);
    moved = std::max(moved, (p.X_WO_initial.translation() - p.X_WO.translation()).norm());
  }
  std::string out = "Version 2 tracking (Kang §6.5.2): " + std::to_string(range.poses.size() - kept) + " of " +
                    std::to_string(range.poses.size()) + " frames refined against their range images";
  if (kept < static_cast<int>(range.poses.size())) {
    out += " (RMS " + FormatFixed(1000 * lo, 2) + "–" + mm(hi) + ", at most " + mm(moved) + " from the tracker's estimate, deepest "
           "penetration of a stationary object " + mm(pen) + ")";
  }
  if (kept > 0) out += "; " + std::to_string(kept) + " kept the tracker's pose (too few range points)";
  return out;
}

render::Scene MakeContactWebScene(const Demonstration& demo, const SubtaskResult& subtask,
                                  const std::vector<LoadedObject>& objects) {
  render::Scene web;
  if (!subtask.grasp) return web;
  const GraspRecognition& g = *subtask.grasp;
  Demonstration adjusted = demo;
  adjusted.frames[g.frame].X_WH = AdjustedHandPose(demo.frames[g.frame].X_WH, g);
  // The object, the contact web and the hand as a thin skeleton, so the contacts are not hidden.
  const render::Scene at_k = MakeHandObjectScene(adjusted, g.frame, objects);
  for (const render::SceneMesh& m : at_k.meshes) {
    if (m.name == subtask.object.id) web.meshes.push_back(m);
  }
  for (render::SceneMesh& m : web.meshes) {
    m.color = kWebObjectColor;
    m.texture.reset();
    m.uvs.clear();
  }
  for (const render::SceneCapsule& c : at_k.capsules) web.lines.push_back({c.p_WA, c.p_WB, 3.0f, kHandBoneColor});
  AddContactWeb(g, {}, &web);
  return web;
}

render::Scene MakeObjectMotionScene(const Demonstration& demo, const SubtaskResult& subtask,
                                    const std::vector<LoadedObject>& objects, int count, std::vector<int>* frames) {
  PBD_DEMAND(count >= 2);
  render::Scene scene;
  frames->clear();
  const int n = static_cast<int>(demo.frames.size());
  const int g = std::clamp(subtask.grasp_frame, 0, n - 1), u = std::clamp(subtask.ungrasp_frame, 0, n - 1);
  auto pose_of = [&](int frame, const std::string& id) -> const Eigen::Isometry3d* {
    for (const ObjectPose& p : demo.frames[static_cast<std::size_t>(frame)].objects) {
      if (p.object_id == id) return &p.X_WO;
    }
    return nullptr;
  };
  const LoadedObject* held = nullptr;
  for (const LoadedObject& o : objects) {
    if (o.id == subtask.object.id && !o.mesh.triangles.empty()) held = &o;
  }
  if (held == nullptr || u <= g) return scene;
  for (const LoadedObject& o : objects) {
    if (&o == held || o.mesh.triangles.empty()) continue;
    if (const Eigen::Isometry3d* X = pose_of(g, o.id)) scene.meshes.push_back(MakeSceneMesh(o.mesh, o.id, *X, kStationaryColor));
  }
  // The path and dots at the object's bounding-box centre (its origin may lie on or under its surface).
  const MeshBounds bounds = CalcMeshBounds(held->mesh);
  const Eigen::Vector3d centre_O = 0.5 * (bounds.min + bounds.max);
  const int shown = std::min(count, u - g + 1);
  const render::Rgba& light = kMotionLightColor;
  const render::Rgba& deep = kMotionDeepColor;
  for (int i = 0; i < shown; ++i) {
    const int frame = g + static_cast<int>(std::lround(static_cast<double>(i) * (u - g) / (shown - 1)));
    const Eigen::Isometry3d* X = pose_of(frame, held->id);
    if (X == nullptr) continue;
    const float a = static_cast<float>(i) / static_cast<float>(shown - 1);
    render::Rgba c = light;
    for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] += a * (deep[static_cast<std::size_t>(k)] - light[static_cast<std::size_t>(k)]);
    scene.meshes.push_back(MakeSceneMesh(held->mesh, held->id + "@" + std::to_string(frame), *X, c));
    scene.points.push_back({*X * centre_O, 0.004, kPathColor});
    scene.labels.push_back({*X * centre_O, "frame " + std::to_string(frame), kMotionDeepColor});
    frames->push_back(frame);
  }
  const Eigen::Isometry3d* previous = nullptr;
  for (int f = g; f <= u; ++f) {
    const Eigen::Isometry3d* X = pose_of(f, held->id);
    if (X != nullptr && previous != nullptr) {
      scene.lines.push_back({*previous * centre_O, *X * centre_O, 2.5f, kPathColor});
    }
    if (X != nullptr) previous = X;
  }
  return scene;
}

Demonstration MakeDemonstrationWithObjectMotion(const Demonstration& demo, const SessionResults& results) {
  Demonstration out = demo;
  const int n = static_cast<int>(demo.frames.size());
  for (const DemoObject& object : demo.objects) {
    std::optional<Eigen::Isometry3d> current = object.X_WO_before ? object.X_WO_before : object.X_WO_after;
    std::vector<std::optional<Eigen::Isometry3d>> pose(n);
    int k = 0;
    for (const SubtaskResult& s : results.subtasks) {
      if (s.object.id != object.id || !s.X_WO_grasp) continue;
      for (; k < s.grasp_frame && k < n; ++k) pose[k] = current;
      const Eigen::Isometry3d X_HO = demo.frames[s.grasp_frame].X_WH.inverse() * *s.X_WO_grasp;
      for (; k <= s.ungrasp_frame && k < n; ++k) pose[k] = demo.frames[k].X_WH * X_HO;
      // Version 2: the poses the range images gave (Kang §6.5.2) where they were found.
      if (s.range && s.range->version == 2) {
        for (const RangePose& p : s.range->poses) {
          if (p.frame >= 0 && p.frame < n) pose[p.frame] = p.X_WO;
        }
      }
      current = s.X_WO_release ? s.X_WO_release : pose[std::min(s.ungrasp_frame, n - 1)];
    }
    for (; k < n; ++k) pose[k] = current;
    for (int f = 0; f < n; ++f) {
      Frame& frame = out.frames[f];
      const bool tracked = std::any_of(frame.objects.begin(), frame.objects.end(),
                                       [&](const ObjectPose& p) { return p.object_id == object.id; });
      if (!tracked && pose[f]) frame.objects.push_back({object.id, *pose[f]});
    }
  }
  return out;
}

ReviewResult WriteReviewReport(const std::filesystem::path& session_path, const std::filesystem::path& out_dir,
                               const ReviewOptions& options) {
  const StoredSession stored = LoadSession(session_path);
  const PipelineInputs inputs = LoadSessionInputs(stored);
  Session session = stored.session;
  const std::string digest = CalcSessionDigest(stored, inputs);
  ReviewResult result;
  result.stale = digest != session.results.digest || inputs.content_hash != session.recording.content_hash;
  if (result.stale) {  // show what the inputs give now; the file keeps its stale results
    session.results = ComputeSessionResults(stored, inputs, &session.results);
  }
  const SessionResults& r = session.results;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError("cannot create " + out_dir.string() + ": " + ec.message());

  const Demonstration demo = MakeDemonstrationWithObjectMotion(inputs.demo, r);
  const int n = static_cast<int>(demo.frames.size());
  const SegmentationResult shown = MakeDisplayedSegmentation(inputs.profiles, r);

  ReviewPage page;
  page.title = session.recording.name.empty() ? stored.path.stem().string() : session.recording.name;
  page.session_file = stored.path.filename().string();
  page.generator = std::string("pbd ") + PbdVersion();
  page.num_frames = n;
  page.base_digest = r.digest;
  for (GraspType t : AllGraspTypes()) page.labels.emplace_back(GraspTypeId(t), GraspLabelName({t, 0}));
  for (const DemoObject& o : demo.objects) page.objects.push_back(o.id);

  // Status: acceptance, freshness.
  const Acceptance& acc = session.acceptance;
  if (result.stale) {
    page.status = "stale — run pbd refresh";
    page.status_level = ReviewFlagLevel::kAlert;
  } else if (acc.state == AcceptanceState::kAccepted && acc.digest == r.digest) {
    page.status = "accepted by " + acc.by + " on " + acc.at;
    page.status_level = ReviewFlagLevel::kInfo;
  } else if (acc.state == AcceptanceState::kRejected) {
    page.status = "rejected by " + acc.by + " on " + acc.at;
    page.status_level = ReviewFlagLevel::kAlert;
  } else {
    page.status = "awaiting review";
    page.status_level = ReviewFlagLevel::kWarning;
  }
  const double duration = n > 0 ? demo.frames.back().t - demo.frames.front().t : 0.0;
  page.summary = {
      {"Recording", session.recording.path + " (" + session.recording.format + ")"},
      {"Content hash", session.recording.content_hash},
      {"Frames", std::to_string(n) + " over " + FormatFixed(duration, 2) + " s (" +
                     (duration > 0 ? FormatFixed((n - 1) / duration, 2) : std::string("–")) + " Hz)"},
      {"Subtasks", std::to_string(r.subtasks.size()) +
                       (r.segmentation_overridden ? " (operator's breakpoints)" : " (computed, Kang §4.4.2)")},
      {"Objective E", std::isfinite(r.objective) ? FormatFixed(r.objective, 5) : std::string("– (conditions not met)")},
      {"Candidates H0", std::to_string(r.candidates.size())},
      {"Session", page.session_file + ", revision " + std::to_string(session.revision)},
      {"Analysed by", "pbd " + session.provenance.pbd_version + " on " + session.provenance.created_at},
  };
  if (!acc.comment.empty()) page.summary.push_back({"Decision note", acc.comment});

  // Where to look first.
  if (result.stale) {
    page.flags.push_back({ReviewFlagLevel::kAlert,
                          "The session's stored results are stale (the recording, the overrides or pbd changed). This "
                          "report shows a fresh run; 'pbd refresh' stores it.", ""});
  }
  for (const Breakpoint& b : r.breakpoints) {
    if (!b.low_confidence) continue;
    std::string text = std::string(b.kind == Phase::kGrasp ? "Grasp" : "Ungrasp") + " breakpoint of subtask " +
                       std::to_string(b.subtask) + " at frame " + std::to_string(b.frame) +
                       " is low-confidence (E worsens by " + FormatFixed(100 * b.relative_margin, 1) + " % at its best alternative";
    text += b.alternative_frame >= 0 ? ", frame " + std::to_string(b.alternative_frame) + ")" : ")";
    if (b.stiller_candidate >= 0) {
      text += "; the hand is stiller at frame " + std::to_string(b.stiller_candidate) + ", in a neighbouring phase";
    }
    page.flags.push_back({ReviewFlagLevel::kAlert, text, "subtask-" + std::to_string(b.subtask)});
  }
  for (const std::string& w : r.segmentation_warnings) page.flags.push_back({ReviewFlagLevel::kWarning, w, "profiles"});
  if (r.subtasks.empty()) {
    page.flags.push_back({ReviewFlagLevel::kAlert, "No subtask was found: insert one in the editor below.", "editor"});
  }
  for (const SubtaskResult& s : r.subtasks) {
    const std::string anchor = "subtask-" + std::to_string(s.subtask);
    if (!s.grasp) {
      page.flags.push_back({ReviewFlagLevel::kAlert, "Subtask " + std::to_string(s.subtask) + ": no grasp recognised",
                            anchor});
    }
    for (const std::string& w : s.warnings) {
      page.flags.push_back({ReviewFlagLevel::kWarning, "Subtask " + std::to_string(s.subtask) + ": " + w, anchor});
    }
    if (s.grasp && s.grasp->next_best && s.grasp->best.c_eff > 0 &&
        s.grasp->next_best->c_eff > 0.9 * s.grasp->best.c_eff) {
      page.flags.push_back({ReviewFlagLevel::kWarning,
                            "Subtask " + std::to_string(s.subtask) + ": the next-best virtual fingers " +
                                s.grasp->next_best->notation + " are within 10 % of the best " + s.grasp->best.notation,
                            anchor});
    }
  }

  // Overview panels.
  const int ps = options.scale;
  std::unique_ptr<render::PanelRenderer> panels;
  std::string panel_error;
  try {
    panels = render::PanelRenderer::Make();
  } catch (const render::RendererUnavailable& e) {
    panel_error = e.what();
  }
  auto save = [&](const render::Image& image, const std::string& name) {
    const std::filesystem::path p = out_dir / name;
    render::SaveImagePng(image, p);
    result.images.push_back(p);
  };
  SceneDrawer drawer(options.renderer, ps);
  const std::vector<LoadedObject>& objects_for_screen = inputs.objects;
  const double aspect = 640.0 / 480.0;
  render::Image first_view;
  if (panels != nullptr && n >= 2) {
    render::PanelOptions po;
    po.width = 1120;
    po.height = 560;
    po.scale = ps;
    save(panels->RenderProfiles(MakeProfilePanelData(inputs.profiles, shown, "Motion profiles — " + page.title), po),
         "profiles.png");
    page.overview.push_back({"profiles.png", "motion profiles with breakpoints",
                             "Normalised fingertip polygon area, hand speed and volume sweep rate (Kang Figs. 15–19); "
                             "phases shaded, breakpoints g/u (dashed: low confidence).", 1120});
    if (!shown.best.empty()) {
      const render::TablePanelData table = MakeClassificationTableData(shown.best);
      render::PanelOptions to;
      to.width = 720;
      to.height = render::CalcTablePanelHeight(table);
      to.scale = ps;
      save(panels->RenderTable(table, to), "classification.png");
      page.overview.push_back({"classification.png", "frame classification", "Frame classification (Kang Tables 1–2).", 720});
      render::PanelOptions dopt;
      dopt.width = 1120;
      dopt.height = 260;
      dopt.scale = ps;
      save(panels->RenderStateDiagram(MakeStateDiagramData(shown.best), dopt), "state_diagram.png");
      page.overview.push_back({"state_diagram.png", "task state diagram",
                               "The N-task as states and transitions (Kang Figs. 9–10).", 1120});
    }
    // The composed review screen: the first grasp (or the middle frame) in 3-D beside the panels.
    const int view_frame = !r.subtasks.empty() ? r.subtasks[0].grasp_frame : n / 2;
    const render::Scene vs = MakeHandObjectScene(demo, view_frame, objects_for_screen);
    const render::Image view = drawer.Draw(vs, FrameOn(vs, render::CameraPreset::kIso, aspect, 1.05), 640, 480);
    SegmentReport seg_report;
    seg_report.path = session.recording.path;
    seg_report.demo = inputs.demo;
    seg_report.profiles = inputs.profiles;
    seg_report.result = shown;
    render::PanelOptions so;
    so.width = 1280;
    so.height = 800;
    so.scale = ps;
    save(panels->RenderReviewScreen(MakeReviewScreenData(page.title, inputs.profiles, shown, view,
                                                         MakeTextPanelData(FormatSegmentReport(seg_report),
                                                                           "Segmentation printout")),
                                    so),
         "review_screen.png");
    page.overview.push_back({"review_screen.png", "review screen",
                             "The review screen: 3-D view, profiles, classification and task structure.", 1120});
  } else if (!panel_error.empty()) {
    page.flags.push_back({ReviewFlagLevel::kWarning, "Panels not drawn (" + panel_error + "); tables below.", "profiles"});
  }
  if (!shown.best.empty()) {
    page.table_header = {"i", "P_i", "g_i", "M_i", "u_i"};
    for (int i = 0; i < shown.best.num_subtasks; ++i) {
      const SubtaskFrames& st = shown.best.subtasks[i];
      page.table_rows.push_back({std::to_string(i + 1), FormatFrameSet(st.pregrasp), std::to_string(st.grasp),
                                 FormatFrameSet(st.manipulation), std::to_string(st.ungrasp)});
    }
    page.table_rows.push_back({"D", FormatFrameSet(shown.best.depart), "", "", ""});
  }

  // The replay: real time at video_fps, nearest recorded frame, one camera framing the task.
  if (options.video && n >= 2) {
    Eigen::AlignedBox3d bounds;
    for (int f : {0, n / 4, n / 2, (3 * n) / 4, n - 1}) bounds.extend(render::CalcSceneBounds(MakeHandObjectScene(demo, f, inputs.objects)));
    const int vw = 640 * ps, vh = 360 * ps;
    const render::Camera camera = render::MakeFramingCamera(bounds, render::CameraPreset::kIso, 640.0 / 360.0, 1.0);
    const std::filesystem::path video = out_dir / "replay.webm";
    auto writer = render::VideoWriter::Make(video, options.video_fps, vw, vh);
    const double t0 = demo.frames.front().t, t1 = demo.frames.back().t;
    const int count = static_cast<int>(std::floor((t1 - t0) * options.video_fps)) + 1;
    int last = -1;
    render::Image image;
    for (int i = 0; i < count; ++i) {
      const int f = FindNearestFrame(demo, t0 + i / options.video_fps);
      if (f != last) {
        image = drawer.Draw(MakeHandObjectScene(demo, f, inputs.objects), camera, 640, 360);
        last = f;
      }
      writer->Write(image);
    }
    result.video_frames = writer->Close();
    result.video = video;
    page.video = "replay.webm";
    page.video_caption = "The demonstration in real time (" + FormatFixed(t1 - t0, 1) + " s, " + std::to_string(n) +
                         " recorded frames shown at " + FormatFixed(options.video_fps, 0) +
                         " fps): the hand model and the objects as the analysis has them move.";
  }

  // Per subtask.
  const std::vector<LoadedObject>& objects = inputs.objects;
  for (const SubtaskResult& s : r.subtasks) {
    ReviewSubtaskSection sec;
    std::string hierarchy_image;
    sec.subtask = s.subtask;
    const std::string tag = "subtask" + std::to_string(s.subtask);
    sec.heading = "Subtask " + std::to_string(s.subtask) + " — " + GraspLabelName(s.label) +
                  (s.object.id.empty() ? std::string() : " of " + s.object.id);
    sec.grasp_frame = s.grasp_frame;
    sec.ungrasp_frame = s.ungrasp_frame;
    sec.label = GraspTypeId(s.label.type);
    // An operator's label takes the recognised grasp's finger count (sessions/pipeline.cc).
    for (GraspType t : AllGraspTypes()) sec.label_names.emplace_back(GraspTypeId(t), GraspLabelName({t, s.grasp ? s.grasp->n0 : 0}));
    sec.label_overridden = s.label_overridden;
    sec.object = s.object.id;
    const Breakpoint& bg = r.breakpoints[2 * (s.subtask - 1)];
    const Breakpoint& bu = r.breakpoints[2 * (s.subtask - 1) + 1];
    auto conf = [](const Breakpoint& b) {
      if (!std::isfinite(b.relative_margin)) return std::string("operator's");
      return FormatFixed(100 * b.relative_margin, 1) + " % margin" + (b.low_confidence ? " (LOW)" : "");
    };
    sec.facts = {
        {"Grasp frame g", std::to_string(s.grasp_frame) + " (t = " + FormatFixed(demo.frames[s.grasp_frame].t, 2) + " s, " +
                              conf(bg) + ")"},
        {"Ungrasp frame u", std::to_string(s.ungrasp_frame) + " (t = " + FormatFixed(demo.frames[s.ungrasp_frame].t, 2) +
                                " s, " + conf(bu) + ")"},
        {"Grasped object", s.object.id.empty() ? std::string("none")
                                               : s.object.id + (s.object.overridden ? " (operator's choice)"
                                                                                    : " (" + FormatFixed(100 * s.object.distance, 1) +
                                                                                          " cm from the fingertip centroid)")},
        {"Grasp", GraspLabelName(s.label) + (s.label_overridden ? " (operator's label)" : "")},
    };
    if (s.grasp) {
      const GraspRecognition& g = *s.grasp;
      sec.facts.push_back({"Virtual fingers", g.best.notation + ", C_eff = " + FormatFixed(g.best.c_eff, 4) +
                                                  (g.next_best ? "; next " + g.next_best->notation + " " +
                                                                     FormatFixed(g.next_best->c_eff, 4)
                                                               : std::string())});
      sec.facts.push_back({"Contact code", g.contact_code + " (N0 = " + std::to_string(g.n0) +
                                               ", N1 = " + std::to_string(g.n1) + (g.volar ? ", volar" : "") + ")"});
      if (g.adjustment_angle > 0) {
        sec.facts.push_back({"Hand-pose adjustment", FormatFixed(RadToDeg(g.adjustment_angle), 2) + "° (objective " +
                                                         FormatFixed(100 * g.adjustment_before, 2) + " → " +
                                                         FormatFixed(100 * g.adjustment_after, 2) + " cm)"});
      }
      if (s.label_overridden && g.classification.label.type != s.label.type) {
        sec.flags.push_back({ReviewFlagLevel::kInfo,
                             "Recognised as " + GraspLabelName(g.classification.label) + "; the operator's label is in force.",
                             ""});
      }
      const GraspReport report = MakeStoredGraspReport(g, page.title + " subtask " + std::to_string(s.subtask));
      sec.printout = FormatGraspReport(report) + "\n" + FormatGraspHierarchyText(report);
      if (panels != nullptr) {
        render::PanelOptions ho;
        ho.width = 1300;
        ho.height = 540;
        ho.scale = ps;
        save(panels->RenderTree(MakeGraspHierarchyTreeData(MakeGraspHierarchy(report)), ho), tag + "_hierarchy.png");
        hierarchy_image = tag + "_hierarchy.png";
      }
    }
    if (s.range && !s.range->poses.empty()) sec.facts.push_back({"Range analysis", FormatRangeAnalysis(*s.range)});
    for (const RepetitiveMotionSummary& m : s.repetitive_motion) {
      sec.facts.push_back({"Repetitive motion", "frames " + std::to_string(m.first_frame) + "–" +
                                                    std::to_string(m.last_frame) + ": " + FormatFixed(m.turns, 1) +
                                                    " turns at " + FormatFixed(m.frequency_hz, 2) + " Hz over " +
                                                    FormatFixed(m.duration_s, 1) + " s about (" + FormatFixed(m.axis_W.x(), 2) +
                                                    ", " + FormatFixed(m.axis_W.y(), 2) + ", " + FormatFixed(m.axis_W.z(), 2) +
                                                    ") — a screw-turning hint (Kang §6.7)"});
    }
    if (bg.low_confidence || bu.low_confidence) {
      sec.flags.push_back({Level(true), "A breakpoint of this subtask is low-confidence: check it against the profiles.", ""});
    }
    // 3-D: the grasp frame, whole scene, and a close-up with the contact web.
    const int shown_frame = s.grasp ? s.grasp->frame : s.grasp_frame;
    Demonstration adjusted = demo;
    if (s.grasp) adjusted.frames[shown_frame].X_WH = AdjustedHandPose(demo.frames[shown_frame].X_WH, *s.grasp);
    const render::Scene scene = KeepOnly(MakeHandObjectScene(adjusted, shown_frame, objects), s.object.id);
    bool textured = false;
    for (const LoadedObject& o : objects) textured = textured || (o.id == s.object.id && o.texture != nullptr);
    save(drawer.DrawAnnotated(scene, FrameOn(scene, render::CameraPreset::kIso, aspect, 1.05), 640, 480,
                              MakeGraspViewLegend(s, shown_frame, textured)),
         tag + "_grasp.png");
    sec.images.push_back({tag + "_grasp.png", "grasp",
                          "Frame " + std::to_string(shown_frame) + ": the grasp as recognised (g = " +
                              std::to_string(s.grasp_frame) + ").", 480});
    if (s.grasp) {
      const render::Scene web = MakeContactWebScene(demo, s, objects);
      save(drawer.DrawAnnotated(web, MakeContactWebCamera(web, *s.grasp, aspect, 1.02), 640, 480,
                                MakeContactWebLegend(*s.grasp, s.object.id)),
           tag + "_contact_web.png");
      sec.images.push_back({tag + "_contact_web.png", "contact web",
                            "Contact web at frame " + std::to_string(s.grasp->frame) +
                                " (Kang §5.4.1): contacts coloured by virtual finger (VF1 red, VF2 blue, VF3 green), "
                                "the palm point larger, object normals teal, the hand as its bone axes.", 480});
    }
    // The object's motion over the manipulation (Kang §6.3.2, Figs. 63/85).
    {
      std::vector<int> motion_frames;
      const render::Scene motion = MakeObjectMotionScene(demo, s, objects, 5, &motion_frames);
      if (!motion_frames.empty()) {
        save(drawer.DrawAnnotated(motion, FrameOn(motion, render::CameraPreset::kIso, aspect, 1.08), 640, 480,
                                  MakeObjectMotionLegend(s, motion_frames, motion)),
             tag + "_object_motion.png");
        std::string shown;
        for (int f : motion_frames) shown += (shown.empty() ? "" : ", ") + std::to_string(f);
        sec.images.push_back({tag + "_object_motion.png", "object motion",
                              "The " + s.object.id + "'s motion from the grasp to the ungrasp (Kang §6.3.2, Fig. 85): at frames " +
                                  shown + ", light to deep blue as time goes on; its path orange.", 480});
      }
    }
    // Key frames of the subtask: mid-reach, mid-manipulation, the release.
    const int reach_start = s.subtask == 1 ? 0 : r.subtasks[s.subtask - 2].ungrasp_frame;
    const std::vector<std::pair<int, std::string>> keys = {
        {(reach_start + s.grasp_frame) / 2, "mid-reach"},
        {(s.grasp_frame + s.ungrasp_frame) / 2, "manipulation"},
        {s.ungrasp_frame, "release"}};
    for (const auto& [frame, what] : keys) {
      const render::Scene ks = MakeHandObjectScene(demo, frame, objects);
      const std::string file = tag + "_frame" + std::to_string(frame) + ".png";
      save(drawer.DrawAnnotated(ks, FrameOn(ks, render::CameraPreset::kIso, aspect, 1.05), 320, 240,
                                MakeKeyFrameLegend(frame, what, demo.frames[static_cast<std::size_t>(frame)].t)),
           file);
      sec.images.push_back({file, what, "Frame " + std::to_string(frame) + ": " + what + ".", 320});
    }
    if (!hierarchy_image.empty()) {
      sec.images.push_back({hierarchy_image, "grasp abstraction hierarchy",
                            "The grasp abstraction hierarchy (Kang §5.8, Fig. 40); the recognised branch highlighted.", 1000});
    }
    page.subtasks.push_back(std::move(sec));
  }
  // The translator's results per robot (Kang §7): the plan in the summary, the grasps per subtask.
  // Robot folders of an earlier report go first, so the folder holds exactly these robots.
  for (const auto& entry : std::filesystem::directory_iterator(out_dir, ec)) {
    if (entry.is_directory() && entry.path().filename().string().rfind("robot_", 0) == 0) {
      std::filesystem::remove_all(entry.path(), ec);
    }
  }
  // The session's robots show their stored mappings and plans (what an acceptance binds); the
  // hands of options.robots that the session lacks are mapped for this report only.
  struct ShownRobot {
    std::unique_ptr<RobotSystem> system;
    TaskTranslation translation;
    bool in_session = false;
  };
  std::vector<ShownRobot> robots_shown;
  for (std::size_t i = 0; i < session.robots.size() && i < r.robots.size(); ++i) {
    ShownRobot sr;
    sr.system = RobotSystem::Load(ResolveSessionRobot(stored, i));
    sr.translation = r.robots[i];
    CheckTranslationFits(*sr.system, sr.translation, session_path.filename().string() + ": results.robots[" + std::to_string(i) + "]");
    sr.in_session = true;
    robots_shown.push_back(std::move(sr));
  }
  for (const std::string& hand_name : options.robots) {
    RobotSystemOptions ro;
    ro.arm = options.robot_arm;
    ro.hand = hand_name;
    ShownRobot sr;
    sr.system = RobotSystem::Load(ro);
    const bool duplicate = std::any_of(robots_shown.begin(), robots_shown.end(), [&](const ShownRobot& x) {
      return x.in_session && x.system->hand_name() == sr.system->hand_name() && x.system->arm_name() == sr.system->arm_name();
    });
    if (duplicate) continue;
    sr.translation = TranslateTask(*sr.system, inputs, r);
    robots_shown.push_back(std::move(sr));
  }
  for (const ShownRobot& sr : robots_shown) {
    const std::unique_ptr<RobotSystem>& robot = sr.system;
    const TaskTranslation& t = sr.translation;
    // The model's name comes from a robot file (untrusted): only [A-Za-z0-9_-] reach a path or an id.
    const std::string stem = MakeSafeFileStem(robot->hand_name());
    const std::string folder = "robot_" + stem;
    const TranslationImages images = WriteTranslationImages(*robot, t, inputs, r, out_dir / folder, options.renderer);
    for (const std::filesystem::path& f : images.files) result.images.push_back(f);
    std::vector<MappedGrasp> grasps;
    for (const SubtaskTranslation& st : t.subtasks) grasps.push_back(st.grasp);
    const std::filesystem::path plan_file = out_dir / folder / "plan.json";
    WriteFileAtomic(plan_file, WriteRobotPlanJson(t.arm_name, t.hand_name, t.plan, grasps));
    std::filesystem::remove(out_dir / folder / "plan.json.bak", ec);
    result.robot_plans.push_back(plan_file);
    const std::string robot_title = t.arm_name + " + " + t.hand_name;
    const std::string where = sr.in_session ? "; kept in the session" : "; this report only, not in the session";
    if (t.plan.feasible) {
      page.summary.push_back({"Robot plan (" + robot_title + ")",
                              "feasible: " + std::to_string(t.plan.points.size()) + " states, " +
                                  FormatFixed(t.plan.duration, 1) + " s of motion, " + std::to_string(t.plan.skills.size()) +
                                  " skill call(s); hand mounted " + t.mount + (t.arm_placed_automatically ? ", arm placed automatically" : "") +
                                  " (" + folder + "/plan.json)" + where});
    } else {
      page.summary.push_back({"Robot plan (" + robot_title + ")", "infeasible: " + t.plan.reason + where});
      int anchor_subtask = 0;
      if (t.plan.reason.rfind("subtask ", 0) == 0) anchor_subtask = std::atoi(t.plan.reason.c_str() + 8);
      page.flags.push_back({ReviewFlagLevel::kWarning, "Robot plan for " + robot_title + " is infeasible: " + t.plan.reason,
                            anchor_subtask > 0 ? "subtask-" + std::to_string(anchor_subtask) : std::string()});
    }
    for (ReviewSubtaskSection& sec : page.subtasks) {
      for (const SubtaskTranslation& st : t.subtasks) {
        if (st.subtask != sec.subtask) continue;
        const MappedGrasp& g = st.grasp;
        sec.facts.push_back({"Robot grasp (" + t.hand_name + ")",
                             std::string(RobotGraspKindName(g.kind)) + " grasp" +
                                 (g.feasible ? ": " + std::to_string(g.contacts.size()) + " contacts, ε = " +
                                                   FormatFixed(g.quality.epsilon, 3) + ", penetration " +
                                                   FormatFixed(1000 * g.max_penetration, 2) + " mm"
                                             : " infeasible: " + g.reason)});
        const std::string file = folder + "/subtask_" + std::to_string(st.subtask) + "_grasp.png";
        if (std::filesystem::exists(out_dir / file)) {
          sec.images.push_back({file, "robot grasp",
                                "The human grasp (left) and the " + t.hand_name + "'s mapped " + RobotGraspKindName(g.kind) +
                                    " grasp (right; Kang §" + (g.kind == RobotGraspKind::kPower ? "7.7" : "7.8") +
                                    "), one camera; robot contacts red with their normals.", 640});
        }
        const std::string arm_file = folder + "/subtask_" + std::to_string(st.subtask) + "_robot.png";
        if (std::filesystem::exists(out_dir / arm_file)) {
          sec.images.push_back({arm_file, "robot at the grasp",
                                "The " + robot_title + " at this subtask's grasp (Kang §7.5).", 480});
        }
      }
    }
    if (t.plan.feasible) {
      // Kang §8.7, Fig. 90: the robot's execution, snapshots and (with the replay) a video.
      const ExecutionMedia media = WriteExecutionMedia(*robot, t, inputs, r, out_dir / folder, options.renderer,
                                                       options.video, options.video_fps);
      ReviewRobotSection rs;
      rs.id = "robot-" + stem;
      rs.title = robot_title;
      rs.facts.push_back({"Plan", std::to_string(t.plan.points.size()) + " states, " + FormatFixed(t.plan.duration, 1) +
                                      " s of motion, " + std::to_string(t.plan.skills.size()) + " skill call(s)"});
      rs.facts.push_back({"Arm base", "(" + FormatFixed(t.X_WA.translation().x(), 3) + ", " + FormatFixed(t.X_WA.translation().y(), 3) +
                                          ", " + FormatFixed(t.X_WA.translation().z(), 3) + ") m" +
                                          (t.arm_placed_automatically ? ", placed automatically" : "") +
                                          "; hand mounted " + t.mount});
      if (!media.snapshots.empty()) {
        result.images.push_back(media.snapshots);
        std::string times;
        for (double at : media.snapshot_times) times += (times.empty() ? "" : ", ") + FormatFixed(at, 1) + " s";
        rs.images.push_back({folder + "/execution.png", "robot execution snapshots",
                             "The " + robot_title + " executing the task, per subtask at its grasp, mid-manipulation and "
                             "release (Kang Fig. 90), one camera; at " + times + " of the plan.", 960});
      }
      if (!media.video.empty()) {
        rs.video = folder + "/execution.webm";
        rs.video_caption = "The planned execution in real time (" + FormatFixed(t.plan.duration, 1) + " s, " +
                           std::to_string(media.video_frames) + " frames at " + FormatFixed(options.video_fps, 0) +
                           " fps); held objects ride in the robot hand.";
      }
      page.robots.push_back(std::move(rs));
    }
    if (!images.renderer_note.empty() && drawer.fallback_reason().empty()) {
      page.flags.push_back({ReviewFlagLevel::kInfo, "Robot views drawn by the Embree fallback: " + images.renderer_note, ""});
    }
  }
  if (!drawer.fallback_reason().empty()) {
    page.flags.push_back({ReviewFlagLevel::kInfo, "3-D views drawn by the Embree fallback: " + drawer.fallback_reason(), ""});
  }
  result.index = out_dir / "index.html";
  WriteFileAtomic(result.index, WriteReviewHtml(page));
  std::filesystem::remove(out_dir / "index.html.bak", ec);
  return result;
}

}  // namespace pbd

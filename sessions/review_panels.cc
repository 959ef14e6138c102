#include "sessions/review_panels.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "core/error.h"

namespace pbd {
namespace {

// Unicode subscript digits ("₁₂"), so a label reads like the thesis's g_1 in one line of text.
std::string Subscript(int v) {
  std::string digits = std::to_string(v), out;
  for (char ch : digits) {
    if (ch == '-') {
      out += "\xE2\x82\x8B";
      continue;
    }
    out += "\xE2\x82";
    out += static_cast<char>(0x80 + (ch - '0'));
  }
  return out;
}

std::string FrameSpan(const FrameRange& r) {
  if (r.empty()) return "no frames";
  if (r.size() == 1) return "frame " + std::to_string(r.first);
  return "frames " + std::to_string(r.first) + "\xE2\x80\x93" + std::to_string(r.last);
}

// "{k}" (built by appending: GCC 12's -Wrestrict misfires on "{" + std::to_string(k) at -O3).
std::string Braced(int k) {
  std::string out = "{";
  out += std::to_string(k);
  out += "}";
  return out;
}

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

}  // namespace

render::PanelPhase ToPanelPhase(Phase phase) {
  switch (phase) {
    case Phase::kPregrasp: return render::PanelPhase::kPregrasp;
    case Phase::kGrasp: return render::PanelPhase::kGrasp;
    case Phase::kManipulation: return render::PanelPhase::kManipulation;
    case Phase::kUngrasp: return render::PanelPhase::kUngrasp;
    case Phase::kDepart: return render::PanelPhase::kDepart;
  }
  return render::PanelPhase::kPregrasp;
}

std::string FormatFrameSet(const FrameRange& range) {
  if (range.empty()) return "";
  if (range.size() == 1) return Braced(range.first);
  std::string out = "{";
  out += std::to_string(range.first);
  out += ", \xE2\x80\xA6, ";
  out += std::to_string(range.last);
  out += "}";
  return out;
}

render::ProfilePanelData MakeProfilePanelData(const MotionProfiles& profiles, const SegmentationResult& result,
                                              const std::string& title) {
  const std::size_t n = profiles.t.size();
  if (n < 2) throw InputError("profile panel: expected at least 2 frames of motion profiles, got " + std::to_string(n));
  if (profiles.area_normalized.size() != n || profiles.speed_normalized.size() != n ||
      profiles.volume_sweep_rate_normalized.size() != n)
    throw InputError("profile panel: expected normalised area, speed and volume sweep rate with " + std::to_string(n) +
                     " values (one per frame)");
  render::ProfilePanelData d;
  d.title = title;
  d.t = profiles.t;
  // Kang §4.4.3: each profile normalised so that its maximum is 1.
  d.series = {{"normalised area", profiles.area_normalized, render::PanelSeriesColor(0)},
              {"normalised speed", profiles.speed_normalized, render::PanelSeriesColor(1)},
              {"normalised volume sweep rate", profiles.volume_sweep_rate_normalized, render::PanelSeriesColor(2)}};
  d.y_max = 1;
  const Segmentation& s = result.best;
  if (!s.empty() && s.frame_phase.size() == n) {
    std::size_t i = 0;
    while (i < n) {
      std::size_t j = i;
      while (j + 1 < n && s.frame_phase[j + 1] == s.frame_phase[i]) ++j;
      d.bands.push_back({static_cast<int>(i), static_cast<int>(j), ToPanelPhase(s.frame_phase[i])});
      i = j + 1;
    }
  }
  for (const Breakpoint& b : s.breakpoints) {
    const bool grasp = b.kind == Phase::kGrasp;
    render::ProfileBreakpoint p;
    p.frame = b.frame;
    p.kind = grasp ? render::PanelPhase::kGrasp : render::PanelPhase::kUngrasp;
    std::ostringstream label;
    label << (grasp ? 'g' : 'u') << Subscript(b.subtask) << " \xC2\xB7 " << b.frame;
    p.label = label.str();
    p.low_confidence = b.low_confidence;
    d.breakpoints.push_back(p);
  }
  return d;
}

render::TablePanelData MakeClassificationTableData(const Segmentation& seg, const std::string& title) {
  using render::PanelPhase;
  using render::PanelPhaseColor;
  render::TablePanelData d;
  d.title = title;
  d.columns = {{"i", {0, 0, 0, 0}},
               {"P_i", PanelPhaseColor(PanelPhase::kPregrasp)},
               {"g_i", PanelPhaseColor(PanelPhase::kGrasp)},
               {"M_i", PanelPhaseColor(PanelPhase::kManipulation)},
               {"u_i", PanelPhaseColor(PanelPhase::kUngrasp)},
               {"D", PanelPhaseColor(PanelPhase::kDepart)}};
  if (seg.empty()) {
    d.caption = "no valid segmentation";
    return d;
  }
  for (std::size_t i = 0; i < seg.subtasks.size(); ++i) {
    const SubtaskFrames& f = seg.subtasks[i];
    d.rows.push_back({std::to_string(i + 1), FormatFrameSet(f.pregrasp), Braced(f.grasp),
                      FormatFrameSet(f.manipulation), Braced(f.ungrasp), ""});
  }
  d.rows.push_back({"", "", "", "", "", FormatFrameSet(seg.depart)});
  const std::size_t frames = seg.frame_phase.size();
  d.caption = "N = " + std::to_string(seg.num_subtasks) + " \xC2\xB7 E = " + Short(seg.objective) + " \xC2\xB7 " +
              std::to_string(frames) + " frames";
  return d;
}

render::StateDiagramData MakeStateDiagramData(const Segmentation& seg, const std::string& title) {
  render::StateDiagramData d;
  d.title = title;
  for (const TaskState& st : seg.diagram.states) {
    render::DiagramState s;
    s.phase = ToPanelPhase(st.phase);
    s.name = st.phase == Phase::kDepart ? "D" : std::string(st.phase == Phase::kPregrasp ? "P_" : "M_") + std::to_string(st.subtask);
    s.caption = PhaseName(st.phase);
    s.detail = FrameSpan(st.frames);
    d.states.push_back(s);
  }
  for (const StateTransition& tr : seg.diagram.transitions) {
    render::DiagramTransition t;
    t.from = tr.from;
    t.to = tr.to;
    t.kind = ToPanelPhase(tr.kind);
    t.label = std::string(tr.kind == Phase::kGrasp ? "g_" : "u_") + std::to_string(tr.subtask);
    t.detail = "frame " + std::to_string(tr.frame);
    d.transitions.push_back(t);
  }
  return d;
}

render::TextPanelData MakeTextPanelData(const std::string& text, const std::string& title) {
  render::TextPanelData d;
  d.title = title;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) d.lines.push_back(line);
  return d;
}

render::TextPanelData MakeGraspPrintoutData(const GraspReport& report, const std::string& title) {
  return MakeTextPanelData(FormatGraspReport(report), title);
}

render::ReviewScreenData MakeReviewScreenData(const std::string& document, const MotionProfiles& profiles,
                                              const SegmentationResult& result, render::Image view,
                                              render::TextPanelData printout) {
  render::ReviewScreenData d;
  d.document = document;
  d.view = std::move(view);
  d.profiles = MakeProfilePanelData(profiles, result);
  d.table = MakeClassificationTableData(result.best);
  d.diagram = MakeStateDiagramData(result.best);
  d.printout = std::move(printout);
  const Segmentation& s = result.best;
  int low = 0;
  for (const Breakpoint& b : s.breakpoints) low += b.low_confidence ? 1 : 0;
  if (s.empty()) {
    d.status = "No valid segmentation" + (result.warnings.empty() ? std::string() : ": " + result.warnings.front());
  } else {
    d.status = "Segmented: " + std::to_string(s.num_subtasks) + (s.num_subtasks == 1 ? " subtask" : " subtasks") + " \xC2\xB7 " +
               std::to_string(s.breakpoints.size()) + " breakpoints \xC2\xB7 " + std::to_string(low) + " low-confidence \xC2\xB7 " +
               std::to_string(profiles.size()) + " frames, " + Short(profiles.t.back() - profiles.t.front()) + " s";
  }
  return d;
}

}  // namespace pbd

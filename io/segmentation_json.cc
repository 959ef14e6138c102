#include "io/segmentation_json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "io/file_util.h"
#include "io/json_fields.h"

namespace pbd {
namespace {

using nlohmann::ordered_json;

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json Range(const FrameRange& r) {
  if (r.empty()) return ordered_json(nullptr);
  return ordered_json::array({r.first, r.last});
}

ordered_json SegmentationToJson(const Segmentation& s) {
  ordered_json j;
  j["num_subtasks"] = s.num_subtasks;
  j["objective"] = Number(s.objective);
  ordered_json bps = ordered_json::array();
  for (const Breakpoint& b : s.breakpoints) bps.push_back(WriteBreakpointJson(b));
  j["breakpoints"] = bps;
  ordered_json rows = ordered_json::array();
  for (size_t i = 0; i < s.subtasks.size(); ++i) {
    const SubtaskFrames& st = s.subtasks[i];
    ordered_json o;
    o["subtask"] = static_cast<int>(i) + 1;
    o["pregrasp"] = Range(st.pregrasp);
    o["grasp"] = st.grasp;
    o["manipulation"] = Range(st.manipulation);
    o["ungrasp"] = st.ungrasp;
    rows.push_back(o);
  }
  j["subtasks"] = rows;
  j["depart"] = Range(s.depart);
  ordered_json states = ordered_json::array();
  for (const TaskState& st : s.diagram.states) {
    ordered_json o;
    o["phase"] = PhaseName(st.phase);
    o["subtask"] = st.subtask;
    o["frames"] = Range(st.frames);
    states.push_back(o);
  }
  ordered_json transitions = ordered_json::array();
  for (const StateTransition& tr : s.diagram.transitions) {
    ordered_json o;
    o["from"] = tr.from;
    o["to"] = tr.to;
    o["kind"] = PhaseName(tr.kind);
    o["subtask"] = tr.subtask;
    o["frame"] = tr.frame;
    transitions.push_back(o);
  }
  j["state_diagram"] = {{"states", states}, {"transitions", transitions}};
  return j;
}

}  // namespace

std::string WriteSegmentationJson(const SegmentationResult& result, const std::string& recording_name) {
  ordered_json j;
  j["format"] = "pbd-segmentation";
  j["version"] = 1;
  j["recording"] = recording_name;
  j["units"] = {{"frame", "0-based index"}, {"time", "s"}};
  j["candidates"] = result.candidates;
  j["segmentation"] = SegmentationToJson(result.best);
  j["runner_up"] = result.runner_up ? SegmentationToJson(*result.runner_up) : ordered_json(nullptr);
  j["warnings"] = result.warnings;
  return j.dump(2) + "\n";
}

void SaveSegmentationJson(const SegmentationResult& result, const std::string& recording_name,
                          const std::filesystem::path& path) {
  WriteFileAtomic(path, WriteSegmentationJson(result, recording_name));
}

}  // namespace pbd

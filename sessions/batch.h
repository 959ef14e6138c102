#pragma once
// `pbd batch` (docs/sessions.md "Batch"): analyse and review many recordings (or review existing
// sessions), one report folder each and one index page comparing them. Deterministic sharding for
// an external scheduler (`--shard k/n`: the inputs sorted by path, every n-th from the k-th), parallel
// jobs as child processes (`--jobs N`), resumable (an item whose inputs and pbd version are unchanged
// since its last report is skipped), progress on a stream.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "render/renderer.h"

namespace pbd {

struct Shard {
  int k = 1;  ///< 1-based
  int n = 1;
};
/// "k/n" with 1 ≤ k ≤ n. Throws InputError "--shard '<text>': expected k/n with 1 ≤ k ≤ n".
Shard ParseShard(const std::string& text);

struct BatchOptions {
  int jobs = 1;
  std::optional<Shard> shard;
  render::RendererKind renderer = render::RendererKind::kEgl;
  /// Robot hands to map every item onto (`--robots`; ReviewOptions::robots): the index gets one
  /// column per robot with the plan's outcome, comparing grasp-mapping results across robots.
  std::vector<std::string> robots;
  std::string robot_arm = "puma560";
};

struct BatchResult {
  std::filesystem::path index;  ///< <out>/index.html (this shard's items)
  int done = 0;
  int skipped = 0;               ///< up to date
  int failed = 0;
};

/// Runs the batch. An input ending in "session.json" is a session (reviewed as is); anything else
/// is a recording, analysed into <out>/<stem>/session.json (a recording outside the assets is
/// copied into that folder first, so the session stays self-contained) and reviewed into
/// <out>/<stem>/report/. A failing item is reported in the index and on `progress`; the others go on.
/// Throws InputError for an empty input list or two inputs with the same stem.
BatchResult RunBatch(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out_dir,
                     const BatchOptions& options, std::ostream* progress);

}  // namespace pbd

#include "sessions/batch.h"

#include <cstdio>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "core/error.h"
#include "io/assets.h"
#include "io/content_hash.h"
#include "io/commands_json.h"
#include "io/file_util.h"
#include "io/review_html.h"
#include "sessions/review.h"
#include "sessions/workflow.h"

namespace pbd {
namespace {

bool IsSessionPath(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return name.size() >= 12 && name.compare(name.size() - 12, 12, "session.json") == 0;
}

std::string ItemName(const std::filesystem::path& p) {
  if (IsSessionPath(p)) {
    const std::string name = p.filename().string();
    if (name == "session.json") return p.parent_path().filename().string();
    return name.substr(0, name.size() - std::string(".session.json").size());
  }
  return p.stem().string();
}

bool InsideAssets(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::weakly_canonical(AssetRoot(), ec);
  const std::filesystem::path q = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
  const std::filesystem::path rel = q.lexically_relative(a);
  return !rel.empty() && *rel.begin() != "..";
}

struct Item {
  std::filesystem::path input;
  std::string name;
  std::filesystem::path dir;  // out/<name>
};

// Status file of an item: "done|up to date|failed: ..." on the first line.
std::filesystem::path StatusPath(const Item& item) { return item.dir / "batch_status.txt"; }
std::filesystem::path StampPath(const Item& item) { return item.dir / "batch_stamp.txt"; }

std::string Stamp(const Item& item, const BatchOptions& options) {
  std::string robots = options.robot_arm;
  for (const std::string& r : options.robots) robots += "," + r;
  return CalcContentHash(CalcFileHash(item.input) + "|" + PbdVersion() + "|" + item.input.generic_string() +
                         (options.robots.empty() ? std::string() : "|" + robots));
}

// Runs one item; returns its status line. Never throws.
std::string RunItem(const Item& item, const BatchOptions& options) {
  try {
    std::error_code ec;
    std::filesystem::create_directories(item.dir, ec);
    const std::string stamp = Stamp(item, options);
    if (std::filesystem::exists(item.dir / "report" / "index.html", ec) && std::filesystem::exists(StampPath(item), ec) &&
        ReadFileBytes(StampPath(item)) == stamp) {
      return "up to date";
    }
    std::filesystem::path session = item.input;
    if (!IsSessionPath(item.input)) {
      std::filesystem::path recording = item.input;
      if (!InsideAssets(recording)) {
        const std::filesystem::path copy = item.dir / ("recording" + recording.extension().string());
        std::filesystem::copy_file(recording, copy, std::filesystem::copy_options::overwrite_existing, ec);
        if (ec) throw InputError("cannot copy " + recording.string() + " to " + copy.string() + ": " + ec.message());
        recording = copy;
      }
      session = item.dir / "session.json";
      AnalyzeOptions ao;
      ao.overwrite = true;
      // The robots' mappings and plans go into the session (docs/sessions.md "Robots"); a session
      // given as an input keeps its own, and the report maps it onto the others for itself.
      for (const std::string& hand : options.robots) {
        RobotTarget t;
        t.arm = options.robot_arm;
        t.hand = hand;
        ao.robots.push_back(t);
      }
      AnalyzeRecording(recording, session, ao);
    }
    ReviewOptions ro;
    ro.renderer = options.renderer;
    ro.robots = options.robots;
    ro.robot_arm = options.robot_arm;
    WriteReviewReport(session, item.dir / "report", ro);
    WriteFileAtomic(StampPath(item), stamp);
    std::filesystem::remove(StampPath(item).string() + ".bak", ec);
    return "done";
  } catch (const std::exception& e) {
    return std::string("failed: ") + e.what();
  }
}

void WriteStatus(const Item& item, const std::string& status) {
  try {
    WriteFileAtomic(StatusPath(item), status + "\n");
    std::error_code ec;
    std::filesystem::remove(StatusPath(item).string() + ".bak", ec);
  } catch (const std::exception&) {
  }
}

BatchIndexRow MakeRow(const Item& item, const std::string& status) {
  BatchIndexRow row;
  row.name = item.name;
  row.status = status;
  row.failed = status.rfind("failed", 0) == 0;
  row.report = item.name + "/report/index.html";
  if (row.failed) return row;
  const std::filesystem::path session = IsSessionPath(item.input) ? item.input : item.dir / "session.json";
  try {
    const Session s = LoadSession(session).session;
    row.acceptance = AcceptanceStateName(s.acceptance.state);
    for (const SubtaskResult& r : s.results.subtasks) {
      row.subtasks.push_back(GraspLabelName(r.label) + (r.grasp ? " " + r.grasp->best.notation : std::string()) +
                             (r.object.id.empty() ? std::string() : " · " + r.object.id));
    }
    // The robot plans the review wrote (report/robot_<hand>/plan.json), in name order.
    std::vector<std::filesystem::path> plans;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(item.dir / "report", ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory() && name.rfind("robot_", 0) == 0 && std::filesystem::exists(entry.path() / "plan.json")) {
        plans.push_back(entry.path() / "plan.json");
      }
    }
    std::sort(plans.begin(), plans.end());
    for (const std::filesystem::path& p : plans) {
      const RobotPlanSummary plan = ReadRobotPlanSummary(p);
      char duration[32];
      std::snprintf(duration, sizeof duration, "%.1f", plan.duration_s);
      row.robots.emplace_back(plan.arm + " + " + plan.hand,
                              plan.feasible ? "feasible, " + std::string(duration) + " s" : "infeasible: " + plan.reason);
    }
  } catch (const std::exception& e) {
    row.failed = true;
    row.status = std::string("failed: ") + e.what();
  }
  return row;
}

}  // namespace

Shard ParseShard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.k >> slash >> s.n) || slash != '/' || !in.eof() || s.k < 1 || s.n < 1 || s.k > s.n) {
    throw InputError("--shard '" + text + "': expected k/n with 1 ≤ k ≤ n");
  }
  return s;
}

BatchResult RunBatch(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out_dir,
                     const BatchOptions& options, std::ostream* progress) {
  if (inputs.empty()) throw InputError("batch: no inputs");
  std::vector<std::filesystem::path> sorted = inputs;
  std::sort(sorted.begin(), sorted.end());
  std::map<std::string, std::filesystem::path> names;
  std::vector<Item> items;
  const Shard shard = options.shard.value_or(Shard{});
  for (size_t i = 0; i < sorted.size(); ++i) {
    const std::string name = ItemName(sorted[i]);
    if (names.count(name) != 0) {
      throw InputError("batch: " + sorted[i].string() + " and " + names[name].string() + " would share the folder '" +
                       name + "'");
    }
    names[name] = sorted[i];
    if (static_cast<int>(i % shard.n) + 1 != shard.k) continue;
    items.push_back({sorted[i], name, out_dir / name});
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError("cannot create " + out_dir.string() + ": " + ec.message());
  const auto t0 = std::chrono::steady_clock::now();
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(items.size())));
  auto run_slice = [&](int job) {
    for (size_t i = job; i < items.size(); i += jobs) {
      const std::string status = RunItem(items[i], options);
      WriteStatus(items[i], status);
      if (progress != nullptr) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        *progress << "[" << (i + 1) << "/" << items.size() << "] " << items[i].name << ": " << status << " ("
                  << static_cast<int>(s) << " s)\n";
        progress->flush();
      }
    }
  };
  if (jobs == 1) {
    run_slice(0);
  } else {
    // Child processes, not threads: each has its own GL context and Embree device, and a crash in one
    // item cannot take the others down.
    std::vector<pid_t> children;
    for (int job = 0; job < jobs; ++job) {
      const pid_t pid = fork();
      if (pid == 0) {
        run_slice(job);
        _exit(0);
      }
      if (pid < 0) throw InputError("batch: cannot start job " + std::to_string(job + 1));
      children.push_back(pid);
    }
    for (pid_t pid : children) {
      int status = 0;
      waitpid(pid, &status, 0);
    }
  }
  BatchResult result;
  std::vector<BatchIndexRow> rows;
  for (const Item& item : items) {
    std::string status = "failed: the job did not finish";
    try {
      status = ReadFileBytes(StatusPath(item));
      while (!status.empty() && status.back() == '\n') status.pop_back();
    } catch (const InputError&) {
    }
    BatchIndexRow row = MakeRow(item, status);
    if (row.failed) {
      ++result.failed;
    } else if (status == "up to date") {
      ++result.skipped;
    } else {
      ++result.done;
    }
    rows.push_back(std::move(row));
  }
  std::string title = "pbd batch";
  if (options.shard) title += " — shard " + std::to_string(shard.k) + "/" + std::to_string(shard.n);
  result.index = out_dir / (options.shard ? "index_shard" + std::to_string(shard.k) + ".html" : std::string("index.html"));
  WriteFileAtomic(result.index, WriteBatchIndexHtml(title, rows));
  std::filesystem::remove(result.index.string() + ".bak", ec);
  return result;
}

}  // namespace pbd

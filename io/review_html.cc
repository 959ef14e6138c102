#include "io/review_html.h"

#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

namespace pbd {
namespace {

const char* LevelClass(ReviewFlagLevel level) {
  switch (level) {
    case ReviewFlagLevel::kInfo: return "info";
    case ReviewFlagLevel::kWarning: return "warning";
    case ReviewFlagLevel::kAlert: return "alert";
  }
  return "info";
}

const char* kStyle = R"CSS(
:root { --ink:#1d2430; --muted:#5b6575; --line:#d9dee7; --panel:#ffffff; --bg:#f3f5f8; --accent:#2c6bd6;
  --info:#2c6bd6; --warning:#b7791f; --alert:#c53030; --ok:#2f855a; }
* { box-sizing: border-box; }
body { margin:0; font:15px/1.5 "DejaVu Sans", system-ui, sans-serif; color:var(--ink); background:var(--bg); }
header { background:#1f2937; color:#f9fafb; padding:14px 28px; display:flex; align-items:baseline; gap:18px; flex-wrap:wrap; }
header h1 { font-size:20px; margin:0; font-weight:600; }
header .gen { color:#cbd5e1; font-size:13px; margin-left:auto; }
main { max-width:1280px; margin:0 auto; padding:20px 28px 60px; }
section { background:var(--panel); border:1px solid var(--line); border-radius:8px; padding:18px 22px; margin:18px 0; }
h2 { font-size:17px; margin:0 0 12px; }
h3 { font-size:15px; margin:16px 0 8px; }
.status { display:inline-block; padding:3px 10px; border-radius:12px; font-weight:600; font-size:13px; }
.status.info { background:#e6eefc; color:var(--info); } .status.warning { background:#fdf3e1; color:var(--warning); }
.status.alert { background:#fde8e8; color:var(--alert); }
dl.facts { display:grid; grid-template-columns:max-content 1fr; gap:4px 18px; margin:0; }
dl.facts dt { color:var(--muted); } dl.facts dd { margin:0; font-variant-numeric:tabular-nums; }
ul.flags { list-style:none; padding:0; margin:0; }
ul.flags li { padding:6px 10px 6px 12px; border-left:4px solid var(--line); margin:4px 0; background:#fafbfc; }
ul.flags li.info { border-color:var(--info); } ul.flags li.warning { border-color:var(--warning); }
ul.flags li.alert { border-color:var(--alert); background:#fff6f6; }
.gallery { display:flex; flex-wrap:wrap; gap:16px; }
figure { margin:0; } figure img { max-width:100%; height:auto; border:1px solid var(--line); border-radius:4px; background:#fff; }
figcaption { color:var(--muted); font-size:13px; margin-top:4px; }
table.cls { border-collapse:collapse; font-variant-numeric:tabular-nums; }
table.cls th, table.cls td { border:1px solid var(--line); padding:4px 10px; text-align:left; }
table.cls th { background:#f0f3f8; }
pre { background:#f7f8fa; border:1px solid var(--line); border-radius:4px; padding:10px 12px; overflow-x:auto;
  font:13px/1.45 "DejaVu Sans Mono", monospace; }
.editor table { border-collapse:collapse; } .editor td, .editor th { padding:4px 10px; border-bottom:1px solid var(--line); }
.editor input[type=number] { width:6em; } .editor select { max-width:16em; }
.editor .error { color:var(--alert); font-weight:600; min-height:1.5em; }
.editor textarea { width:100%; height:10em; font:12px "DejaVu Sans Mono", monospace; }
button { font:inherit; padding:6px 14px; border-radius:6px; border:1px solid var(--accent); background:var(--accent); color:#fff; cursor:pointer; }
button:disabled { opacity:.5; cursor:default; }
nav.toc a { margin-right:14px; color:var(--accent); text-decoration:none; }
)CSS";

const char* kScript = R"JS(
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('editor-data').textContent);
  var error = document.getElementById('editor-error');
  var out = document.getElementById('overrides-output');
  var button = document.getElementById('export-overrides');
  function value(id) { return document.getElementById(id).value; }
  function collect() {
    var frames = [], changed = false, subtasks = [], problems = [];
    data.subtasks.forEach(function (s) {
      var g = parseInt(value('grasp-' + s.subtask), 10), u = parseInt(value('ungrasp-' + s.subtask), 10);
      if (!(g >= 1 && g <= data.num_frames - 2)) problems.push('subtask ' + s.subtask + ': grasp frame outside 1..' + (data.num_frames - 2));
      if (!(u >= 1 && u <= data.num_frames - 2)) problems.push('subtask ' + s.subtask + ': ungrasp frame outside 1..' + (data.num_frames - 2));
      if (g !== s.grasp_frame || u !== s.ungrasp_frame) changed = true;
      frames.push(g, u);
      var entry = { subtask: s.subtask }, any = false;
      var label = value('label-' + s.subtask);
      if (label !== s.label) { entry.grasp_label = label; any = true; }
      var object = value('object-' + s.subtask);
      if (object !== s.object && object !== '') { entry.grasped_object = object; any = true; }
      if (any) subtasks.push(entry);
    });
    for (var i = 1; i < frames.length; i++) {
      if (!(frames[i] > frames[i - 1])) { problems.push('breakpoints must stay in phase order (g1 < u1 < g2 < ...)'); break; }
    }
    var doc = { format: 'pbd-overrides', version: 1, base_digest: data.base_digest };
    if (changed) doc.breakpoints = frames;
    doc.subtasks = subtasks;
    return { doc: doc, problems: problems };
  }
  function refresh() {
    var r = collect();
    error.textContent = r.problems.join('; ');
    button.disabled = r.problems.length > 0;
    return r;
  }
  document.querySelectorAll('.editor input, .editor select').forEach(function (el) {
    el.addEventListener('input', refresh);
    el.addEventListener('change', refresh);
  });
  button.addEventListener('click', function () {
    var r = refresh();
    if (r.problems.length) return;
    var text = JSON.stringify(r.doc, null, 2) + '\n';
    out.value = text;
    var a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
    a.download = 'overrides.json';
    document.body.appendChild(a);
    a.click();
    a.remove();
  });
  refresh();
})();
)JS";

void Facts(std::ostringstream& s, const std::vector<ReviewFact>& facts) {
  if (facts.empty()) return;
  s << "<dl class=\"facts\">\n";
  for (const ReviewFact& f : facts) s << "<dt>" << HtmlEscape(f.first) << "</dt><dd>" << HtmlEscape(f.second) << "</dd>\n";
  s << "</dl>\n";
}

void Flags(std::ostringstream& s, const std::vector<ReviewFlag>& flags) {
  if (flags.empty()) return;
  s << "<ul class=\"flags\">\n";
  for (const ReviewFlag& f : flags) {
    s << "<li class=\"" << LevelClass(f.level) << "\">";
    if (!f.anchor.empty()) s << "<a href=\"#" << HtmlEscape(f.anchor) << "\">";
    s << HtmlEscape(f.text);
    if (!f.anchor.empty()) s << "</a>";
    s << "</li>\n";
  }
  s << "</ul>\n";
}

void Images(std::ostringstream& s, const std::vector<ReviewImage>& images) {
  if (images.empty()) return;
  s << "<div class=\"gallery\">\n";
  for (const ReviewImage& im : images) {
    s << "<figure";
    if (im.width > 0) s << " style=\"max-width:" << im.width << "px\"";
    s << "><img src=\"" << HtmlEscape(im.file) << "\" alt=\"" << HtmlEscape(im.alt) << "\"";
    if (im.width > 0) s << " width=\"" << im.width << "\"";
    s << " loading=\"lazy\"><figcaption>" << HtmlEscape(im.caption) << "</figcaption></figure>\n";
  }
  s << "</div>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 16);
  for (unsigned char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        if ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f) {
          out += "\xEF\xBF\xBD";
        } else {
          out.push_back(static_cast<char>(c));
        }
    }
  }
  return out;
}

std::string EscapeScriptJson(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string WriteReviewHtml(const ReviewPage& page) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src 'self' data: blob:; "
       "media-src 'self'; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n"
    << "<title>" << HtmlEscape("Review: " + page.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  s << "<header><h1>" << HtmlEscape(page.title) << "</h1><span class=\"status " << LevelClass(page.status_level)
    << "\" id=\"status\">" << HtmlEscape(page.status) << "</span><span class=\"gen\">" << HtmlEscape(page.generator)
    << " · " << HtmlEscape(page.session_file) << "</span></header>\n<main>\n";
  s << "<nav class=\"toc\"><a href=\"#summary\">Summary</a><a href=\"#profiles\">Profiles</a>";
  for (const ReviewSubtaskSection& st : page.subtasks) {
    s << "<a href=\"#subtask-" << st.subtask << "\">Subtask " << st.subtask << "</a>";
  }
  for (const ReviewRobotSection& r : page.robots) s << "<a href=\"#" << HtmlEscape(r.id) << "\">" << HtmlEscape(r.title) << "</a>";
  s << "<a href=\"#editor\">Overrides</a></nav>\n";

  s << "<section id=\"summary\"><h2>Summary</h2>\n";
  Facts(s, page.summary);
  if (!page.flags.empty()) {
    s << "<h3>Look here first</h3>\n";
    Flags(s, page.flags);
  }
  s << "</section>\n";

  if (!page.video.empty()) {
    s << "<section id=\"replay\"><h2>Replay</h2>\n<figure><video id=\"replay-video\" controls loop muted preload=\"metadata\" "
         "width=\"640\" src=\""
      << HtmlEscape(page.video) << "\"></video><figcaption>" << HtmlEscape(page.video_caption) << "</figcaption></figure>\n</section>\n";
  }
  s << "<section id=\"profiles\"><h2>Motion profiles and segmentation</h2>\n";
  Images(s, page.overview);
  if (!page.table_header.empty()) {
    s << "<h3>Frame classification (Kang Tables 1–2)</h3>\n<table class=\"cls\"><thead><tr>";
    for (const std::string& h : page.table_header) s << "<th>" << HtmlEscape(h) << "</th>";
    s << "</tr></thead><tbody>\n";
    for (const auto& row : page.table_rows) {
      s << "<tr>";
      for (const std::string& cell : row) s << "<td>" << HtmlEscape(cell) << "</td>";
      s << "</tr>\n";
    }
    s << "</tbody></table>\n";
  }
  s << "</section>\n";

  for (const ReviewSubtaskSection& st : page.subtasks) {
    s << "<section id=\"subtask-" << st.subtask << "\"><h2>" << HtmlEscape(st.heading) << "</h2>\n";
    Flags(s, st.flags);
    Facts(s, st.facts);
    Images(s, st.images);
    if (!st.video.empty()) {
      s << "<h3>Replay</h3><video controls preload=\"none\" width=\"640\" src=\"" << HtmlEscape(st.video)
        << "\"></video>\n";
    }
    if (!st.printout.empty()) s << "<h3>Recognition printout</h3>\n<pre>" << HtmlEscape(st.printout) << "</pre>\n";
    s << "</section>\n";
  }

  for (const ReviewRobotSection& r : page.robots) {
    s << "<section id=\"" << HtmlEscape(r.id) << "\"><h2>" << HtmlEscape("Robot execution — " + r.title) << "</h2>\n";
    Facts(s, r.facts);
    if (!r.video.empty()) {
      s << "<figure><video controls loop muted preload=\"metadata\" width=\"640\" src=\"" << HtmlEscape(r.video)
        << "\"></video><figcaption>" << HtmlEscape(r.video_caption) << "</figcaption></figure>\n";
    }
    Images(s, r.images);
    s << "</section>\n";
  }

  s << "<section id=\"editor\" class=\"editor\"><h2>Overrides</h2>\n"
    << "<p>Move a breakpoint or pick another grasp label, then export the overrides and apply them with "
    << "<code>pbd override " << HtmlEscape(page.session_file) << " --from overrides.json</code>. Frames 1–"
    << (page.num_frames - 2) << ".</p>\n<table><thead><tr><th>Subtask</th><th>Grasp frame</th><th>Ungrasp frame</th>"
    << "<th>Grasp label</th><th>Grasped object</th></tr></thead><tbody>\n";
  nlohmann::ordered_json editor;
  editor["num_frames"] = page.num_frames;
  editor["base_digest"] = page.base_digest;
  editor["subtasks"] = nlohmann::ordered_json::array();
  for (const ReviewSubtaskSection& st : page.subtasks) {
    const std::string n = std::to_string(st.subtask);
    s << "<tr><td>" << st.subtask << "</td><td><input type=\"number\" id=\"grasp-" << n << "\" min=\"1\" max=\""
      << page.num_frames - 2 << "\" value=\"" << st.grasp_frame << "\"></td><td><input type=\"number\" id=\"ungrasp-"
      << n << "\" min=\"1\" max=\"" << page.num_frames - 2 << "\" value=\"" << st.ungrasp_frame
      << "\"></td><td><select id=\"label-" << n << "\">";
    for (const auto& [id, name] : st.label_names.empty() ? page.labels : st.label_names) {
      s << "<option value=\"" << HtmlEscape(id) << "\"" << (id == st.label ? " selected" : "") << ">"
        << HtmlEscape(name) << "</option>";
    }
    s << "</select>" << (st.label_overridden ? " (override)" : "") << "</td><td><select id=\"object-" << n << "\">";
    if (st.object.empty()) s << "<option value=\"\" selected>(none)</option>";
    for (const std::string& o : page.objects) {
      s << "<option value=\"" << HtmlEscape(o) << "\"" << (o == st.object ? " selected" : "") << ">" << HtmlEscape(o)
        << "</option>";
    }
    s << "</select></td></tr>\n";
    editor["subtasks"].push_back({{"subtask", st.subtask},
                                  {"grasp_frame", st.grasp_frame},
                                  {"ungrasp_frame", st.ungrasp_frame},
                                  {"label", st.label},
                                  {"object", st.object}});
  }
  s << "</tbody></table>\n<p class=\"error\" id=\"editor-error\"></p>\n"
    << "<p><button id=\"export-overrides\" type=\"button\">Export overrides.json</button></p>\n"
    << "<textarea id=\"overrides-output\" readonly aria-label=\"exported overrides\"></textarea>\n</section>\n";
  s << "</main>\n<script type=\"application/json\" id=\"editor-data\">" << EscapeScriptJson(editor.dump())
    << "</script>\n<script>" << kScript << "</script>\n</body>\n</html>\n";
  return s.str();
}

}  // namespace pbd

namespace pbd {

std::string WriteBatchIndexHtml(const std::string& title, const std::vector<BatchIndexRow>& rows) {
  size_t columns = 0;
  std::vector<std::string> robots;
  for (const BatchIndexRow& r : rows) {
    columns = std::max(columns, r.subtasks.size());
    for (const auto& [robot, outcome] : r.robots) {
      if (std::find(robots.begin(), robots.end(), robot) == robots.end()) robots.push_back(robot);
    }
  }
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << HtmlEscape(title)
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<header><h1>" << HtmlEscape(title)
    << "</h1></header>\n<main>\n<section><h2>" << rows.size() << " sessions</h2>\n<table class=\"cls\"><thead><tr>"
    << "<th>Session</th><th>Status</th><th>Acceptance</th>";
  for (size_t i = 0; i < columns; ++i) s << "<th>Subtask " << i + 1 << "</th>";
  for (const std::string& robot : robots) s << "<th>Robot plan: " << HtmlEscape(robot) << "</th>";
  s << "</tr></thead><tbody>\n";
  for (const BatchIndexRow& r : rows) {
    s << "<tr><td>";
    if (!r.report.empty() && !r.failed) {
      s << "<a href=\"" << HtmlEscape(r.report) << "\">" << HtmlEscape(r.name) << "</a>";
    } else {
      s << HtmlEscape(r.name);
    }
    s << "</td><td" << (r.failed ? " style=\"color:var(--alert)\"" : "") << ">" << HtmlEscape(r.status) << "</td><td>"
      << HtmlEscape(r.acceptance) << "</td>";
    for (size_t i = 0; i < columns; ++i) s << "<td>" << (i < r.subtasks.size() ? HtmlEscape(r.subtasks[i]) : "") << "</td>";
    for (const std::string& robot : robots) {
      std::string cell;
      for (const auto& [name, outcome] : r.robots) {
        if (name == robot) cell = outcome;
      }
      const bool bad = cell.rfind("infeasible", 0) == 0;
      s << "<td" << (bad ? " style=\"color:var(--warn)\"" : "") << ">" << HtmlEscape(cell) << "</td>";
    }
    s << "</tr>\n";
  }
  s << "</tbody></table>\n</section>\n</main>\n</body>\n</html>\n";
  return s.str();
}

}  // namespace pbd

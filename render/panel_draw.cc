// The review panels drawn with Dear ImGui's ImDrawList (docs/rendering.md "Panels"). Pure drawing:
// the data were validated by panels.cc. Every length is a logical-pixel constant times Canvas::s.
#include "render/panel_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace pbd::render::panel_internal {
namespace {

// ---- colours -------------------------------------------------------------------------------
ImU32 Hex(std::uint32_t rgb, float alpha = 1.0f) {
  const int a = static_cast<int>(std::lround(255.0f * std::clamp(alpha, 0.0f, 1.0f)));
  return IM_COL32((rgb >> 16) & 0xff, (rgb >> 8) & 0xff, rgb & 0xff, a);
}
ImU32 Col(const Rgba& c, float alpha = 1.0f) {
  auto q = [](float v) { return static_cast<int>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f))); };
  return IM_COL32(q(c[0]), q(c[1]), q(c[2]), q(alpha));
}
// c mixed towards white by (1 − k): an opaque tint.
ImU32 Tint(const Rgba& c, float k) {
  return Col({1.0f - k * (1.0f - c[0]), 1.0f - k * (1.0f - c[1]), 1.0f - k * (1.0f - c[2]), 1.0f});
}
// c darkened by factor k (0..1).
ImU32 Dark(const Rgba& c, float k) { return Col({c[0] * k, c[1] * k, c[2] * k, 1.0f}); }

constexpr std::uint32_t kInk = 0x1F2937, kMuted = 0x5B6472, kFaint = 0x8A93A0, kBorder = 0xD5DAE1,
                        kGrid = 0xE8EBEF, kCard = 0xFFFFFF, kHeaderFill = 0xF7F8FA, kAccent = 0x2563EB,
                        kWarn = 0xD97706;

// ---- text ----------------------------------------------------------------------------------
float TextW(ImFont* f, float size, const std::string& t) {
  return f->CalcTextSizeA(size, 1e9f, 0.0f, t.c_str(), t.c_str() + t.size()).x;
}
// Cuts `t` at a code-point boundary and appends "…" so that it fits `max_w`.
std::string Ellipsize(ImFont* f, float size, const std::string& t, float max_w) {
  if (TextW(f, size, t) <= max_w) return t;
  const std::string dots = "\xE2\x80\xA6";
  std::string out;
  std::size_t i = 0;
  while (i < t.size()) {
    std::size_t j = i + 1;
    while (j < t.size() && (static_cast<unsigned char>(t[j]) & 0xC0) == 0x80) ++j;
    const std::string next = t.substr(0, j);
    if (TextW(f, size, next + dots) > max_w) break;
    out = next;
    i = j;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out + dots;
}
void Text(const Canvas& c, ImFont* f, ImVec2 p, ImU32 col, const std::string& t, float size = 0) {
  c.dl->AddText(f, size > 0 ? size : f->FontSize, ImVec2(std::round(p.x), std::round(p.y)), col, t.c_str(),
                t.c_str() + t.size());
}
// "P_1": base "P", subscript "1" in the small font, lowered.
struct Rich {
  std::string base, sub;
};
Rich SplitRich(const std::string& t) {
  const std::size_t u = t.find('_');
  if (u == std::string::npos) return {t, ""};
  return {t.substr(0, u), t.substr(u + 1)};
}
float RichW(const Canvas& c, ImFont* f, float size, const std::string& t) {
  const Rich r = SplitRich(t);
  const float sub_size = size * 0.72f;
  return TextW(f, size, r.base) + (r.sub.empty() ? 0.0f : 1.0f * c.s + TextW(c.fonts->body, sub_size, r.sub));
}
void RichText(const Canvas& c, ImFont* f, ImVec2 p, ImU32 col, const std::string& t, float size) {
  const Rich r = SplitRich(t);
  Text(c, f, p, col, r.base, size);
  if (r.sub.empty()) return;
  const float sub_size = size * 0.72f;
  Text(c, c.fonts->body, ImVec2(p.x + TextW(f, size, r.base) + 1.0f * c.s, p.y + size * 0.42f), col, r.sub, sub_size);
}

// ---- geometry helpers ----------------------------------------------------------------------
float Snap(float v) { return std::floor(v) + 0.5f; }

// The smallest of {1, 2, 5} × 10^k that is ≥ raw (raw > 0).
double NiceStep(double raw) {
  if (!(raw > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  }
  return 10 * p;
}
std::string FormatTick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : std::min(4, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

void DashedVLine(ImDrawList* dl, float x, float y0, float y1, ImU32 col, float thickness, float on, float off) {
  for (float y = y0; y < y1; y += on + off) dl->AddLine(ImVec2(x, y), ImVec2(x, std::min(y + on, y1)), col, thickness);
}

void Arrow(const Canvas& c, ImVec2 tip, ImVec2 dir, ImU32 col, float size) {
  const float len = std::sqrt(dir.x * dir.x + dir.y * dir.y);
  if (len <= 0) return;
  const ImVec2 d(dir.x / len, dir.y / len), n(-d.y, d.x);
  const ImVec2 back(tip.x - d.x * size, tip.y - d.y * size);
  c.dl->AddTriangleFilled(tip, ImVec2(back.x + n.x * size * 0.45f, back.y + n.y * size * 0.45f),
                          ImVec2(back.x - n.x * size * 0.45f, back.y - n.y * size * 0.45f), col);
}

// A card with a title bar; returns the content rectangle (padded).
PanelRect DrawCard(const Canvas& c, const PanelRect& r, const std::string& title, float title_h) {
  const float s = c.s, round = 6 * s;
  c.dl->AddRect(ImVec2(r.x0 + 0.5f * s, r.y0 + 1.5f * s), ImVec2(r.x1 + 0.5f * s, r.y1 + 1.5f * s), Hex(0x0F172A, 0.07f), round, 0, 2.0f * s);
  c.dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), Hex(kCard), round);
  c.dl->AddRectFilled(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y0 + title_h), Hex(kHeaderFill), round, ImDrawFlags_RoundCornersTop);
  c.dl->AddLine(ImVec2(r.x0, Snap(r.y0 + title_h)), ImVec2(r.x1, Snap(r.y0 + title_h)), Hex(kBorder), 1.0f * s);
  c.dl->AddRect(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), Hex(kBorder), round, 0, 1.0f * s);
  ImFont* f = c.fonts->title;
  const std::string t = Ellipsize(f, f->FontSize, title, r.x1 - r.x0 - 28 * s);
  Text(c, f, ImVec2(r.x0 + 14 * s, r.y0 + 0.5f * (title_h - f->FontSize)), Hex(kInk), t);
  return {r.x0 + 14 * s, r.y0 + title_h + 10 * s, r.x1 - 14 * s, r.y1 - 12 * s};
}
constexpr float kTitleH = 36.0f;
constexpr float kCardMargin = 8.0f;

PanelRect StandaloneCard(float w, float h, float s) {
  return {kCardMargin * s, kCardMargin * s, w - kCardMargin * s, h - kCardMargin * s};
}

// ---- (a) profiles ----------------------------------------------------------------------------
float FrameX(const PanelRect& plot, int n, double frame) {
  return plot.x0 + static_cast<float>(frame / std::max(1, n - 1)) * (plot.x1 - plot.x0);
}

void DrawProfilesContent(const Canvas& c, const PanelRect& a, const ProfilePanelData& d) {
  const float s = c.s;
  ImDrawList* dl = c.dl;
  const int n = static_cast<int>(d.t.size());
  const std::vector<PanelRect> plots = CalcProfilePlotRects(a, static_cast<int>(d.series.size()), s);
  if (plots.empty()) return;
  const float px0 = plots.front().x0, px1 = plots.front().x1;
  const float top = plots.front().y0, bottom = plots.back().y1;
  ImFont* small = c.fonts->small;
  ImFont* body = c.fonts->body;

  // Legend: the phases present, then the breakpoint line styles.
  {
    float x = px0;
    const float y = a.y0 + 2 * s, box = 11 * s;
    auto item_room = [&](float w) { return x + w <= a.x1; };
    const PanelPhase phases[] = {PanelPhase::kPregrasp, PanelPhase::kGrasp, PanelPhase::kManipulation,
                                 PanelPhase::kUngrasp, PanelPhase::kDepart};
    const char* names[] = {"pregrasp", "grasp", "manipulation", "ungrasp", "depart"};
    for (int k = 0; k < 5; ++k) {
      bool present = false;
      for (const ProfileBand& b : d.bands) present = present || b.phase == phases[k];
      if (!present) continue;
      const float w = box + 5 * s + TextW(body, body->FontSize, names[k]) + 16 * s;
      if (!item_room(w)) break;
      const Rgba pc = PanelPhaseColor(phases[k]);
      dl->AddRectFilled(ImVec2(x, y + 2 * s), ImVec2(x + box, y + 2 * s + box), Tint(pc, 0.45f), 2 * s);
      dl->AddRect(ImVec2(x, y + 2 * s), ImVec2(x + box, y + 2 * s + box), Col(pc), 2 * s, 0, 1.0f * s);
      Text(c, body, ImVec2(x + box + 5 * s, y), Hex(kMuted), names[k]);
      x += w;
    }
    bool any_low = false, any_g = false, any_u = false;
    for (const ProfileBreakpoint& b : d.breakpoints) {
      any_low = any_low || b.low_confidence;
      any_g = any_g || b.kind == PanelPhase::kGrasp;
      any_u = any_u || b.kind != PanelPhase::kGrasp;
    }
    x += 8 * s;
    auto line_item = [&](const char* label, ImU32 col, bool dashed) {
      const float w = 18 * s + TextW(body, body->FontSize, label) + 16 * s;
      if (!item_room(w)) return;
      const float cx = Snap(x + 6 * s);
      if (dashed) DashedVLine(dl, cx, y + 1 * s, y + 15 * s, col, 1.5f * s, 4 * s, 2.5f * s);
      else dl->AddLine(ImVec2(cx, y + 1 * s), ImVec2(cx, y + 15 * s), col, 2.0f * s);
      Text(c, body, ImVec2(x + 14 * s, y), Hex(kMuted), label);
      x += w;
    };
    if (any_g || any_u) {  // one item: the grasp and ungrasp line colours side by side
      const float w = 24 * s + TextW(body, body->FontSize, "breakpoints") + 16 * s;
      if (item_room(w)) {
        const float x0 = Snap(x + 3 * s), x1 = Snap(x + 10 * s);
        if (any_g) dl->AddLine(ImVec2(x0, y + 1 * s), ImVec2(x0, y + 15 * s), Dark(PanelPhaseColor(PanelPhase::kGrasp), 0.85f), 2.0f * s);
        if (any_u) dl->AddLine(ImVec2(x1, y + 1 * s), ImVec2(x1, y + 15 * s), Dark(PanelPhaseColor(PanelPhase::kUngrasp), 0.85f), 2.0f * s);
        Text(c, body, ImVec2(x + 18 * s, y), Hex(kMuted), "breakpoints");
        x += w;
      }
    }
    if (any_low) line_item("low confidence", Hex(kWarn), true);
  }

  // Frame and time ticks.
  const float plot_w = std::max(1.0f, px1 - px0);
  const double frame_step = std::max(1.0, NiceStep(54.0 * s * (n - 1) / plot_w));
  std::vector<int> frame_ticks;
  for (double f = 0; f <= n - 1 + 1e-9; f += frame_step) frame_ticks.push_back(static_cast<int>(std::lround(f)));

  for (std::size_t i = 0; i < plots.size(); ++i) {
    const PanelRect& p = plots[i];
    const ProfileSeries& ser = d.series[i];
    dl->PushClipRect(ImVec2(p.x0, p.y0), ImVec2(p.x1, p.y1), true);
    // Phase bands.
    for (const ProfileBand& b : d.bands) {
      const float x0 = std::max(p.x0, FrameX(p, n, b.first_frame - 0.5)), x1 = std::min(p.x1, FrameX(p, n, b.last_frame + 0.5));
      const bool instant = b.phase == PanelPhase::kGrasp || b.phase == PanelPhase::kUngrasp;
      dl->AddRectFilled(ImVec2(x0, p.y0), ImVec2(x1, p.y1), Tint(PanelPhaseColor(b.phase), instant ? 0.30f : 0.13f));
    }
    // Grid.
    const float ph = p.y1 - p.y0;
    const double y_step = NiceStep(d.y_max / std::clamp(std::floor(ph / (34.0 * s)), 1.0, 5.0));
    for (double v = y_step; v < d.y_max - 1e-9; v += y_step) {
      const float y = Snap(p.y1 - static_cast<float>(v / d.y_max) * ph);
      dl->AddLine(ImVec2(p.x0, y), ImVec2(p.x1, y), Hex(0x1F2937, 0.09f), 1.0f * s);
    }
    for (int f : frame_ticks) {
      const float x = Snap(FrameX(p, n, f));
      dl->AddLine(ImVec2(x, p.y0), ImVec2(x, p.y1), Hex(0x1F2937, 0.06f), 1.0f * s);
    }
    // The series: a faint area under the curve, then the anti-aliased line.
    const ImU32 line_col = Col(ser.color), fill_col = Col(ser.color, 0.10f);
    auto to_pt = [&](int k) {
      const double v = std::clamp(ser.values[k], -0.05 * d.y_max, 1.05 * d.y_max);
      return ImVec2(FrameX(p, n, k), p.y1 - static_cast<float>(v / d.y_max) * ph);
    };
    // The area under each finite run as one strip mesh (two shared vertices per frame, no AA fringe).
    for (int k0 = 0; k0 < n;) {
      if (!std::isfinite(ser.values[k0])) {
        ++k0;
        continue;
      }
      int k1 = k0;
      while (k1 + 1 < n && std::isfinite(ser.values[k1 + 1]) && k1 + 1 - k0 < 30000) ++k1;
      if (k1 > k0) {
        const int m = k1 - k0 + 1;
        dl->PrimReserve(6 * (m - 1), 2 * m);
        const ImVec2 uv = ImGui::GetFontTexUvWhitePixel();
        const auto base = static_cast<ImDrawIdx>(dl->_VtxCurrentIdx);
        for (int k = k0; k <= k1; ++k) {
          const ImVec2 top_pt = to_pt(k);
          dl->PrimWriteVtx(top_pt, uv, fill_col);
          dl->PrimWriteVtx(ImVec2(top_pt.x, p.y1), uv, fill_col);
        }
        for (int k = 0; k + 1 < m; ++k) {
          const auto i0 = static_cast<ImDrawIdx>(base + 2 * k);
          dl->PrimWriteIdx(i0), dl->PrimWriteIdx(static_cast<ImDrawIdx>(i0 + 2)), dl->PrimWriteIdx(static_cast<ImDrawIdx>(i0 + 3));
          dl->PrimWriteIdx(i0), dl->PrimWriteIdx(static_cast<ImDrawIdx>(i0 + 3)), dl->PrimWriteIdx(static_cast<ImDrawIdx>(i0 + 1));
        }
      }
      k0 = k1 + 1;
    }
    std::vector<ImVec2> run;
    auto flush = [&] {
      if (run.size() >= 2) dl->AddPolyline(run.data(), static_cast<int>(run.size()), line_col, 0, 1.75f * s);
      else if (run.size() == 1) dl->AddCircleFilled(run[0], 1.5f * s, line_col);
      run.clear();
    };
    for (int k = 0; k < n; ++k) {
      if (std::isfinite(ser.values[k])) run.push_back(to_pt(k));
      else flush();
    }
    flush();
    dl->PopClipRect();
    dl->AddRect(ImVec2(Snap(p.x0), Snap(p.y0)), ImVec2(Snap(p.x1), Snap(p.y1)), Hex(0xB8C0CC), 0, 0, 1.0f * s);
    // Y ticks.
    for (double v = 0; v <= d.y_max + 1e-9; v += y_step) {
      const float y = p.y1 - static_cast<float>(v / d.y_max) * ph;
      const std::string t = FormatTick(v, y_step);
      const float tw = TextW(small, small->FontSize, t);
      dl->AddLine(ImVec2(p.x0 - 4 * s, Snap(y)), ImVec2(p.x0, Snap(y)), Hex(0x8A93A0), 1.0f * s);
      Text(c, small, ImVec2(p.x0 - 7 * s - tw, std::clamp(y - 0.5f * small->FontSize, p.y0 - 2 * s, p.y1 - small->FontSize + 2 * s)),
           Hex(kMuted), t);
    }
    // Series name, top right inside the plot on a translucent plate.
    {
      const float tw = TextW(body, body->FontSize, ser.name);
      const float bx1 = p.x1 - 6 * s, bx0 = std::max(p.x0 + 2 * s, bx1 - tw - 32 * s);
      const float by0 = p.y0 + 5 * s, by1 = by0 + body->FontSize + 6 * s;
      dl->AddRectFilled(ImVec2(bx0, by0), ImVec2(bx1, by1), Hex(0xFFFFFF, 0.88f), 3 * s);
      dl->AddRect(ImVec2(bx0, by0), ImVec2(bx1, by1), Hex(kBorder), 3 * s, 0, 1.0f * s);
      const float ly = 0.5f * (by0 + by1);
      dl->AddLine(ImVec2(bx0 + 6 * s, ly), ImVec2(bx0 + 18 * s, ly), line_col, 2.5f * s);
      const std::string name = Ellipsize(body, body->FontSize, ser.name, bx1 - bx0 - 28 * s);
      Text(c, body, ImVec2(bx0 + 22 * s, by0 + 3 * s), Hex(kInk), name);
    }
  }

  // Breakpoints: a line through every plot, its label above the first.
  float row_right[2] = {-1e9f, -1e9f};
  for (const ProfileBreakpoint& b : d.breakpoints) {
    // A 2-pixel line (at scale 1) centred on the frame's x, snapped to the pixel grid so that it is crisp.
    const float thick = std::max(1.0f, std::round(2.0f * s));
    const float x = static_cast<int>(thick) % 2 == 0 ? std::round(FrameX(plots.front(), n, b.frame)) : Snap(FrameX(plots.front(), n, b.frame));
    const ImU32 col = b.low_confidence ? Hex(kWarn) : Dark(PanelPhaseColor(b.kind), 0.85f);
    if (b.low_confidence) DashedVLine(dl, x, top, bottom, col, thick, 5 * s, 3.5f * s);
    else dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), col, thick);
    std::string label = b.label;
    if (b.low_confidence) label += " ?";
    const float tw = TextW(small, small->FontSize, label) + 10 * s;
    float lx0 = std::clamp(x - 0.5f * tw, a.x0, a.x1 - tw);
    int row = lx0 > row_right[0] + 3 * s ? 0 : (lx0 > row_right[1] + 3 * s ? 1 : 0);
    row_right[row] = lx0 + tw;
    const float ly1 = top - 4 * s - row * 18 * s, ly0 = ly1 - small->FontSize - 4 * s;
    dl->AddLine(ImVec2(x, ly1), ImVec2(x, top), col, 1.0f * s);
    dl->AddRectFilled(ImVec2(lx0, ly0), ImVec2(lx0 + tw, ly1), b.low_confidence ? Hex(0xFEF3C7) : Tint(PanelPhaseColor(b.kind), 0.16f), 3 * s);
    dl->AddRect(ImVec2(lx0, ly0), ImVec2(lx0 + tw, ly1), col, 3 * s, 0, 1.0f * s);
    Text(c, small, ImVec2(lx0 + 5 * s, ly0 + 2 * s), Hex(kInk), label);
  }

  // Bottom axes: frame numbers, then times.
  const float fy = bottom + 4 * s;
  for (int f : frame_ticks) {
    const float x = Snap(FrameX(plots.back(), n, f));
    dl->AddLine(ImVec2(x, bottom), ImVec2(x, bottom + 4 * s), Hex(0x8A93A0), 1.0f * s);
    const std::string t = std::to_string(f);
    const float tw = TextW(small, small->FontSize, t);
    Text(c, small, ImVec2(std::clamp(x - 0.5f * tw, px0 - 4 * s, px1 - tw + 4 * s), fy + 1 * s), Hex(kInk), t);
  }
  Text(c, small, ImVec2(px0 - 8 * s - TextW(small, small->FontSize, "frame"), fy + 1 * s), Hex(kMuted), "frame");
  const float ty = fy + 17 * s;
  const double t0 = d.t.front(), t1 = d.t.back();
  const double t_step = NiceStep(64.0 * s * (t1 - t0) / plot_w);
  std::size_t seg = 0;
  for (double tv = std::ceil(t0 / t_step - 1e-9) * t_step; tv <= t1 + 1e-9 * t_step; tv += t_step) {
    while (seg + 2 < d.t.size() && d.t[seg + 1] < tv) ++seg;
    const double frac = std::clamp((tv - d.t[seg]) / (d.t[seg + 1] - d.t[seg]), 0.0, 1.0);
    const float x = FrameX(plots.back(), n, seg + frac);
    const std::string t = FormatTick(tv, t_step);
    const float tw = TextW(small, small->FontSize, t);
    Text(c, small, ImVec2(std::clamp(x - 0.5f * tw, px0 - 4 * s, px1 - tw + 4 * s), ty + 1 * s), Hex(kFaint), t);
  }
  Text(c, small, ImVec2(px0 - 8 * s - TextW(small, small->FontSize, "t (s)"), ty + 1 * s), Hex(kFaint), "t (s)");
}

// ---- (b) table -----------------------------------------------------------------------------
constexpr float kTableHeaderH = 32.0f, kTableRowH = 27.0f, kTableCaptionH = 22.0f;

void DrawTableContent(const Canvas& c, const PanelRect& a, const TablePanelData& d) {
  const float s = c.s;
  ImDrawList* dl = c.dl;
  ImFont* body = c.fonts->body;
  ImFont* bold = c.fonts->bold;
  const std::size_t nc = d.columns.size();
  const float header_h = kTableHeaderH * s, row_h = kTableRowH * s;
  const float avail = a.x1 - a.x0;
  // Natural column widths; when they do not fit, narrower padding, then the small font for cells.
  std::vector<float> w(nc, 0);
  float pad = 12 * s, total = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (attempt == 1) pad = 5 * s;
    if (attempt == 2) body = c.fonts->small;
    total = 0;
    for (std::size_t j = 0; j < nc; ++j) {
      w[j] = RichW(c, bold, bold->FontSize, d.columns[j].header) + 2 * pad;
      for (const auto& row : d.rows) w[j] = std::max(w[j], TextW(body, body->FontSize, row[j]) + 2 * pad);
      total += w[j];
    }
    if (total <= avail) break;
  }
  if (total < avail) {
    const float extra = (avail - total) / static_cast<float>(nc);
    for (float& v : w) v += extra;
  } else if (nc > 1 && w[0] < 0.5f * avail) {  // keep the first (index) column, shrink the rest
    const float k = (avail - w[0]) / (total - w[0]);
    for (std::size_t j = 1; j < nc; ++j) w[j] *= k;
  } else {
    for (float& v : w) v *= avail / total;
  }
  const float caption_h = d.caption.empty() ? 0 : kTableCaptionH * s;
  const int fit = std::max(0, static_cast<int>(std::floor((a.y1 - a.y0 - header_h - caption_h) / row_h)));
  const int nrows = static_cast<int>(d.rows.size());
  const int shown = nrows <= fit ? nrows : std::max(0, fit - 1);
  const float table_h = header_h + row_h * static_cast<float>(shown + (shown < nrows ? 1 : 0));
  // Header.
  float x = a.x0;
  dl->AddRectFilled(ImVec2(a.x0, a.y0), ImVec2(a.x1, a.y0 + header_h), Hex(0xF1F3F6), 4 * s, ImDrawFlags_RoundCornersTop);
  for (std::size_t j = 0; j < nc; ++j) {
    const TableColumn& col = d.columns[j];
    if (col.accent[3] > 0) {
      dl->AddRectFilled(ImVec2(x, a.y0), ImVec2(x + w[j], a.y0 + header_h), Tint(col.accent, 0.16f * col.accent[3]),
                        j == 0 ? 4 * s : 0, j == 0 ? ImDrawFlags_RoundCornersTopLeft : 0);
      dl->AddRectFilled(ImVec2(x, a.y0 + header_h - 3 * s), ImVec2(x + w[j], a.y0 + header_h), Col(col.accent));
    }
    const float tw = RichW(c, bold, bold->FontSize, col.header);
    RichText(c, bold, ImVec2(x + 0.5f * (w[j] - tw), a.y0 + 0.5f * (header_h - bold->FontSize) - 1 * s), Hex(kInk),
             col.header, bold->FontSize);
    x += w[j];
  }
  // Rows.
  for (int i = 0; i < shown; ++i) {
    const float y0 = a.y0 + header_h + row_h * static_cast<float>(i);
    if (i % 2 == 1) dl->AddRectFilled(ImVec2(a.x0, y0), ImVec2(a.x1, y0 + row_h), Hex(0xF8F9FB));
    x = a.x0;
    for (std::size_t j = 0; j < nc; ++j) {
      const std::string t = Ellipsize(body, body->FontSize, d.rows[i][j], w[j] - 2 * std::min(pad, 6 * s));
      const float tw = TextW(body, body->FontSize, t);
      Text(c, j == 0 && body == c.fonts->body ? bold : body, ImVec2(x + 0.5f * (w[j] - tw), y0 + 0.5f * (row_h - body->FontSize)),
           j == 0 ? Hex(kMuted) : Hex(kInk), t);
      x += w[j];
    }
    dl->AddLine(ImVec2(a.x0, Snap(y0 + row_h)), ImVec2(a.x1, Snap(y0 + row_h)), Hex(kGrid), 1.0f * s);
  }
  if (shown < nrows) {
    const float y0 = a.y0 + header_h + row_h * static_cast<float>(shown);
    const std::string t = "\xE2\x80\xA6 " + std::to_string(nrows - shown) + " more rows";
    Text(c, body, ImVec2(a.x0 + pad, y0 + 0.5f * (row_h - body->FontSize)), Hex(kFaint), t);
  }
  // Column separators and outline.
  x = a.x0;
  for (std::size_t j = 0; j + 1 < nc; ++j) {
    x += w[j];
    dl->AddLine(ImVec2(Snap(x), a.y0), ImVec2(Snap(x), a.y0 + table_h), Hex(kGrid), 1.0f * s);
  }
  dl->AddRect(ImVec2(a.x0, a.y0), ImVec2(a.x1, a.y0 + table_h), Hex(kBorder), 4 * s, 0, 1.0f * s);
  if (!d.caption.empty()) {
    ImFont* small = c.fonts->small;
    Text(c, small, ImVec2(a.x0 + 2 * s, a.y0 + table_h + 6 * s), Hex(kMuted),
         Ellipsize(small, small->FontSize, d.caption, a.x1 - a.x0));
  }
}

// ---- (c) state diagram ---------------------------------------------------------------------
void DrawStateDiagramContent(const Canvas& c0, const PanelRect& a, const StateDiagramData& d) {
  const int n = static_cast<int>(d.states.size());
  if (n == 0) {
    Text(c0, c0.fonts->body, ImVec2(a.x0, a.y0), Hex(kFaint), "no segmentation");
    return;
  }
  // Try zooms from 1 down to 0.7 until the wrapped layout fits the height.
  float z = 1.0f;
  int per_row = 1, rows = 1;
  float node_w = 0, node_h = 0, row_h = 0, gap = 0;
  // First choice: everything in one row at a zoom ≥ 0.7; else the largest zoom whose wrapped rows fit.
  // The gap between nodes is 84 units, or down to what its transition's label and detail need when
  // that puts one more state on each row (the spare width is then spread over the gaps).
  float widest_label = 0;  // at zoom 1 (px)
  for (const DiagramTransition& tr : d.transitions) {
    widest_label = std::max({widest_label, RichW(c0, c0.fonts->bold, c0.fonts->bold->FontSize, tr.label),
                             TextW(c0.fonts->small, c0.fonts->small->FontSize, tr.detail)});
  }
  auto layout = [&](float zz) {
    const float u = c0.s * zz;
    const float gap_max = 84 * u, gap_min = std::max(48 * u, zz * widest_label + 8 * u);
    node_w = 112 * u, node_h = 58 * u, row_h = node_h + 84 * u;
    // The initial-state marker's margin; wrapped rows also keep the elbow connector's on the right.
    float room = a.x1 - a.x0 - 34 * u;
    const auto fit = [&] { return std::max(1, static_cast<int>(std::floor((room - node_w) / (node_w + std::min(gap_min, gap_max)))) + 1); };
    per_row = fit();
    if (per_row < n) {
      room -= 14 * u;
      per_row = fit();
    }
    per_row = std::min(per_row, n);
    gap = per_row > 1 ? std::min(gap_max, (room - per_row * node_w) / static_cast<float>(per_row - 1)) : gap_max;
    rows = (n + per_row - 1) / per_row;
    return rows * row_h + 10 * u <= a.y1 - a.y0;
  };
  bool one_row = false;
  for (z = 1.0f; z >= 0.699f; z -= 0.05f) {
    if (layout(z) && rows == 1) {
      one_row = true;
      break;
    }
  }
  if (!one_row) {
    // Below 0.7 the 12-px details would shrink under 8.5 px: stop there (rows that do not fit are clipped).
    for (z = 1.0f; z >= 0.699f; z -= 0.05f) {
      if (layout(z)) break;
    }
    z = std::max(z, 0.7f);
    layout(z);
  }
  const float u = c0.s * z;
  Canvas c = c0;
  ImDrawList* dl = c.dl;
  dl->PushClipRect(ImVec2(a.x0 - 10 * c.s, a.y0 - 8 * c.s), ImVec2(a.x1 + 10 * c.s, a.y1 + 8 * c.s), true);
  struct PopClip {
    ImDrawList* dl;
    ~PopClip() { dl->PopClipRect(); }
  } pop_clip{dl};
  ImFont* title = c.fonts->title;
  ImFont* small = c.fonts->small;
  ImFont* bold = c.fonts->bold;
  const float tsize = title->FontSize * z, ssize = small->FontSize * z, bsize = bold->FontSize * z;
  const float used_w = per_row * node_w + (per_row - 1) * gap;
  const float x_start = a.x0 + std::max(28 * u, 0.5f * (a.x1 - a.x0 - used_w));
  const float y_start = a.y0 + std::max(30 * u, 0.5f * (a.y1 - a.y0 - rows * row_h) + 30 * u);
  std::vector<ImVec2> centre(n);
  for (int i = 0; i < n; ++i) {
    const int r = i / per_row, k = i % per_row;
    centre[i] = ImVec2(x_start + k * (node_w + gap) + 0.5f * node_w, y_start + r * row_h + 0.5f * node_h);
  }
  // Rows that would be cut by the panel's bottom are not drawn, and "… k more states" says so (as
  // the table's and the text's panels do); the standalone diagram has room for every state.
  ImFont* body = c.fonts->body;
  const float note_h = body->FontSize + 10 * c.s;
  const auto row_bottom = [&](int r) { return y_start + r * row_h + node_h + 7 * u + ssize; };
  int visible_rows = rows;
  if (row_bottom(rows - 1) > a.y1 + 8 * c.s) {
    visible_rows = 1;
    while (visible_rows + 1 < rows && row_bottom(visible_rows) <= a.y1 - note_h) ++visible_rows;
  }
  const int visible = std::min(n, visible_rows * per_row);
  if (visible < n) {
    Text(c, body, ImVec2(a.x0 + 4 * c.s, a.y1 - body->FontSize - 2 * c.s), Hex(kFaint),
         "\xE2\x80\xA6 " + std::to_string(n - visible) + (n - visible == 1 ? " more state" : " more states"));
  }
  auto label_at = [&](ImVec2 m, const DiagramTransition& tr, ImU32 col) {
    const float lw = RichW(c, bold, bsize, tr.label), dw = TextW(small, ssize, tr.detail);
    RichText(c, bold, ImVec2(m.x - 0.5f * lw, m.y - bsize - 5 * u), col, tr.label, bsize);
    Text(c, small, ImVec2(m.x - 0.5f * dw, m.y + 5 * u), Hex(kMuted), tr.detail, ssize);
  };
  // Transitions under the nodes.
  for (const DiagramTransition& tr : d.transitions) {
    if (tr.from >= visible || tr.to >= visible) continue;
    const ImU32 col = Dark(PanelPhaseColor(tr.kind), 0.85f);
    const ImVec2 p = centre[tr.from], q = centre[tr.to];
    const bool same_row = std::abs(p.y - q.y) < 1;
    if (same_row && tr.to == tr.from + 1) {
      const ImVec2 s0(p.x + 0.5f * node_w + 3 * u, p.y), s1(q.x - 0.5f * node_w - 3 * u, q.y);
      dl->AddLine(s0, ImVec2(s1.x - 6 * u, s1.y), col, 1.75f * u);
      Arrow(c, s1, ImVec2(1, 0), col, 10 * u);
      label_at(ImVec2(0.5f * (s0.x + s1.x), p.y), tr, col);
    } else if (same_row) {
      const float lift = 46 * u;
      const ImVec2 s0(p.x, p.y - 0.5f * node_h), s1(q.x, q.y - 0.5f * node_h - 3 * u);
      dl->AddBezierCubic(s0, ImVec2(s0.x, s0.y - lift), ImVec2(s1.x, s1.y - lift), ImVec2(s1.x, s1.y - 6 * u), col, 1.75f * u);
      Arrow(c, s1, ImVec2(0, 1), col, 10 * u);
      label_at(ImVec2(0.5f * (s0.x + s1.x), s0.y - 0.75f * lift), tr, col);
    } else {  // into another row: down, across the row gap, down (an elbow connector)
      // Out of the source's right side (clear of its detail text), down, across the row gap, down.
      const ImVec2 s0(p.x + 0.5f * node_w + 3 * u, p.y), s1(q.x, q.y - 0.5f * node_h - 3 * u);
      const float xr = std::min(s0.x + 16 * u, a.x1 - 2 * u);
      const float ym = std::round(p.y + 0.5f * node_h + 50 * u) + 0.5f;
      const ImVec2 pts[5] = {s0, ImVec2(xr, s0.y), ImVec2(xr, ym), ImVec2(s1.x, ym), ImVec2(s1.x, s1.y - 6 * u)};
      dl->AddPolyline(pts, 5, col, 0, 1.75f * u);
      Arrow(c, s1, ImVec2(0, 1), col, 10 * u);
      const float lw = RichW(c, bold, bsize, tr.label);
      const float mx = 0.5f * (xr + s1.x);
      RichText(c, bold, ImVec2(mx - lw - 4 * u, ym - bsize - 5 * u), col, tr.label, bsize);
      Text(c, small, ImVec2(mx + 4 * u, ym - ssize - 5 * u), Hex(kMuted), tr.detail, ssize);
    }
  }
  // The initial-state marker into the first state.
  {
    const ImVec2 p = centre[0];
    const float x1 = p.x - 0.5f * node_w - 3 * u;
    dl->AddCircleFilled(ImVec2(x1 - 22 * u, p.y), 5 * u, Hex(kInk));
    dl->AddLine(ImVec2(x1 - 17 * u, p.y), ImVec2(x1 - 6 * u, p.y), Hex(kInk), 1.5f * u);
    Arrow(c, ImVec2(x1, p.y), ImVec2(1, 0), Hex(kInk), 8 * u);
  }
  for (int i = 0; i < visible; ++i) {
    const DiagramState& st = d.states[i];
    const Rgba pc = PanelPhaseColor(st.phase);
    const ImVec2 p0(centre[i].x - 0.5f * node_w, centre[i].y - 0.5f * node_h), p1(centre[i].x + 0.5f * node_w, centre[i].y + 0.5f * node_h);
    const float round = 0.5f * node_h;
    dl->AddRectFilled(ImVec2(p0.x, p0.y + 2 * u), ImVec2(p1.x, p1.y + 2 * u), Hex(0x0F172A, 0.07f), round);
    dl->AddRectFilled(p0, p1, Tint(pc, 0.16f), round);
    dl->AddRect(p0, p1, Col(pc), round, 0, 2.0f * u);
    if (st.phase == PanelPhase::kDepart) {  // final state: a double outline
      dl->AddRect(ImVec2(p0.x + 4 * u, p0.y + 4 * u), ImVec2(p1.x - 4 * u, p1.y - 4 * u), Col(pc), round - 4 * u, 0, 1.25f * u);
    }
    const float nw = RichW(c, title, tsize, st.name);
    RichText(c, title, ImVec2(centre[i].x - 0.5f * nw, centre[i].y - tsize + 1 * u), Dark(pc, 0.6f), st.name, tsize);
    const std::string cap = Ellipsize(small, ssize, st.caption, node_w - 16 * u);
    Text(c, small, ImVec2(centre[i].x - 0.5f * TextW(small, ssize, cap), centre[i].y + 3 * u), Hex(kMuted), cap, ssize);
    const std::string det = Ellipsize(small, ssize, st.detail, node_w + gap - 12 * u);
    Text(c, small, ImVec2(centre[i].x - 0.5f * TextW(small, ssize, det), p1.y + 7 * u), Hex(kInk), det, ssize);
  }
}

// ---- (d) text ------------------------------------------------------------------------------
void DrawTextContent(const Canvas& c, const PanelRect& a, const TextPanelData& d) {
  const float s = c.s;
  ImFont* mono = c.fonts->mono;
  c.dl->AddRectFilled(ImVec2(a.x0, a.y0), ImVec2(a.x1, a.y1), Hex(0xF8FAFC), 4 * s);
  c.dl->AddRect(ImVec2(a.x0, a.y0), ImVec2(a.x1, a.y1), Hex(kGrid), 4 * s, 0, 1.0f * s);
  const float pad = 10 * s, lh = std::round(mono->FontSize * 1.38f);
  const int fit = std::max(0, static_cast<int>(std::floor((a.y1 - a.y0 - 2 * pad) / lh)));
  const int n = static_cast<int>(d.lines.size());
  const int shown = n <= fit ? n : std::max(0, fit - 1);
  for (int i = 0; i < shown; ++i) {
    std::string line;
    for (char ch : d.lines[i]) line += ch == '\t' ? std::string("    ") : std::string(1, ch);
    line = Ellipsize(mono, mono->FontSize, line, a.x1 - a.x0 - 2 * pad);
    Text(c, mono, ImVec2(a.x0 + pad, a.y0 + pad + lh * static_cast<float>(i)), Hex(0x111827), line);
  }
  if (shown < n) {
    const std::string t = "\xE2\x80\xA6 " + std::to_string(n - shown) + " more lines";
    Text(c, mono, ImVec2(a.x0 + pad, a.y0 + pad + lh * static_cast<float>(shown)), Hex(kFaint), t);
  }
}

// ---- (e) tree ------------------------------------------------------------------------------
void DrawTreeContent(const Canvas& c, const PanelRect& a, const TreePanelData& d) {
  const int n = static_cast<int>(d.nodes.size());
  ImFont* bold = c.fonts->bold;
  ImFont* small = c.fonts->small;
  // Layout at zoom 1 (units of s), then fit.
  const float s = c.s, pad = 9 * s, gap = 18 * s, level_gap = 34 * s;
  const float line_h = std::round(small->FontSize * 1.3f);
  std::vector<float> w(n), h(n), sub_w(n), x(n), y(n);
  std::vector<int> depth(n, 0);
  for (int i = 0; i < n; ++i) {
    float m = TextW(bold, bold->FontSize, d.nodes[i].title);
    for (const std::string& l : d.nodes[i].lines) m = std::max(m, TextW(small, small->FontSize, l));
    w[i] = std::clamp(m + 2 * pad, 80 * s, 240 * s);
    h[i] = 2 * pad + bold->FontSize + (d.nodes[i].lines.empty() ? 0 : 4 * s + line_h * d.nodes[i].lines.size());
  }
  // Depth-first order from the root (validated acyclic).
  std::vector<int> order;
  std::vector<int> stack{d.root};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    order.push_back(i);
    for (int ch : d.nodes[i].children) depth[ch] = depth[i] + 1, stack.push_back(ch);
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int i = *it;
    float sum = 0;
    for (int ch : d.nodes[i].children) sum += sub_w[ch];
    sum += gap * static_cast<float>(std::max<std::size_t>(1, d.nodes[i].children.size()) - 1);
    sub_w[i] = std::max(w[i], d.nodes[i].children.empty() ? 0.0f : sum);
  }
  int max_depth = 0;
  for (int i : order) max_depth = std::max(max_depth, depth[i]);
  std::vector<float> level_h(max_depth + 1, 0), level_y(max_depth + 1, 0);
  for (int i : order) level_h[depth[i]] = std::max(level_h[depth[i]], h[i]);
  for (int k = 1; k <= max_depth; ++k) level_y[k] = level_y[k - 1] + level_h[k - 1] + level_gap;
  const float total_h = level_y[max_depth] + level_h[max_depth];
  // Positions: each subtree gets its width; a node is centred over its span.
  std::vector<float> left(n, 0);
  for (int i : order) {
    x[i] = left[i] + 0.5f * sub_w[i];
    y[i] = level_y[depth[i]];
    float sum = 0;
    for (int ch : d.nodes[i].children) sum += sub_w[ch];
    sum += gap * static_cast<float>(std::max<std::size_t>(1, d.nodes[i].children.size()) - 1);
    float cx = left[i] + 0.5f * (sub_w[i] - sum);
    for (int ch : d.nodes[i].children) left[ch] = cx, cx += sub_w[ch] + gap;
  }
  const float aw = a.x1 - a.x0, ah = a.y1 - a.y0;
  const float z = std::min({1.0f, aw / sub_w[d.root], ah / total_h});
  const float ox = a.x0 + 0.5f * (aw - z * sub_w[d.root]), oy = a.y0 + std::max(0.0f, 0.5f * (ah - z * total_h) * 0.4f);
  auto X = [&](float v) { return ox + z * v; };
  auto Y = [&](float v) { return oy + z * v; };
  // Edges (elbow connectors).
  for (int i : order) {
    for (int ch : d.nodes[i].children) {
      const bool hi = d.nodes[i].highlighted && d.nodes[ch].highlighted;
      const ImU32 col = hi ? Hex(kAccent) : Hex(0xA3ACB9);
      const float x0 = X(x[i]), y0 = Y(y[i] + h[i]), x1 = X(x[ch]), y1 = Y(y[ch]);
      const float ym = Y(y[i] + level_h[depth[i]] + 0.5f * level_gap);
      const ImVec2 pts[4] = {ImVec2(x0, y0), ImVec2(x0, ym), ImVec2(x1, ym), ImVec2(x1, y1)};
      c.dl->AddPolyline(pts, 4, col, 0, (hi ? 2.25f : 1.25f) * s * z);
    }
  }
  for (int i : order) {
    const TreePanelNode& nd = d.nodes[i];
    const ImVec2 p0(X(x[i] - 0.5f * w[i]), Y(y[i])), p1(X(x[i] + 0.5f * w[i]), Y(y[i] + h[i]));
    const float r = 5 * s * z;
    c.dl->AddRectFilled(ImVec2(p0.x, p0.y + 2 * s * z), ImVec2(p1.x, p1.y + 2 * s * z), Hex(0x0F172A, 0.06f), r);
    c.dl->AddRectFilled(p0, p1, nd.highlighted ? Hex(0xEFF5FF) : Hex(kCard), r);
    c.dl->AddRect(p0, p1, nd.highlighted ? Hex(kAccent) : Hex(0xC6CDD6), r, 0, (nd.highlighted ? 2.0f : 1.0f) * s * z);
    const float inner = (w[i] - 2 * pad) * z;
    const float bs = bold->FontSize * z, ss = small->FontSize * z;
    const std::string t = Ellipsize(bold, bs, nd.title, inner);
    Text(c, bold, ImVec2(X(x[i]) - 0.5f * TextW(bold, bs, t), p0.y + pad * z), nd.highlighted ? Hex(0x1D4ED8) : Hex(kInk), t, bs);
    for (std::size_t k = 0; k < nd.lines.size(); ++k) {
      const std::string l = Ellipsize(small, ss, nd.lines[k], inner);
      Text(c, small, ImVec2(X(x[i]) - 0.5f * TextW(small, ss, l), p0.y + (pad + bold->FontSize + 4 * s + line_h * k) * z),
           Hex(kMuted), l, ss);
    }
  }
}

// ---- (f) spectrogram -----------------------------------------------------------------------
Rgba Viridis(double v) {
  static const float kStops[9][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                                     {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                                     {0.135f, 0.659f, 0.518f}, {0.478f, 0.821f, 0.318f}, {0.993f, 0.906f, 0.144f}};
  const double x = std::clamp(v, 0.0, 1.0) * 8;
  const int i = std::min(7, static_cast<int>(x));
  const float f = static_cast<float>(x - i);
  Rgba c{};
  for (int k = 0; k < 3; ++k) c[k] = kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k]);
  c[3] = 1;
  return c;
}
std::vector<double> Edges(const std::vector<double>& centres) {
  const std::size_t n = centres.size();
  std::vector<double> e(n + 1);
  if (n == 1) return {centres[0] - 0.5, centres[0] + 0.5};
  for (std::size_t i = 1; i < n; ++i) e[i] = 0.5 * (centres[i - 1] + centres[i]);
  e[0] = centres[0] - 0.5 * (centres[1] - centres[0]);
  e[n] = centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]);
  return e;
}

void DrawSpectrogramContent(const Canvas& c, const PanelRect& a, const SpectrogramPanelData& d) {
  const float s = c.s;
  ImDrawList* dl = c.dl;
  ImFont* small = c.fonts->small;
  ImFont* body = c.fonts->body;
  const PanelRect p{a.x0 + 58 * s, a.y0 + 6 * s, a.x1 - 92 * s, a.y1 - 40 * s};
  const std::vector<double> te = Edges(d.t), fe = Edges(d.frequency);
  const std::size_t nt = d.t.size(), nf = d.frequency.size();
  double lo = d.magnitude[0], hi = d.magnitude[0];
  for (double m : d.magnitude) lo = std::min(lo, m), hi = std::max(hi, m);
  const double span = hi > lo ? hi - lo : 1;
  auto TX = [&](double t) { return p.x0 + static_cast<float>((t - te.front()) / (te.back() - te.front())) * (p.x1 - p.x0); };
  auto FY = [&](double f) { return p.y1 - static_cast<float>((f - fe.front()) / (fe.back() - fe.front())) * (p.y1 - p.y0); };
  const ImDrawListFlags saved = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
  for (std::size_t i = 0; i < nt; ++i) {
    const float x0 = TX(te[i]), x1 = TX(te[i + 1]);
    for (std::size_t k = 0; k < nf; ++k) {
      const double v = (d.magnitude[i * nf + k] - lo) / span;
      dl->AddRectFilled(ImVec2(x0, FY(fe[k + 1])), ImVec2(x1, FY(fe[k])), Col(Viridis(v)));
    }
  }
  // Colour bar.
  const PanelRect cb{p.x1 + 18 * s, p.y0, p.x1 + 32 * s, p.y1};
  const int steps = 64;
  for (int k = 0; k < steps; ++k) {
    const float y0 = cb.y1 - (cb.y1 - cb.y0) * (k + 1) / steps, y1 = cb.y1 - (cb.y1 - cb.y0) * k / steps;
    dl->AddRectFilled(ImVec2(cb.x0, y0), ImVec2(cb.x1, y1), Col(Viridis((k + 0.5) / steps)));
  }
  dl->Flags = saved;
  dl->AddRect(ImVec2(Snap(p.x0), Snap(p.y0)), ImVec2(Snap(p.x1), Snap(p.y1)), Hex(0x8A93A0), 0, 0, 1.0f * s);
  dl->AddRect(ImVec2(Snap(cb.x0), Snap(cb.y0)), ImVec2(Snap(cb.x1), Snap(cb.y1)), Hex(0x8A93A0), 0, 0, 1.0f * s);
  const double m_step = NiceStep(span / std::clamp(std::floor((cb.y1 - cb.y0) / (40.0 * s)), 1.0, 6.0));
  for (double v = std::ceil(lo / m_step - 1e-9) * m_step; v <= hi + 1e-9 * m_step; v += m_step) {
    const float y = cb.y1 - static_cast<float>((v - lo) / span) * (cb.y1 - cb.y0);
    dl->AddLine(ImVec2(cb.x1, Snap(y)), ImVec2(cb.x1 + 4 * s, Snap(y)), Hex(0x8A93A0), 1.0f * s);
    Text(c, small, ImVec2(cb.x1 + 7 * s, y - 0.5f * small->FontSize), Hex(kMuted), FormatTick(v, m_step));
  }
  Text(c, small, ImVec2(cb.x0 - 4 * s, a.y1 - small->FontSize - 2 * s), Hex(kMuted),
       Ellipsize(small, small->FontSize, d.magnitude_label, a.x1 - cb.x0 + 4 * s));
  // Axes.
  const double t_step = NiceStep(70.0 * s * (te.back() - te.front()) / (p.x1 - p.x0));
  for (double t = std::ceil(te.front() / t_step - 1e-9) * t_step; t <= te.back() + 1e-9 * t_step; t += t_step) {
    const float x = Snap(TX(t));
    dl->AddLine(ImVec2(x, p.y1), ImVec2(x, p.y1 + 4 * s), Hex(0x8A93A0), 1.0f * s);
    const std::string label = FormatTick(t, t_step);
    Text(c, small, ImVec2(x - 0.5f * TextW(small, small->FontSize, label), p.y1 + 6 * s), Hex(kInk), label);
  }
  Text(c, body, ImVec2(0.5f * (p.x0 + p.x1) - 0.5f * TextW(body, body->FontSize, "t (s)"), p.y1 + 21 * s), Hex(kMuted), "t (s)");
  const double f_step = NiceStep(34.0 * s * (fe.back() - fe.front()) / (p.y1 - p.y0));
  for (double f = std::ceil(fe.front() / f_step - 1e-9) * f_step; f <= fe.back() + 1e-9 * f_step; f += f_step) {
    const float y = Snap(FY(f));
    dl->AddLine(ImVec2(p.x0 - 4 * s, y), ImVec2(p.x0, y), Hex(0x8A93A0), 1.0f * s);
    const std::string label = FormatTick(f, f_step);
    Text(c, small, ImVec2(p.x0 - 7 * s - TextW(small, small->FontSize, label), y - 0.5f * small->FontSize), Hex(kInk), label);
  }
  // Frequency axis title: drawn in the plot's top-left corner on a plate (no rotated text in ImGui).
  {
    const float tw = TextW(small, small->FontSize, d.frequency_label);
    const ImVec2 b0(p.x0 + 6 * s, p.y0 + 6 * s), b1(p.x0 + 14 * s + tw, p.y0 + 10 * s + small->FontSize);
    dl->AddRectFilled(b0, b1, Hex(0xFFFFFF, 0.85f), 3 * s);
    Text(c, small, ImVec2(b0.x + 4 * s, b0.y + 2 * s), Hex(kInk), d.frequency_label);
  }
  // Peaks.
  dl->PushClipRect(ImVec2(p.x0, p.y0), ImVec2(p.x1, p.y1), true);
  for (const SpectrogramPeak& pk : d.peaks) {
    const ImVec2 m(TX(pk.t), FY(pk.frequency));
    dl->AddCircle(m, 6.5f * s, Hex(0x111827, 0.9f), 0, 3.0f * s);
    dl->AddCircle(m, 6.5f * s, Hex(0xFFFFFF), 0, 1.75f * s);
    dl->AddCircleFilled(m, 1.75f * s, Hex(0xFFFFFF));
    if (!pk.label.empty()) {
      const float tw = TextW(small, small->FontSize, pk.label);
      const float lx = m.x + 10 * s + tw > p.x1 ? m.x - 10 * s - tw - 8 * s : m.x + 10 * s;
      const ImVec2 b0(lx, m.y - 0.5f * small->FontSize - 3 * s), b1(lx + tw + 8 * s, m.y + 0.5f * small->FontSize + 3 * s);
      dl->AddRectFilled(b0, b1, Hex(0x111827, 0.72f), 3 * s);
      Text(c, small, ImVec2(lx + 4 * s, b0.y + 3 * s), Hex(0xFFFFFF), pk.label);
    }
  }
  dl->PopClipRect();
}

// ---- (g) review screen ---------------------------------------------------------------------
void WindowGlyphs(const Canvas& c, float x_right, float cy) {
  const float s = c.s;
  const ImU32 col = Hex(0xCBD5E1);
  float x = x_right - 22 * s;
  c.dl->AddLine(ImVec2(x - 6 * s, cy - 6 * s), ImVec2(x + 6 * s, cy + 6 * s), col, 1.5f * s);  // close
  c.dl->AddLine(ImVec2(x - 6 * s, cy + 6 * s), ImVec2(x + 6 * s, cy - 6 * s), col, 1.5f * s);
  x -= 40 * s;
  c.dl->AddRect(ImVec2(x - 6 * s, cy - 6 * s), ImVec2(x + 6 * s, cy + 6 * s), col, 1.5f * s, 0, 1.5f * s);  // maximise
  x -= 40 * s;
  c.dl->AddLine(ImVec2(x - 6 * s, Snap(cy + 2 * s)), ImVec2(x + 6 * s, Snap(cy + 2 * s)), col, 1.5f * s);  // minimise
}

}  // namespace

std::vector<PanelRect> CalcProfilePlotRects(const PanelRect& area, int num_series, float s) {
  std::vector<PanelRect> out;
  if (num_series <= 0) return out;
  const float x0 = area.x0 + 58 * s, x1 = std::max(x0 + 1, area.x1 - 10 * s);
  const float top = area.y0 + 64 * s, bottom = std::max(top + 1, area.y1 - 40 * s), gap = 10 * s;
  const float h = std::max(1.0f, (bottom - top - gap * static_cast<float>(num_series - 1)) / static_cast<float>(num_series));
  for (int i = 0; i < num_series; ++i) {
    const float y0 = std::round(top + static_cast<float>(i) * (h + gap));
    out.push_back({std::round(x0), y0, std::round(x1), std::round(y0 + h)});
  }
  return out;
}

PanelRect CalcStandaloneContentArea(float w, float h, float s) {
  const PanelRect card = StandaloneCard(w, h, s);
  return {card.x0 + 14 * s, card.y0 + kTitleH * s + 10 * s, card.x1 - 14 * s, card.y1 - 12 * s};
}

int CalcTableHeight(const TablePanelData& d) {
  // The table as drawn, plus what the card takes round it (margins, title, padding): the content
  // area of a zero-height card is that much negative.
  const float content = kTableHeaderH + kTableRowH * static_cast<float>(d.rows.size()) +
                        (d.caption.empty() ? 0.0f : kTableCaptionH);
  const PanelRect none = CalcStandaloneContentArea(0, 0, 1);
  return static_cast<int>(std::ceil(content - (none.y1 - none.y0)));
}

void DrawProfilesPanel(const Canvas& c, float w, float h, const ProfilePanelData& d) {
  DrawProfilesContent(c, DrawCard(c, StandaloneCard(w, h, c.s), d.title, kTitleH * c.s), d);
}
void DrawTablePanel(const Canvas& c, float w, float h, const TablePanelData& d) {
  DrawTableContent(c, DrawCard(c, StandaloneCard(w, h, c.s), d.title, kTitleH * c.s), d);
}
void DrawStateDiagramPanel(const Canvas& c, float w, float h, const StateDiagramData& d) {
  DrawStateDiagramContent(c, DrawCard(c, StandaloneCard(w, h, c.s), d.title, kTitleH * c.s), d);
}
void DrawTextPanel(const Canvas& c, float w, float h, const TextPanelData& d) {
  DrawTextContent(c, DrawCard(c, StandaloneCard(w, h, c.s), d.title, kTitleH * c.s), d);
}
void DrawTreePanel(const Canvas& c, float w, float h, const TreePanelData& d) {
  DrawTreeContent(c, DrawCard(c, StandaloneCard(w, h, c.s), d.title, kTitleH * c.s), d);
}
void DrawSpectrogramPanel(const Canvas& c, float w, float h, const SpectrogramPanelData& d) {
  DrawSpectrogramContent(c, DrawCard(c, StandaloneCard(w, h, c.s), d.title, kTitleH * c.s), d);
}

void DrawReviewScreen(const Canvas& c, float w, float h, const ReviewScreenData& d) {
  const float s = c.s;
  ImDrawList* dl = c.dl;
  ImFont* bold = c.fonts->bold;
  ImFont* body = c.fonts->body;
  ImFont* small = c.fonts->small;
  // Title bar.
  const float title_h = 38 * s, menu_h = 30 * s, status_h = 26 * s;
  dl->AddRectFilledMultiColor(ImVec2(0, 0), ImVec2(w, title_h), Hex(0x1E293B), Hex(0x1E293B), Hex(0x172033), Hex(0x172033));
  dl->AddRectFilled(ImVec2(12 * s, 9 * s), ImVec2(32 * s, 29 * s), Hex(kAccent), 5 * s);
  Text(c, bold, ImVec2(22 * s - 0.5f * TextW(bold, bold->FontSize, "P"), 19 * s - 0.5f * bold->FontSize), Hex(0xFFFFFF), "P");
  {
    const std::string t = d.document.empty() ? d.app_title : d.app_title + " \xE2\x80\x94 " + d.document;
    const std::string fit = Ellipsize(bold, bold->FontSize, t, w - 300 * s);
    Text(c, bold, ImVec2(0.5f * w - 0.5f * TextW(bold, bold->FontSize, fit), 0.5f * (title_h - bold->FontSize)), Hex(0xF1F5F9), fit);
  }
  WindowGlyphs(c, w, 0.5f * title_h);
  // Menu bar.
  dl->AddRectFilled(ImVec2(0, title_h), ImVec2(w, title_h + menu_h), Hex(0xFBFCFD));
  dl->AddLine(ImVec2(0, Snap(title_h + menu_h - 1)), ImVec2(w, Snap(title_h + menu_h - 1)), Hex(kBorder), 1.0f * s);
  float mx = 14 * s;
  for (const std::string& m : d.menu) {
    const float tw = TextW(body, body->FontSize, m);
    if (mx + tw > w - 14 * s) break;
    Text(c, body, ImVec2(mx, title_h + 0.5f * (menu_h - body->FontSize)), Hex(0x334155), m);
    mx += tw + 22 * s;
  }
  // Status bar.
  dl->AddRectFilled(ImVec2(0, h - status_h), ImVec2(w, h), Hex(0xEEF1F5));
  dl->AddLine(ImVec2(0, Snap(h - status_h)), ImVec2(w, Snap(h - status_h)), Hex(kBorder), 1.0f * s);
  dl->AddCircleFilled(ImVec2(16 * s, h - 0.5f * status_h), 4 * s, Hex(0x16A34A));
  Text(c, small, ImVec2(26 * s, h - 0.5f * (status_h + small->FontSize)), Hex(0x475569),
       Ellipsize(small, small->FontSize, d.status, w - 40 * s));
  // Panes.
  const float m = 8 * s, g = 8 * s, pane_title = 32 * s;
  const float cx0 = m, cy0 = title_h + menu_h + m, cx1 = w - m, cy1 = h - status_h - m;
  const float left_w = std::round(0.38f * (cx1 - cx0 - g));
  const float top_h = std::round(0.57f * (cy1 - cy0 - g));
  const PanelRect view_r{cx0, cy0, cx0 + left_w, cy0 + top_h};
  const PanelRect print_r{cx0, cy0 + top_h + g, cx0 + left_w, cy1};
  const PanelRect prof_r{cx0 + left_w + g, cy0, cx1, cy0 + top_h};
  const bool has_diagram = !d.diagram.states.empty();
  const float rx0 = cx0 + left_w + g;
  const float table_w = has_diagram ? std::round(0.5f * (cx1 - rx0 - g)) : cx1 - rx0;
  const PanelRect table_r{rx0, cy0 + top_h + g, rx0 + table_w, cy1};
  const PanelRect diag_r{rx0 + table_w + g, cy0 + top_h + g, cx1, cy1};
  // 3-D view, letterboxed on a neutral backdrop.
  {
    PanelRect a = DrawCard(c, view_r, d.view_title, pane_title);
    a = {view_r.x0 + 1 * s, view_r.y0 + pane_title + 1 * s, view_r.x1 - 1 * s, view_r.y1 - 1 * s};
    dl->AddRectFilled(ImVec2(a.x0, a.y0), ImVec2(a.x1, a.y1), Hex(0xE4E8EE), 5 * s, ImDrawFlags_RoundCornersBottom);
    const float aw = a.x1 - a.x0, ah = a.y1 - a.y0;
    const float k = std::min(aw / static_cast<float>(d.view.width), ah / static_cast<float>(d.view.height));
    const float iw = k * d.view.width, ih = k * d.view.height;
    const ImVec2 p0(std::round(a.x0 + 0.5f * (aw - iw)), std::round(a.y0 + 0.5f * (ah - ih)));
    if (c.view_texture != nullptr) dl->AddImage(c.view_texture, p0, ImVec2(p0.x + std::round(iw), p0.y + std::round(ih)));
  }
  DrawTextContent(c, DrawCard(c, print_r, d.printout.title, pane_title), d.printout);
  DrawProfilesContent(c, DrawCard(c, prof_r, d.profiles.title, pane_title), d.profiles);
  DrawTableContent(c, DrawCard(c, table_r, d.table.title, pane_title), d.table);
  if (has_diagram) DrawStateDiagramContent(c, DrawCard(c, diag_r, d.diagram.title, pane_title), d.diagram);
}


// ---- (h) view annotations ------------------------------------------------------------------
namespace {

struct Box {
  float x0, y0, x1, y1;
  bool Overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// The legend marker for one entry, centred vertically on cy in the column starting at x.
void DrawLegendMarker(const Canvas& c, const LegendEntry& e, float x, float cy, float col_w) {
  const float s = c.s;
  ImDrawList* dl = c.dl;
  const float cx = x + 0.5f * col_w;
  switch (e.marker) {
    case LegendMarker::kDot:
      dl->AddCircleFilled(ImVec2(cx, cy), 4.5f * s, Col(e.color), 20);
      dl->AddCircle(ImVec2(cx, cy), 4.5f * s, Dark(e.color, 0.6f), 20, 1.0f * s);
      break;
    case LegendMarker::kLargeDot:
      dl->AddCircleFilled(ImVec2(cx, cy), 6.5f * s, Col(e.color), 24);
      dl->AddCircle(ImVec2(cx, cy), 6.5f * s, Dark(e.color, 0.6f), 24, 1.0f * s);
      break;
    case LegendMarker::kLine:
      dl->AddLine(ImVec2(x + 1 * s, cy), ImVec2(x + col_w - 1 * s, cy), Col(e.color), 3.0f * s);
      break;
    case LegendMarker::kSwatch:
      dl->AddRectFilled(ImVec2(cx - 6 * s, cy - 6 * s), ImVec2(cx + 6 * s, cy + 6 * s), Col(e.color), 2.5f * s);
      dl->AddRect(ImVec2(cx - 6 * s, cy - 6 * s), ImVec2(cx + 6 * s, cy + 6 * s), Dark(e.color, 0.7f), 2.5f * s, 0, 1.0f * s);
      break;
    case LegendMarker::kGradient: {
      const ImVec2 a(x, cy - 5 * s), b(x + col_w, cy + 5 * s);
      dl->AddRectFilledMultiColor(a, b, Col(e.color), Col(e.color_end), Col(e.color_end), Col(e.color));
      dl->AddRect(a, b, Dark(e.color_end, 0.7f), 0, 0, 1.0f * s);
      break;
    }
  }
}

void DrawLegend(const Canvas& c, float w, float h, const ViewLegend& legend, const std::vector<Box>& tags,
                const std::vector<std::pair<float, float>>& keep_clear) {
  if (legend.title.empty() && legend.entries.empty()) return;
  const float s = c.s;
  ImDrawList* dl = c.dl;
  // Small views (tiles of 320 × 240) get the small font throughout.
  const bool compact = h / s < 300.0f;
  ImFont* f = compact ? c.fonts->small : c.fonts->body;
  ImFont* fb = c.fonts->bold;
  const float size = f->FontSize, bold_size = compact ? kSmallSize * s : fb->FontSize;
  const float pad = (compact ? 6.0f : 8.0f) * s, margin = (compact ? 6.0f : 10.0f) * s;
  const float line_h = size + (compact ? 4.0f : 6.0f) * s;
  const bool has_gradient = std::any_of(legend.entries.begin(), legend.entries.end(),
                                        [](const LegendEntry& e) { return e.marker == LegendMarker::kGradient; });
  const float col_w = (has_gradient ? 30.0f : 16.0f) * s, gap = 7.0f * s;
  const float max_text = std::max(10.0f * s, w - 2 * margin - 2 * pad - col_w - gap);
  float text_w = legend.title.empty() ? 0.0f : std::min(TextW(fb, bold_size, legend.title), max_text + col_w + gap);
  for (const LegendEntry& e : legend.entries) text_w = std::max(text_w, col_w + gap + std::min(TextW(f, size, e.text), max_text));
  const float title_h = legend.title.empty() ? 0.0f : bold_size + (legend.entries.empty() ? 0.0f : 5.0f * s);
  const float card_w = std::ceil(text_w + 2 * pad + 1.0f);
  const float card_h = std::round(title_h + line_h * static_cast<float>(legend.entries.size()) + 2 * pad -
                                  (legend.entries.empty() ? 0.0f : line_h - size));
  auto card_at = [&](LegendCorner corner) {
    const bool right = corner == LegendCorner::kTopRight || corner == LegendCorner::kBottomRight;
    const bool bottom = corner == LegendCorner::kBottomLeft || corner == LegendCorner::kBottomRight;
    const float x = std::round(right ? w - margin - card_w : margin), y = std::round(bottom ? h - margin - card_h : margin);
    return Box{x, y, x + card_w, y + card_h};
  };
  LegendCorner corner = legend.corner;
  if (corner == LegendCorner::kAuto) {
    long best = -1;
    for (LegendCorner k : {LegendCorner::kTopLeft, LegendCorner::kTopRight, LegendCorner::kBottomLeft, LegendCorner::kBottomRight}) {
      const Box b = card_at(k);
      long covered = 0;
      for (const auto& [x, y] : keep_clear) covered += x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1;
      for (const Box& t : tags) covered += t.Overlaps(b) ? 1000 : 0;  // never over a tag while a corner is free of them
      if (best < 0 || covered < best) best = covered, corner = k;
    }
  }
  const Box card = card_at(corner);
  const float x0 = card.x0, y0 = card.y0;
  const float round = 5 * s;
  dl->AddRect(ImVec2(x0 + 0.5f * s, y0 + 1.5f * s), ImVec2(x0 + card_w + 0.5f * s, y0 + card_h + 1.5f * s), Hex(0x0F172A, 0.10f),
              round, 0, 2.0f * s);
  dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x0 + card_w, y0 + card_h), Hex(kCard, 0.88f), round);
  dl->AddRect(ImVec2(x0, y0), ImVec2(x0 + card_w, y0 + card_h), Hex(kBorder), round, 0, 1.0f * s);
  float y = y0 + pad;
  if (!legend.title.empty()) {
    Text(c, fb, ImVec2(x0 + pad, y), Hex(kInk), Ellipsize(fb, bold_size, legend.title, card_w - 2 * pad + 0.5f), bold_size);
    y += title_h;
  }
  for (const LegendEntry& e : legend.entries) {
    DrawLegendMarker(c, e, x0 + pad, y + 0.5f * size + 0.5f * s, col_w);
    Text(c, f, ImVec2(x0 + pad + col_w + gap, y), Hex(kInk), Ellipsize(f, size, e.text, max_text), size);
    y += line_h;
  }
}

std::vector<Box> DrawLabels(const Canvas& c, float w, float h, const std::vector<PlacedLabel>& labels) {
  const float s = c.s;
  ImDrawList* dl = c.dl;
  ImFont* f = c.fonts->small;
  const float size = f->FontSize, px = 5 * s, py = 2 * s, off = 9 * s;
  std::vector<Box> placed;
  for (const PlacedLabel& l : labels) {
    const std::string text = Ellipsize(f, size, l.text, std::max(10.0f * s, 0.5f * w));
    const float bw = std::ceil(TextW(f, size, text) + 2 * px), bh = std::round(size + 2 * py);
    const bool left = l.x + off + bw > w - 2 * s;  // no room on the right: put the tag on the left
    Box b{std::round(left ? l.x - off - bw : l.x + off), std::round(l.y - off - bh), 0, 0};
    b.x0 = std::clamp(b.x0, 2 * s, std::max(2 * s, w - bw - 2 * s));
    b.y0 = std::clamp(b.y0, 2 * s, std::max(2 * s, h - bh - 2 * s));
    b.x1 = b.x0 + bw, b.y1 = b.y0 + bh;
    for (int tries = 0; tries < 12; ++tries) {
      if (std::none_of(placed.begin(), placed.end(), [&](const Box& o) { return o.Overlaps(b); })) break;
      b.y0 += bh + 2 * s, b.y1 += bh + 2 * s;
    }
    placed.push_back(b);
    const ImVec2 corner(left ? b.x1 : b.x0, b.y1);
    dl->AddLine(ImVec2(l.x, l.y), corner, Col(l.color, 0.85f), 1.2f * s);
    dl->AddCircleFilled(ImVec2(l.x, l.y), 2.2f * s, Col(l.color), 12);
    dl->AddRectFilled(ImVec2(b.x0, b.y0), ImVec2(b.x1, b.y1), Hex(kCard, 0.9f), 3 * s);
    dl->AddRect(ImVec2(b.x0, b.y0), ImVec2(b.x1, b.y1), Col(l.color, 0.9f), 3 * s, 0, 1.0f * s);
    Text(c, f, ImVec2(b.x0 + px, b.y0 + py), Col(l.color), text, size);
  }
  return placed;
}

}  // namespace

void DrawViewAnnotations(const Canvas& c, float w, float h, const ViewLegend& legend, const std::vector<PlacedLabel>& labels,
                         const std::vector<std::pair<float, float>>& keep_clear) {
  if (c.view_texture != nullptr) c.dl->AddImage(c.view_texture, ImVec2(0, 0), ImVec2(w, h));
  const std::vector<Box> tags = DrawLabels(c, w, h, labels);
  DrawLegend(c, w, h, legend, tags, keep_clear);
}

}  // namespace pbd::render::panel_internal

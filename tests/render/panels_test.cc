// Review panels (render/panels.h): goldens of every panel on hand-built flat data, pixel probes on
// known layout (a breakpoint line lands on its frame's column, bands and heat-map cells have their
// colours), determinism, the scale option, the checked front door and the unavailable-EGL error.
#include "render/panels.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/render/golden.h"
#include "tests/test_support.h"

namespace pbd::render {
namespace {

using ::testing::HasSubstr;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

PanelRenderer& Panels() {
  static std::unique_ptr<PanelRenderer> r = PanelRenderer::Make();
  return *r;
}

// A 2-task-like profile: 61 frames at 5 Hz, bell-shaped reaches, rests at the breakpoints.
ProfilePanelData MakeTwoTaskProfiles() {
  const int n = 61;
  const int bps[4] = {14, 30, 42, 50};
  ProfilePanelData d;
  d.title = "Motion profiles (synthetic 2-task)";
  std::vector<double> area(n), speed(n), vsr(n);
  for (int i = 0; i < n; ++i) {
    d.t.push_back(0.2 * i);
    double sp = 0;
    int prev = 0;
    for (int b : bps) {  // one bell between consecutive breakpoints (and before the first)
      if (i >= prev && i <= b) sp = std::pow(std::sin(M_PI * (i - prev) / double(b - prev)), 2);
      prev = b;
    }
    if (i > 50) sp = std::pow(std::sin(M_PI * (i - 50) / 10.0), 2);
    speed[i] = sp;
    area[i] = 0.35 + 0.6 * std::pow(std::sin(M_PI * i / 60.0 * 3.0), 2);
    vsr[i] = sp * area[i];
  }
  area[20] = std::nan("");  // a dropped value leaves a gap
  double vmax = 0;
  for (double v : vsr) vmax = std::max(vmax, v);
  for (double& v : vsr) v /= vmax;
  d.series = {{"normalised area", area, PanelSeriesColor(0)},
              {"normalised speed", speed, PanelSeriesColor(1)},
              {"normalised volume sweep rate", vsr, PanelSeriesColor(2)}};
  d.bands = {{0, 13, PanelPhase::kPregrasp},     {14, 14, PanelPhase::kGrasp},        {15, 29, PanelPhase::kManipulation},
             {30, 30, PanelPhase::kUngrasp},     {31, 41, PanelPhase::kPregrasp},     {42, 42, PanelPhase::kGrasp},
             {43, 49, PanelPhase::kManipulation}, {50, 50, PanelPhase::kUngrasp},      {51, 60, PanelPhase::kDepart}};
  d.breakpoints = {{14, "g\xE2\x82\x81 \xC2\xB7 14", PanelPhase::kGrasp, false},
                   {30, "u\xE2\x82\x81 \xC2\xB7 30", PanelPhase::kUngrasp, false},
                   {42, "g\xE2\x82\x82 \xC2\xB7 42", PanelPhase::kGrasp, true},
                   {50, "u\xE2\x82\x82 \xC2\xB7 50", PanelPhase::kUngrasp, false}};
  return d;
}

TablePanelData MakeTable1() {  // Kang Table 1 (task sequence 1)
  TablePanelData d;
  d.title = "Frame classification (Kang Table 1)";
  d.columns = {{"i", {0, 0, 0, 0}},
               {"P_i", PanelPhaseColor(PanelPhase::kPregrasp)},
               {"g_i", PanelPhaseColor(PanelPhase::kGrasp)},
               {"M_i", PanelPhaseColor(PanelPhase::kManipulation)},
               {"u_i", PanelPhaseColor(PanelPhase::kUngrasp)},
               {"D", PanelPhaseColor(PanelPhase::kDepart)}};
  const std::string e = "\xE2\x80\xA6";
  d.rows = {{"1", "{0, " + e + ", 8}", "{9}", "{10, " + e + ", 13}", "{14}", ""},
            {"2", "{15, " + e + ", 18}", "{19}", "{20, " + e + ", 25}", "{26}", ""},
            {"3", "{27, " + e + ", 30}", "{31}", "{32, " + e + ", 37}", "{38}", ""},
            {"", "", "", "", "", "{39, " + e + ", 44}"}};
  d.caption = "N = 3 \xC2\xB7 45 frames";
  return d;
}

StateDiagramData MakeDiagram(int n_tasks) {
  StateDiagramData d;
  d.title = "Task structure (" + std::to_string(n_tasks) + "-task)";
  int frame = 0;
  for (int i = 1; i <= n_tasks; ++i) {
    d.states.push_back({"P_" + std::to_string(i), "pregrasp", "frames " + std::to_string(frame) + "\xE2\x80\x93" + std::to_string(frame + 8), PanelPhase::kPregrasp});
    d.states.push_back({"M_" + std::to_string(i), "manipulation", "frames " + std::to_string(frame + 10) + "\xE2\x80\x93" + std::to_string(frame + 13), PanelPhase::kManipulation});
    frame += 15;
  }
  d.states.push_back({"D", "depart", "frames " + std::to_string(frame) + "\xE2\x80\x93" + std::to_string(frame + 5), PanelPhase::kDepart});
  for (int i = 0; i + 1 < static_cast<int>(d.states.size()); ++i) {
    const bool grasp = i % 2 == 0;
    d.transitions.push_back({i, i + 1, std::string(grasp ? "g_" : "u_") + std::to_string(i / 2 + 1),
                             "frame " + std::to_string(15 * (i / 2) + (grasp ? 9 : 14)), grasp ? PanelPhase::kGrasp : PanelPhase::kUngrasp});
  }
  return d;
}

TreePanelData MakeHierarchy() {  // after Kang Fig. 40
  TreePanelData d;
  d.title = "Grasp abstraction hierarchy";
  d.nodes = {{"Grasp", {"contact web"}, {1, 2}, true},
             {"Volar", {"palm contact"}, {3, 4}, true},
             {"Non-volar", {"fingertips only"}, {5, 6}, false},
             {"Power", {"cylindrical / spherical"}, {}, true},
             {"Intermediate", {"lateral pinch"}, {}, false},
             {"Precision", {"VF1: thumb", "VF2: index, middle"}, {}, false},
             {"Fingertip", {"n = 3 contacts"}, {}, false}};
  return d;
}

SpectrogramPanelData MakeSpectrogram() {
  SpectrogramPanelData d;
  d.title = "Spectrogram";
  for (int i = 0; i < 40; ++i) d.t.push_back(0.25 * i + 0.125);
  for (int k = 0; k < 32; ++k) d.frequency.push_back(0.125 * k);
  for (int i = 0; i < 40; ++i) {
    for (int k = 0; k < 32; ++k) {
      const double f0 = 1.5 + 0.5 * std::sin(i / 8.0);
      d.magnitude.push_back(std::exp(-std::pow((d.frequency[k] - f0) / 0.35, 2)) * (0.4 + 0.6 * (i >= 10 && i < 30)) + 0.02 * k / 31.0);
    }
  }
  d.peaks = {{3.125, 1.5 + 0.5 * std::sin(12 / 8.0), "1.9 Hz"}, {6.125, 1.5 + 0.5 * std::sin(24 / 8.0), "1.6 Hz"}};
  return d;
}

TextPanelData MakePrintout() {
  return {"Recognition printout",
          {"Grasp: example1_prismatic_three_finger", "Effective cohesive index (best):  0.912", "  VF1 = {1}        ci = 1.000",
           "  VF2 = {2, 3, 4}  ci = 0.871", "Contact code: 0 1 1 1 0 (N0 = 0, N1 = 4)", "Type: non-volar precision grasp",
           "Label: three-finger prismatic precision", "A line long enough that it must end in an ellipsis rather than run off the edge of the panel"}};
}

int MaxChannelDiff(const std::uint8_t* p, int r, int g, int b) {
  return std::max({std::abs(p[0] - r), std::abs(p[1] - g), std::abs(p[2] - b)});
}

TEST(PanelsGoldenTest, Profiles) {
  const ProfilePanelData d = MakeTwoTaskProfiles();
  testing::ExpectMatchesGolden(Panels().RenderProfiles(d, {800, 450, 1}), "panel_profiles");
}

TEST(PanelsGoldenTest, Table) { testing::ExpectMatchesGolden(Panels().RenderTable(MakeTable1(), {640, 260, 1}), "panel_table"); }

// CalcTablePanelHeight is the height that shows every row: there a change to the last row's text
// shows in the image; one row's height less, the last row is summarised ("… 1 more rows") and the
// change does not show.
TEST(PanelsTest, TheTableHeightShowsEveryRow) {
  const TablePanelData d = MakeTable1();
  TablePanelData changed = d;
  changed.rows.back().front() = "4";  // a digit as wide as the column's others: the widths stay
  const int h = CalcTablePanelHeight(d);
  EXPECT_EQ(h, CalcTablePanelHeight(changed));
  EXPECT_NE(Panels().RenderTable(d, {640, h, 1}).rgb, Panels().RenderTable(changed, {640, h, 1}).rgb);
  EXPECT_EQ(Panels().RenderTable(d, {640, h - 27, 1}).rgb, Panels().RenderTable(changed, {640, h - 27, 1}).rgb);
  TablePanelData uncaptioned = d;
  uncaptioned.caption.clear();
  EXPECT_EQ(CalcTablePanelHeight(uncaptioned), h - 22);
}

// High-DPI output: the same layout at twice the pixels, fonts rasterised at 28 px rather than upsampled.
TEST(PanelsGoldenTest, TableAtScale2) {
  const Image img = Panels().RenderTable(MakeTable1(), {640, 260, 2});
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 520);
  testing::ExpectMatchesGolden(img, "panel_table_scale2");
}

TEST(PanelsGoldenTest, StateDiagram) {
  testing::ExpectMatchesGolden(Panels().RenderStateDiagram(MakeDiagram(2), {900, 240, 1}), "panel_state_diagram");
}

// Too many rows for the panel: the rows that would be cut are left out and "… k more states"
// says so. The left-out states are not drawn (renaming one changes nothing); the shown are.
TEST(PanelsGoldenTest, StateDiagramTooTallSaysHowManyStatesAreLeftOut) {
  const StateDiagramData d = MakeDiagram(4);  // 9 states: 3 per row at 400 px, 3 rows, 2 of them shown
  StateDiagramData last = d, first = d;
  last.states.back().name = "X";
  first.states.front().name = "X";
  const Image img = Panels().RenderStateDiagram(d, {400, 300, 1});
  EXPECT_EQ(img.rgb, Panels().RenderStateDiagram(last, {400, 300, 1}).rgb);
  EXPECT_NE(img.rgb, Panels().RenderStateDiagram(first, {400, 300, 1}).rgb);
  // Tall enough for all three rows: the last state is drawn.
  EXPECT_NE(Panels().RenderStateDiagram(d, {400, 700, 1}).rgb, Panels().RenderStateDiagram(last, {400, 700, 1}).rgb);
  testing::ExpectMatchesGolden(img, "panel_state_diagram_clipped");
}

TEST(PanelsGoldenTest, StateDiagramWrapsIntoRows) {
  testing::ExpectMatchesGolden(Panels().RenderStateDiagram(MakeDiagram(3), {560, 420, 1}), "panel_state_diagram_wrapped");
}

TEST(PanelsGoldenTest, Text) { testing::ExpectMatchesGolden(Panels().RenderText(MakePrintout(), {560, 240, 1}), "panel_text"); }

TEST(PanelsGoldenTest, Tree) { testing::ExpectMatchesGolden(Panels().RenderTree(MakeHierarchy(), {760, 340, 1}), "panel_tree"); }

TEST(PanelsGoldenTest, Spectrogram) {
  testing::ExpectMatchesGolden(Panels().RenderSpectrogram(MakeSpectrogram(), {720, 400, 1}), "panel_spectrogram");
}

TEST(PanelsGoldenTest, ReviewScreen) {
  ReviewScreenData d;
  d.document = "synthetic.json";
  d.view = Image::Make(320, 240);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      std::uint8_t* p = d.view.at(x, y);
      p[0] = static_cast<std::uint8_t>(200 - y / 3), p[1] = static_cast<std::uint8_t>(205 - y / 3), p[2] = 215;
      if ((x - 160) * (x - 160) + (y - 130) * (y - 130) < 50 * 50) p[0] = 200, p[1] = 90, p[2] = 60;
    }
  }
  d.profiles = MakeTwoTaskProfiles();
  d.table = MakeTable1();
  d.diagram = MakeDiagram(1);
  d.printout = MakePrintout();
  d.status = "Segmented: 2 subtasks \xC2\xB7 4 breakpoints \xC2\xB7 1 low-confidence";
  testing::ExpectMatchesGolden(Panels().RenderReviewScreen(d, {1024, 640, 1}), "panel_review_screen");
}

// The review screen's task-structure panel (1280 × 800, the report's): a 2-task's five states fit in
// two rows of three once the gaps narrow to what their labels need; with 84-unit gaps two went on a
// row and the depart state was left out (Chapter 8's review screen). Renaming it changes the image.
TEST(PanelsTest, TheReviewScreenDiagramShowsEveryStateOfA2Task) {
  ReviewScreenData d;
  d.document = "synthetic.json";
  d.view = Image::Make(320, 240);
  d.profiles = MakeTwoTaskProfiles();
  d.table = MakeTable1();
  d.diagram = MakeDiagram(2);
  d.printout = MakePrintout();
  ReviewScreenData renamed = d;
  renamed.diagram.states.back().name = "X";
  EXPECT_NE(Panels().RenderReviewScreen(d, {1280, 800, 1}).rgb, Panels().RenderReviewScreen(renamed, {1280, 800, 1}).rgb);
}

// The breakpoint at frame 30 (ungrasp, solid) is a vertical line at layout.FrameToX(30): in the gap
// between the first two plots (card white elsewhere) its pixel column carries the line colour.
TEST(PanelsProbeTest, BreakpointLineLandsOnItsFrameColumn) {
  const ProfilePanelData d = MakeTwoTaskProfiles();
  for (double scale : {1.0, 2.0}) {
    const PanelOptions o{960, 540, scale};
    const Image img = Panels().RenderProfiles(d, o);
    ASSERT_EQ(img.width, static_cast<int>(std::lround(960 * scale)));
    ASSERT_EQ(img.height, static_cast<int>(std::lround(540 * scale)));
    const ProfilePanelLayout layout = CalcProfilePanelLayout(d, o);
    ASSERT_EQ(layout.plots.size(), 3u);
    const int gap_y = static_cast<int>(std::floor(0.5f * (layout.plots[0].y1 + layout.plots[1].y0)));
    const int x = static_cast<int>(std::floor(layout.FrameToX(30)));
    // Ungrasp colour #EF4444 darkened by 0.85 → (203, 58, 58): the line is 2·scale pixels wide,
    // centred on FrameToX, so the pixel column containing FrameToX is fully covered.
    const std::uint8_t* on = img.at(x, gap_y);
    EXPECT_LE(MaxChannelDiff(on, 203, 58, 58), 6) << "scale " << scale << ": got " << int(on[0]) << "," << int(on[1]) << "," << int(on[2]);
    EXPECT_LE(MaxChannelDiff(img.at(x + static_cast<int>(6 * scale), gap_y), 255, 255, 255), 3) << "scale " << scale;
    EXPECT_LE(MaxChannelDiff(img.at(x - static_cast<int>(6 * scale), gap_y), 255, 255, 255), 3) << "scale " << scale;
    // Inside the first plot, just under its top edge, left of the series label: the pregrasp band
    // (frames 0..13) tint, and the manipulation band (15..29) tint further right.
    const int y_top = static_cast<int>(layout.plots[0].y0 + 30 * scale);
    const std::uint8_t* pre = img.at(static_cast<int>(layout.FrameToX(3.3)), y_top);
    EXPECT_GT(pre[2], pre[0] + 15) << "pregrasp band is bluish";
    const std::uint8_t* man = img.at(static_cast<int>(layout.FrameToX(21.6)), y_top);
    EXPECT_GT(man[1], man[0] + 15) << "manipulation band is greenish";
  }
}

// A series sample lands at (FrameToX(i), ValueToY(plot, v)): speed at frame 4 is sin²(4π/14).
TEST(PanelsProbeTest, SeriesValueLandsOnItsPixel) {
  const ProfilePanelData d = MakeTwoTaskProfiles();
  const PanelOptions o{960, 540, 1};
  const Image img = Panels().RenderProfiles(d, o);
  const ProfilePanelLayout layout = CalcProfilePanelLayout(d, o);
  const double v = std::pow(std::sin(M_PI * 4 / 14.0), 2);
  const int x = static_cast<int>(std::floor(layout.FrameToX(4)));
  const int y = static_cast<int>(std::floor(layout.ValueToY(1, v, 1.0)));
  // Speed line colour #1D4ED8 = (29, 78, 216), drawn 1.75 px wide: its centre pixel is nearly solid;
  // 6 pixels above the line is the pale band behind it.
  int best = 255;
  for (int dy = -1; dy <= 1; ++dy) best = std::min(best, MaxChannelDiff(img.at(x, y + dy), 29, 78, 216));
  EXPECT_LE(best, 40);
  EXPECT_GT(MaxChannelDiff(img.at(x, y - 6), 29, 78, 216), 120);
}

TEST(PanelsProbeTest, SpectrogramCellsFollowTheColourScale) {
  SpectrogramPanelData d;
  d.title = "two cells";
  d.t = {0.5, 1.5};
  d.frequency = {1.0};
  d.magnitude = {0.0, 2.0};  // left cell the minimum (viridis dark violet), right the maximum (yellow)
  const Image img = Panels().RenderSpectrogram(d, {400, 300, 1});
  // The plot spans x in [content.x0 + 58, content.x1 - 92]; content is [22, 378] at scale 1.
  const int left_x = 22 + 58 + 40, right_x = 378 - 92 - 40, y = 150;
  EXPECT_LE(MaxChannelDiff(img.at(left_x, y), 68, 1, 84), 4);     // viridis(0) = (0.267, 0.005, 0.329)
  EXPECT_LE(MaxChannelDiff(img.at(right_x, y), 253, 231, 37), 4); // viridis(1) = (0.993, 0.906, 0.144)
}

TEST(PanelsTest, DeterministicInOneRendererAndAcrossRenderers) {
  const ProfilePanelData d = MakeTwoTaskProfiles();
  const Image a = Panels().RenderProfiles(d, {640, 360, 1});
  const Image b = Panels().RenderProfiles(d, {640, 360, 1});
  EXPECT_EQ(a.rgb, b.rgb);
  // A scale change rebuilds the font atlas; coming back gives the same bytes.
  Panels().RenderProfiles(d, {640, 360, 1.5});
  EXPECT_EQ(Panels().RenderProfiles(d, {640, 360, 1}).rgb, a.rgb);
  const auto fresh = PanelRenderer::Make();
  EXPECT_EQ(fresh->RenderProfiles(d, {640, 360, 1}).rgb, a.rgb);
}

TEST(PanelsTest, FrontDoorRejectsBadOptionsAndData) {
  const ProfilePanelData good = MakeTwoTaskProfiles();
  PanelRenderer& r = Panels();
  EXPECT_THAT([&] { r.RenderProfiles(good, {960, 540, 5}); },
              ThrowsMessage<InputError>(StrEq("panel options: scale: expected 0.5..4, got 5")));
  EXPECT_THAT([&] { r.RenderProfiles(good, {0, 0, 1}); },
              ThrowsMessage<InputError>(StrEq("panel options: image size: expected 1..8192 pixels per side and at most "
                                              "16777216 pixels after scaling, got 0x0 at scale 1")));
  EXPECT_THAT([&] { r.RenderProfiles(good, {20000, 20000, 1}); },
              ThrowsMessage<InputError>(HasSubstr("got 20000x20000 at scale 1")));
  ProfilePanelData bad = good;
  bad.series[1].values.pop_back();
  EXPECT_THAT([&] { r.RenderProfiles(bad, {}); },
              ThrowsMessage<InputError>(StrEq("profile panel: series 'normalised speed' (series[1]): expected 61 values (one per frame), got 60")));
  bad = good;
  bad.t[5] = bad.t[4];
  EXPECT_THAT([&] { r.RenderProfiles(bad, {}); },
              ThrowsMessage<InputError>(StrEq("profile panel: t[5]: expected times increasing, got 0.8 after 0.8")));
  bad = good;
  bad.breakpoints[0].frame = 61;
  EXPECT_THAT([&] { r.RenderProfiles(bad, {}); },
              ThrowsMessage<InputError>(StrEq("profile panel: breakpoints[0]: frame 61: expected 0..60")));
  bad = good;
  bad.series[0].values[3] = INFINITY;
  EXPECT_THAT([&] { r.RenderProfiles(bad, {}); }, ThrowsMessage<InputError>(HasSubstr("value 3: expected a finite number or NaN, got inf")));
  TablePanelData table = MakeTable1();
  table.rows[1].pop_back();
  EXPECT_THAT([&] { r.RenderTable(table, {}); }, ThrowsMessage<InputError>(StrEq("table panel: rows[1]: expected 6 cells, got 5")));
  StateDiagramData diagram = MakeDiagram(1);
  diagram.transitions[0].to = 7;
  EXPECT_THAT([&] { r.RenderStateDiagram(diagram, {}); },
              ThrowsMessage<InputError>(StrEq("state diagram panel: transitions[0]: expected two different states in 0..2, got 0 -> 7")));
  TreePanelData tree = MakeHierarchy();
  tree.nodes[2].children.push_back(3);  // node 3 would have two parents
  EXPECT_THAT([&] { r.RenderTree(tree, {}); },
              ThrowsMessage<InputError>(StrEq("tree panel: nodes[3]: expected exactly one parent (a tree), got a second one in nodes[2]")));
  tree = MakeHierarchy();
  tree.nodes[1].children = {3};  // node 4 is orphaned
  EXPECT_THAT([&] { r.RenderTree(tree, {}); }, ThrowsMessage<InputError>(StrEq("tree panel: nodes[4]: expected a node reachable from the root")));
  tree = MakeHierarchy();
  tree.nodes[3].children = {0};  // a cycle through the root
  EXPECT_THAT([&] { r.RenderTree(tree, {}); }, ThrowsMessage<InputError>(HasSubstr("nodes[0]: expected exactly one parent")));
  SpectrogramPanelData spec = MakeSpectrogram();
  spec.magnitude.pop_back();
  EXPECT_THAT([&] { r.RenderSpectrogram(spec, {}); },
              ThrowsMessage<InputError>(StrEq("spectrogram panel: magnitude: expected 40 x 32 = 1280 values, got 1279")));
  ReviewScreenData screen;
  screen.profiles = good;
  EXPECT_THAT([&] { r.RenderReviewScreen(screen, {}); },
              ThrowsMessage<InputError>(StrEq("review screen: view: expected an RGB image with pixels, got 0x0 with 0 bytes")));
}

// Empty and tiny inputs draw sane images rather than failing.
TEST(PanelsTest, EmptyPanelsAndTinyImagesDraw) {
  PanelRenderer& r = Panels();
  const Image tiny = r.RenderProfiles(MakeTwoTaskProfiles(), {1, 1, 1});
  EXPECT_EQ(tiny.width, 1);
  EXPECT_EQ(r.RenderTable({"empty", {{"i", {0, 0, 0, 0}}}, {}, ""}, {200, 100, 1}).width, 200);
  EXPECT_EQ(r.RenderStateDiagram({"none", {}, {}}, {200, 100, 1}).height, 100);
  EXPECT_EQ(r.RenderText({"none", {}}, {200, 100, 1}).height, 100);
  const Image one = r.RenderTree({"one", {{"root", {}, {}, false}}, 0}, {200, 100, 0.5});
  EXPECT_EQ(one.width, 100);
}

// ---- (h) annotations over a 3-D view ----------------------------------------------------------

// A 640 × 480 view with structure everywhere (a rendered box on the grid), the camera it was drawn with.
struct AnnotatedView {
  Image view;
  Camera camera;
};
const AnnotatedView& BoxView() {
  static const AnnotatedView v = [] {
    Scene scene;
    SceneMesh box;
    box.name = "box";
    for (int i = 0; i < 8; ++i) box.vertices.emplace_back((i & 1) ? 0.1f : -0.1f, (i & 2) ? 0.1f : -0.1f, (i & 4) ? 0.2f : 0.0f);
    box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    box.color = {0.55f, 0.62f, 0.75f, 1};
    scene.meshes.push_back(box);
    AnnotatedView out;
    out.camera = MakeFramingCamera(CalcSceneBounds(scene), CameraPreset::kIso, 640.0 / 480.0, 1.3);
    out.view = Renderer::Make(RendererKind::kEgl)->Render(scene, out.camera, {});
    return out;
  }();
  return v;
}

ViewAnnotationData MakeBoxAnnotations() {
  ViewAnnotationData d;
  d.camera = BoxView().camera;
  d.legend.title = "Contact web \xC2\xB7 {(1)(2345)}";
  d.legend.entries = {{"VF1: thumb", {0.85f, 0.15f, 0.12f, 1}, LegendMarker::kDot},
                      {"VF2: index, middle, ring, little", {0.15f, 0.35f, 0.85f, 1}, LegendMarker::kDot},
                      {"palm contact point", {0.85f, 0.15f, 0.12f, 1}, LegendMarker::kLargeDot},
                      {"object normal", {0.05f, 0.55f, 0.6f, 1}, LegendMarker::kLine},
                      {"box", {0.55f, 0.62f, 0.75f, 1}, LegendMarker::kSwatch},
                      {"frames 12 \xE2\x86\x92 40", {0.78f, 0.86f, 0.96f, 1}, LegendMarker::kGradient, {0.12f, 0.32f, 0.66f, 1}}};
  d.labels = {{Eigen::Vector3d(0.1, -0.1, 0.2), "corner (0.1, \xE2\x88\x92" "0.1, 0.2)", {0.1f, 0.2f, 0.5f, 1}},
              {Eigen::Vector3d(0.1, -0.1, 0.19), "an overlapping tag moves down", {0.5f, 0.1f, 0.1f, 1}},
              {Eigen::Vector3d(-0.1, 0.1, 0.0), "far corner", {0.1f, 0.1f, 0.1f, 1}}};
  return d;
}

TEST(PanelsGoldenTest, ViewAnnotations) {
  testing::ExpectMatchesGolden(Panels().AnnotateView(BoxView().view, MakeBoxAnnotations()), "panel_view_annotations");
}

// The view's pixels survive exactly where nothing is drawn; the legend card sits in its corner;
// a tag's anchor dot is on the pixel its point projects to.
TEST(PanelsProbeTest, AnnotationsKeepTheViewAndMarkTheProjectedPoint) {
  const AnnotatedView& v = BoxView();
  EXPECT_EQ(Panels().AnnotateView(v.view, {}).rgb, v.view.rgb);  // nothing to draw: the same bytes
  ViewAnnotationData d;
  d.camera = v.camera;
  d.legend.title = "legend";
  d.legend.corner = LegendCorner::kBottomRight;
  const Eigen::Vector3d p_W(-0.1, -0.1, 0.2);
  d.labels = {{p_W, "tag", {0.8f, 0.1f, 0.1f, 1}}};
  const Image a = Panels().AnnotateView(v.view, d);
  ASSERT_EQ(a.width, v.view.width);
  ASSERT_EQ(a.height, v.view.height);
  Eigen::Vector2d px;
  ASSERT_TRUE(ProjectToPixel(v.camera, a.width, a.height, p_W, &px));
  const int ax = static_cast<int>(px.x()), ay = static_cast<int>(px.y());
  const std::uint8_t* dot = a.at(ax, ay);
  EXPECT_GT(dot[0], 150) << "the anchor dot is the label's red";
  EXPECT_LT(dot[1], 90);
  // The legend card (near-white) is in the bottom-right corner, 10 px in; the top-left is untouched.
  const std::uint8_t* card = a.at(a.width - 16, a.height - 16);
  EXPECT_GT(card[0], 235);
  EXPECT_GT(card[2], 235);
  int changed_far = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) changed_far += a.at(x, y)[0] != v.view.at(x, y)[0];
  }
  EXPECT_EQ(changed_far, 0);
  // A point behind the eye or outside the image is left out: the same bytes as without it.
  ViewAnnotationData hidden = d;
  hidden.labels.push_back({v.camera.p_WE + (v.camera.p_WE - v.camera.p_WT), "behind", {0, 0, 0, 1}});
  hidden.labels.push_back({v.camera.p_WT + 50.0 * v.camera.up_W.normalized(), "off screen", {0, 0, 0, 1}});
  EXPECT_EQ(Panels().AnnotateView(v.view, hidden).rgb, a.rgb);
}

TEST(PanelsTest, AnnotationsRejectBadInput) {
  PanelRenderer& r = Panels();
  const Image& view = BoxView().view;
  EXPECT_THAT([&] { r.AnnotateView(Image{}, {}); },
              ThrowsMessage<InputError>(StrEq("view annotations: view: expected an RGB image with pixels, got 0x0 with 0 bytes")));
  EXPECT_THAT([&] { r.AnnotateView(view, {}, 8); }, ThrowsMessage<InputError>(StrEq("view annotations: scale: expected 0.5..4, got 8")));
  ViewAnnotationData d = MakeBoxAnnotations();
  d.labels[1].p_W.x() = std::nan("");
  EXPECT_THAT([&] { r.AnnotateView(view, d); },
              ThrowsMessage<InputError>(StrEq("view annotations: label 'an overlapping tag moves down' (labels[1]): expected a finite point")));
  d = MakeBoxAnnotations();
  d.camera.p_WE = d.camera.p_WT;
  EXPECT_THAT([&] { r.AnnotateView(view, d); }, ThrowsMessage<InputError>(HasSubstr("camera: ")));
  d = MakeBoxAnnotations();
  d.legend.entries[0].color[1] = INFINITY;
  EXPECT_THAT([&] { r.AnnotateView(view, d); },
              ThrowsMessage<InputError>(StrEq("view annotations: legend entry 'VF1: thumb': color: expected finite components")));
  // A tiny view and a long legend: drawn, clipped, never a crash.
  Image tiny = Image::Make(4, 3);
  EXPECT_EQ(r.AnnotateView(tiny, MakeBoxAnnotations()).width, 4);
}

TEST(PanelsTest, MissingFontsSayWhatToInstall) {
  EXPECT_THAT([] { PanelRenderer::Make({"/nonexistent/fonts"}); },
              ThrowsMessage<RendererUnavailable>(
                  StrEq("fonts: cannot read /nonexistent/fonts/DejaVuSans.ttf (install fonts-dejavu-core)")));
}

// With GLVND pointed at no vendor library EGL cannot start (a fresh child process).
TEST(PanelsTest, EglWithoutADriverSaysWhatFailed) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/no_vendor.json", 1);
        try {
          PanelRenderer::Make();
        } catch (const RendererUnavailable& e) {
          std::fprintf(stderr, "[%s]\n", e.what());
          std::exit(3);
        }
        std::exit(0);
      },
      ::testing::ExitedWithCode(3), "\\[EGL: egl\\w+ .+ \\(EGL_\\w+\\) on the surfaceless platform\\]");
}

}  // namespace
}  // namespace pbd::render

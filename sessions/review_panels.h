#pragma once
// Converters from analysis results to the flat review-panel descriptions of render/panels.h
// (docs/rendering.md "Panels"): motion profiles with their segmentation (Kang Figs. 15–19), the frame
// classification (Tables 1–2), the N-task state-transition diagram (Figs. 9–10) and the recognition
// printout (§5.8.3, §8.5). render never sees these analysis types; only this file knows both.

#include <string>
#include <vector>

#include "core/motion_profiles.h"
#include "core/segmentation.h"
#include "render/panels.h"
#include "sessions/grasp_report.h"

namespace pbd {

/// The panel phase of a segmentation phase (same meaning).
render::PanelPhase ToPanelPhase(Phase phase);

/// Tables 1–2 set notation of a frame range: "{0, …, 8}", "{9}" for one frame, "" when empty.
std::string FormatFrameSet(const FrameRange& range);

/// Kang Figs. 15–19: three stacked plots — normalised fingertip polygon area, hand speed and volume
/// sweep rate (each divided by its maximum, MotionProfiles' *_normalized) against frame number, with
/// result.best's phases as bands and its breakpoints as lines labelled "g₁ · 9" / "u₁ · 14" (low
/// confidence as the segmentation marks it). An empty segmentation gives the plots without bands or
/// breakpoints. Throws InputError when the profile vectors differ in size or have fewer than 2 frames.
render::ProfilePanelData MakeProfilePanelData(const MotionProfiles& profiles, const SegmentationResult& result,
                                              const std::string& title = "Motion profiles");

/// Tables 1–2: columns i, P_i, g_i, M_i, u_i, D (header tinted with the phase colours); one row per
/// subtask, then a row holding the depart D. Caption "N = 3 · E = 0.0123 · 45 frames" (or "no valid
/// segmentation").
render::TablePanelData MakeClassificationTableData(const Segmentation& segmentation,
                                                   const std::string& title = "Frame classification");

/// Figs. 9–10: states P_i / M_i / D (caption the phase name, detail "frames a–b"), transitions g_i and
/// u_i with "frame k".
render::StateDiagramData MakeStateDiagramData(const Segmentation& segmentation,
                                              const std::string& title = "Task structure");

/// The recognition printout (FormatGraspReport), one panel line per printed line.
render::TextPanelData MakeGraspPrintoutData(const GraspReport& report, const std::string& title = "Grasp recognition");

/// Any printed text (e.g. FormatSegmentReport) as a text panel, split at newlines (a final newline
/// adds no empty line).
render::TextPanelData MakeTextPanelData(const std::string& text, const std::string& title);

/// The composed review screen: the 3-D `view`, the profiles, table and diagram of `result.best`, and
/// `printout`; the status line summarises N, breakpoints and low-confidence ones.
render::ReviewScreenData MakeReviewScreenData(const std::string& document, const MotionProfiles& profiles,
                                              const SegmentationResult& result, render::Image view,
                                              render::TextPanelData printout);

}  // namespace pbd

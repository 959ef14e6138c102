#pragma once
// The grasp abstraction hierarchy (Kang §5.8, Figs. 40, 42, 44, 46) for people: as a tree panel
// (render::TreePanelData, drawn by PanelRenderer::RenderTree) and as the §5.8.3 schema text of a
// `pbd grasp` report. docs/grasp-recognition.md "Grasp abstraction hierarchy".

#include <string>

#include "core/grasp_hierarchy.h"
#include "render/panels.h"
#include "sessions/grasp_report.h"

namespace pbd {

/// The hierarchy of a `pbd grasp` report: MakeGraspHierarchy(report.web, report.mapping.best,
/// report.classification, report.oppositions) — no joint angles, wrist pose or hand model (the
/// contacts file has none), so the thumb's ABDUCT-ANGLE is the file's thumb abduction.
GraspHierarchy MakeGraspHierarchy(const GraspReport& report);

/// The tree of Fig. 40 with the fillers of Figs. 42/44/46: WRIST+HAND (root) → WRIST, HAND;
/// HAND → OPP_k, VF_k, then the fingers in no VF; VF_k → its members (VOLAR, FINGER_i). Segments and
/// joints are lines of their finger's node ("S0 S1 S2 ● ○ ●"). Highlighted (the recognised branch):
/// WRIST+HAND, HAND, every VF and its active members, and the strongest opposition (the first of
/// equal strength). Node order = the order of GraspHierarchy's vectors; deterministic.
render::TreePanelData MakeGraspHierarchyTreeData(const GraspHierarchy& hierarchy,
                                                 const std::string& title = "Grasp abstraction hierarchy");

/// FormatGraspHierarchySchema(MakeGraspHierarchy(report)) under a one-line heading naming the
/// file: what the integrator appends to the `pbd grasp` printout.
std::string FormatGraspHierarchyText(const GraspReport& report);

}  // namespace pbd

#pragma once
// The grasp abstraction hierarchy (Kang §5.8, Fig. 40; core/grasp_hierarchy.h) written out: as
// deterministic JSON (SI units, for tools) and as the thesis's frame schemata (§5.8.3: "{{ NAME",
// one "SLOT: filler" per line, "}}"; lengths in cm, angles in degrees, as the thesis prints them).
// Layout and slot list: docs/grasp-recognition.md "Grasp abstraction hierarchy".

#include <string>

#include "core/grasp_hierarchy.h"

namespace pbd {

/// Deterministic JSON (keys in a fixed order, byte-identical for identical input), format
/// "pbd-grasp-hierarchy" version 1; lengths m, angles rad, forces N, in W. An unknown optional value
/// (no joint angles, no hand model, no wrist pose) is written as null. Throws InputError
/// ("grasp hierarchy: <field>: expected a finite number, got nan") for a non-finite number.
std::string WriteGraspHierarchyJson(const GraspHierarchy& hierarchy);

/// The schemata, one frame per element in the order WRIST+HAND, WRIST, HAND, VOLAR, VF_k, OPP_k,
/// then per finger FINGER_i, its joints J0..J3 and segments S0..S2; each frame indented two spaces
/// per level of Fig. 40 (WRIST+HAND 0, WRIST/HAND 1, VOLAR/VF/OPP/FINGER 2, joints/segments 3), its
/// slots three more. Slots with unknown fillers are left out; ACTIVE is T or NIL. Ends in "\n".
std::string FormatGraspHierarchySchema(const GraspHierarchy& hierarchy);

}  // namespace pbd

#pragma once
// Synthesised demonstrations with known ground truth: a right hand reaching for an object,
// grasping it, transporting it and letting go (the pregrasp / grasp / manipulation / ungrasp /
// depart phases of Kang §4.2). Hand transport follows minimum-jerk profiles (the bell-shaped
// speed profile of reaching, §4.3.1); preshape runs in parallel with transport. Deterministic:
// the only randomness is a seeded tremor.

#include <cstdint>
#include <string>

#include "core/demonstration.h"

namespace pbd {

/// Phase boundaries of the synthesised pick-and-place, in seconds from the start.
struct PickAndPlaceTiming {
  double reach_end = 1.8;      // hand reaches the object (pregrasp ends, grasp begins)
  double grasp_end = 2.3;      // fingers closed (manipulation begins)
  double transport_end = 4.2;  // object placed (ungrasp begins)
  double release_end = 4.7;    // fingers open (depart begins)
  double end = 6.0;
};

struct PickAndPlaceParams {
  std::string name = "pick_and_place_cylinder";
  std::string object_id = "cylinder";
  std::string object_model = "objects/cylinder_r33mm.obj";  // asset name
  double object_radius = 0.033;                          // m (Kang Table 3: 3.3 cm cylinder)
  double object_height = 0.15;                           // m (docs/objects.md: rods are 15 cm long)
  // Object frame O at the centre of the footprint, +z up (docs/objects.md); the table is z = 0.
  Eigen::Vector3d p_WO_start{0.45, 0.0, 0.0};            // object origin before the task (m)
  Eigen::Vector3d p_WO_goal{0.45, 0.25, 0.0};            // object origin after the task (m)
  Eigen::Vector3d p_WH_start{0.05, -0.30, 0.20};         // hand origin at t = 0 (m)
  double lift_height = 0.08;                             // m, apex of the transport arc
  double rate = 120.0;                                   // Hz
  PickAndPlaceTiming timing;
  double tremor_position = 0.0003;                       // m, 1-sigma
  double tremor_angle = 0.003;                           // rad, 1-sigma
  std::uint32_t seed = 1;
  HandModelParams hand;
};

/// A pick-and-place of an upright cylinder with a type 2 coal-hammer grasp — Kang's grasp of the
/// 3.3 cm cylinder (§5.7.1 Table 7 expt 2: the thumb abducted and touching), as
/// MakeSyntheticGrasp poses it. The object has before/after poses and a pose at every frame (it
/// moves with the hand while grasped). Joint tremor stays inside the hand model's limits.
Demonstration MakePickAndPlaceDemonstration(const PickAndPlaceParams& params);

/// Minimum-jerk position profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ for τ clamped to [0, 1].
double MinimumJerk(double tau);

}  // namespace pbd

#pragma once
// Closest-point primitives shared by the proximity queries (core/collision.cc, core/ray_casting.cc,
// core/hand_contacts.cc): exact, branch-by-region formulas of Ericson, *Real-Time Collision
// Detection* (2005). Units: whatever the inputs are in (metres throughout pbd).

#include <Eigen/Core>

namespace pbd {

/// The point of triangle abc nearest p (Ericson §5.1.5). A degenerate triangle gives a point of it.
Eigen::Vector3d CalcClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                           const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// The closest points of segments p0–p1 (*cp) and q0–q1 (*cq) (Ericson §5.1.9); a zero-length
/// segment is its point. Returns their distance.
double CalcClosestPointsOfSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                   const Eigen::Vector3d& q1, Eigen::Vector3d* cp, Eigen::Vector3d* cq);

}  // namespace pbd

#include "core/robot_collision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "core/geometry.h"
#include "core/units.h"

namespace pbd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Principal axes of a point set: centroid and the covariance eigenvectors (columns, ascending
// eigenvalue), right-handed.
void CalcPrincipalAxes(const std::vector<Eigen::Vector3d>& p, Eigen::Vector3d* centre,
                       Eigen::Matrix3d* axes) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : p) c += v;
  c /= static_cast<double>(std::max<std::size_t>(p.size(), 1));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : p) cov += (v - c) * (v - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d r = eig.eigenvectors();
  if (r.determinant() < 0) r.col(0) = -r.col(0);
  *centre = c;
  *axes = r;
}

// A box polyhedron with the given extents in frame X (centre and axes).
ConvexPolyhedron MakeBoxIn(const Eigen::Isometry3d& X, const Eigen::Vector3d& size) {
  return TransformPolyhedron(X, MakeBoxPolyhedron(size));
}

ConvexPolyhedron MakePrism(double radius, double z0, double z1, int sides) {
  ConvexPolyhedron poly;
  const double rv = radius / std::cos(kPi / sides);
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * kPi * k / sides;  // face normal angle
    poly.planes.emplace_back(std::cos(a), std::sin(a), 0.0, -radius);
    const double av = a + kPi / sides;
    poly.vertices.emplace_back(rv * std::cos(av), rv * std::sin(av), z0);
    poly.vertices.emplace_back(rv * std::cos(av), rv * std::sin(av), z1);
  }
  poly.planes.emplace_back(0.0, 0.0, 1.0, -z1);
  poly.planes.emplace_back(0.0, 0.0, -1.0, z0);
  return poly;
}

std::vector<Eigen::Vector3d> MeshVertices(const RobotGeometry& g) {
  std::vector<Eigen::Vector3d> v;
  if (g.mesh) v = g.mesh->vertices;
  return v;
}

// Geometry (in its frame G) -> finger segment in L.
bool MakeSegment(const RobotGeometry& g, FingerSegment* out) {
  FingerSegment s;
  switch (g.shape) {
    case RobotShape::kCylinder:
    case RobotShape::kCapsule:
      s.p_A = Eigen::Vector3d(0, 0, -0.5 * g.size.y());
      s.p_B = Eigen::Vector3d(0, 0, 0.5 * g.size.y());
      s.radius_a = s.radius_b = g.size.x();
      break;
    case RobotShape::kSphere:
      s.radius_a = s.radius_b = g.size.x();
      break;
    case RobotShape::kBox: {
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (g.size[i] > g.size[k]) k = i;
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      s.p_A = Eigen::Vector3d::Zero();
      s.p_A[k] = -0.5 * g.size[k];
      s.p_B = -s.p_A;
      s.radius_a = s.radius_b = 0.5 * std::hypot(g.size[i], g.size[j]);
      break;
    }
    case RobotShape::kMesh: {
      const std::vector<Eigen::Vector3d> v = MeshVertices(g);
      if (v.empty()) return false;
      Eigen::Vector3d c;
      Eigen::Matrix3d axes;
      CalcPrincipalAxes(v, &c, &axes);
      const Eigen::Vector3d u = axes.col(2);
      double t0 = kInf, t1 = -kInf;
      for (const Eigen::Vector3d& p : v) {
        t0 = std::min(t0, (p - c).dot(u));
        t1 = std::max(t1, (p - c).dot(u));
      }
      s.p_A = c + t0 * u;
      s.p_B = c + t1 * u;
      const double mid = 0.5 * (t0 + t1);
      for (const Eigen::Vector3d& p : v) {
        const double t = (p - c).dot(u);
        const double rho = ((p - c) - t * u).norm();
        double& r = (t <= mid) ? s.radius_a : s.radius_b;
        r = std::max(r, rho);
      }
      // Grow both radii until every vertex is inside (the frustum between the end radii).
      double deficit = 0;
      for (const Eigen::Vector3d& p : v) deficit = std::max(deficit, CalcSegmentSignedDistance(s, p));
      s.radius_a += deficit;
      s.radius_b += deficit;
      break;
    }
  }
  *out = TransformSegment(g.X_LG, s);
  return true;
}

// Geometry -> convex polyhedron in L.
bool MakePolyhedron(const RobotGeometry& g, ConvexPolyhedron* out) {
  switch (g.shape) {
    case RobotShape::kBox:
      *out = MakeBoxIn(g.X_LG, g.size);
      return true;
    case RobotShape::kSphere:
      *out = MakeBoxIn(g.X_LG, Eigen::Vector3d::Constant(2 * g.size.x()));
      return true;
    case RobotShape::kCylinder:
      *out = TransformPolyhedron(g.X_LG, MakePrism(g.size.x(), -0.5 * g.size.y(), 0.5 * g.size.y(), 12));
      return true;
    case RobotShape::kCapsule:
      *out = TransformPolyhedron(
          g.X_LG, MakePrism(g.size.x(), -0.5 * g.size.y() - g.size.x(), 0.5 * g.size.y() + g.size.x(), 12));
      return true;
    case RobotShape::kMesh: {
      const std::vector<Eigen::Vector3d> v = MeshVertices(g);
      if (v.empty()) return false;
      Eigen::Vector3d c;
      Eigen::Matrix3d axes;
      CalcPrincipalAxes(v, &c, &axes);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
      for (const Eigen::Vector3d& p : v) {
        const Eigen::Vector3d t = axes.transpose() * (p - c);
        lo = lo.cwiseMin(t);
        hi = hi.cwiseMax(t);
      }
      Eigen::Isometry3d X_GX = Eigen::Isometry3d::Identity();
      X_GX.linear() = axes;
      X_GX.translation() = c + axes * (0.5 * (lo + hi));
      const Eigen::Vector3d size = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-6));
      *out = MakeBoxIn(g.X_LG * X_GX, size);
      return true;
    }
  }
  return false;
}

// Signed distance of p to the link's shapes (min over them).
double CalcLinkPointDistance(const LinkCollisionShapes& link, const Eigen::Vector3d& p) {
  double d = kInf;
  for (const FingerSegment& s : link.segments) d = std::min(d, CalcSegmentSignedDistance(s, p));
  for (const ConvexPolyhedron& poly : link.polyhedra) d = std::min(d, CalcPolyhedronPlaneDistance(poly, p));
  return d;
}

// Bounding sphere of the link's shapes (centre, radius); radius -1 when it has none.
void CalcLinkBound(const LinkCollisionShapes& link, Eigen::Vector3d* centre, double* radius) {
  std::vector<std::pair<Eigen::Vector3d, double>> balls;
  for (const FingerSegment& s : link.segments) {
    balls.emplace_back(s.p_A, s.radius_a);
    balls.emplace_back(s.p_B, s.radius_b);
  }
  for (const ConvexPolyhedron& poly : link.polyhedra)
    for (const Eigen::Vector3d& v : poly.vertices) balls.emplace_back(v, 0.0);
  if (balls.empty()) {
    *radius = -1;
    return;
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& b : balls) c += b.first;
  c /= static_cast<double>(balls.size());
  double r = 0;
  for (const auto& b : balls) r = std::max(r, (b.first - c).norm() + b.second);
  *centre = c;
  *radius = r;
}

}  // namespace

// Kang §7.6: the conical frustum with hemispherical caps as the convex hull of two spheres; its
// signed distance is the maximum over supporting half-spaces (exact inside and outside).
double CalcSegmentSignedDistance(const FingerSegment& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = s.p_B - s.p_A;
  const double length = ab.norm();
  const double r1 = s.radius_a, r2 = s.radius_b;
  if (length <= std::abs(r1 - r2)) {  // one end sphere contains the other (or a sphere)
    return r1 >= r2 ? (p - s.p_A).norm() - r1 : (p - s.p_B).norm() - r2;
  }
  const Eigen::Vector3d u = ab / length;
  const Eigen::Vector3d pa = p - s.p_A;
  const double y = pa.dot(u);
  const double x = (pa - y * u).norm();
  const double sin_a = (r1 - r2) / length;
  const double cos_a = std::sqrt(std::max(0.0, 1 - sin_a * sin_a));
  const double side = x * cos_a + y * sin_a - r1;  // distance to the tangent cone line
  // Sphere A supports the directions with w_y ≤ sin α, sphere B those with w_y ≥ sin α.
  const double da = std::hypot(x, y);
  const double f_a = (y <= sin_a * da) ? da - r1 : side;
  const double db = std::hypot(x, y - length);
  const double f_b = (y - length >= sin_a * db) ? db - r2 : side;
  return std::max(f_a, f_b);
}

FingerSegment TransformSegment(const Eigen::Isometry3d& X_AB, const FingerSegment& s) {
  FingerSegment t = s;
  t.p_A = X_AB * s.p_A;
  t.p_B = X_AB * s.p_B;
  return t;
}

// Kang §7.6: union of spheres along segment 1 against segment 2 expanded, then the reverse.
bool CheckSegmentsCollide(const FingerSegment& s1, const FingerSegment& s2, double margin) {
  const auto one_way = [margin](const FingerSegment& a, const FingerSegment& b) {
    const double length = (a.p_B - a.p_A).norm();
    const double spacing = std::max(std::min(0.5 * std::min(a.radius_a, a.radius_b), 1e-3), 1e-4);
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const Eigen::Vector3d c = a.p_A + t * (a.p_B - a.p_A);
      const double r = a.radius_a + t * (a.radius_b - a.radius_a);
      if (CalcSegmentSignedDistance(b, c) - r < margin) return true;  // the sphere shrunk to c, b grown by r
    }
    return false;
  };
  Eigen::Vector3d c1, c2;
  const double axis = CalcClosestPointsOfSegments(s1.p_A, s1.p_B, s2.p_A, s2.p_B, &c1, &c2);
  if (axis > std::max(s1.radius_a, s1.radius_b) + std::max(s2.radius_a, s2.radius_b) + margin) return false;
  return one_way(s1, s2) || one_way(s2, s1);
}

double CalcPolyhedronPlaneDistance(const ConvexPolyhedron& poly, const Eigen::Vector3d& p) {
  double d = -kInf;
  for (const Eigen::Vector4d& pl : poly.planes) d = std::max(d, pl.head<3>().dot(p) + pl[3]);
  return d;
}

ConvexPolyhedron TransformPolyhedron(const Eigen::Isometry3d& X_AB, const ConvexPolyhedron& poly) {
  ConvexPolyhedron t;
  t.vertices.reserve(poly.vertices.size());
  for (const Eigen::Vector3d& v : poly.vertices) t.vertices.push_back(X_AB * v);
  t.planes.reserve(poly.planes.size());
  for (const Eigen::Vector4d& pl : poly.planes) {
    const Eigen::Vector3d n = X_AB.linear() * pl.head<3>();
    t.planes.emplace_back(n.x(), n.y(), n.z(), pl[3] - n.dot(X_AB.translation()));
  }
  return t;
}

ConvexPolyhedron MakeBoxPolyhedron(const Eigen::Vector3d& size) {
  ConvexPolyhedron poly;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    poly.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector4d pl = Eigen::Vector4d::Zero();
    pl[k] = 1;
    pl[3] = -h[k];
    poly.planes.push_back(pl);
    pl[k] = -1;
    poly.planes.push_back(pl);
  }
  return poly;
}

RobotCollisionModel RobotCollisionModel::Make(const RobotModel& model) {
  // A model without a hand declaration (an arm) has only kOther links.
  const RobotHandDeclaration hand = model.hand() ? *model.hand() : RobotHandDeclaration{};
  RobotCollisionModel cm;
  cm.model_ = &model;
  const int n = static_cast<int>(model.links().size());
  cm.links_.resize(n);
  for (int l = 0; l < n; ++l) {
    cm.links_[l].link = l;
    cm.links_[l].role = RobotLinkRole::kOther;
  }
  for (int f = 0; f < static_cast<int>(hand.fingers.size()); ++f)
    for (int l : hand.fingers[f].links) {
      cm.links_[l].role = RobotLinkRole::kFinger;
      cm.links_[l].finger = f;
    }
  for (int l : hand.palm_links) {
    cm.links_[l].role = RobotLinkRole::kPalm;
    cm.links_[l].finger = -1;
  }
  for (int l = 0; l < n; ++l) {
    const RobotLink& link = model.links()[l];
    const std::vector<RobotGeometry>& geoms = link.collisions.empty() ? link.visuals : link.collisions;
    LinkCollisionShapes& shapes = cm.links_[l];
    for (const RobotGeometry& g : geoms) {
      if (shapes.role == RobotLinkRole::kFinger && g.shape == RobotShape::kBox) {
        FingerSegment s;
        ConvexPolyhedron p;
        if (MakeSegment(g, &s)) shapes.clearance_segments.push_back(s);
        if (MakePolyhedron(g, &p)) shapes.polyhedra.push_back(std::move(p));
        continue;
      }
      bool as_segment = shapes.role == RobotLinkRole::kFinger;
      if (shapes.role == RobotLinkRole::kOther)
        as_segment = g.shape == RobotShape::kSphere || g.shape == RobotShape::kCylinder ||
                     g.shape == RobotShape::kCapsule;
      if (as_segment) {
        FingerSegment s;
        if (MakeSegment(g, &s)) shapes.segments.push_back(s);
      } else {
        ConvexPolyhedron p;
        if (MakePolyhedron(g, &p)) shapes.polyhedra.push_back(std::move(p));
      }
    }
  }
  if (!hand.fingers.empty()) {
    // Pairs in contact at the lower, mid and upper postures alike touch by construction.
    const Eigen::VectorXd postures[3] = {model.LowerLimits(), model.MidPositions(), model.UpperLimits()};
    std::vector<std::pair<int, int>> always = FindFingerCollisions(cm.Pose(Eigen::Isometry3d::Identity(), postures[0]));
    for (int k = 1; k < 3 && !always.empty(); ++k) {
      const std::vector<std::pair<int, int>> now = FindFingerCollisions(cm.Pose(Eigen::Isometry3d::Identity(), postures[k]));
      std::vector<std::pair<int, int>> kept;
      for (const auto& pair : always) {
        if (std::find(now.begin(), now.end(), pair) != now.end()) kept.push_back(pair);
      }
      always = std::move(kept);
    }
    cm.ignored_pairs_ = std::move(always);
  }
  return cm;
}

PosedRobotHand RobotCollisionModel::Pose(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q) const {
  PosedRobotHand posed;
  posed.X_WL = model_->CalcLinkPoses(q, X_WB);
  posed.links = links_;
  posed.ignored_pairs = ignored_pairs_;
  UpdateShapes(&posed);
  return posed;
}

void RobotCollisionModel::UpdateShapes(PosedRobotHand* posed) const {
  PBD_DEMAND(posed->X_WL.size() == links_.size());
  posed->links.resize(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const LinkCollisionShapes& src = links_[l];
    LinkCollisionShapes& dst = posed->links[l];
    dst.link = src.link;
    dst.role = src.role;
    dst.finger = src.finger;
    dst.segments.resize(src.segments.size());
    for (std::size_t i = 0; i < src.segments.size(); ++i)
      dst.segments[i] = TransformSegment(posed->X_WL[l], src.segments[i]);
    dst.clearance_segments.resize(src.clearance_segments.size());
    for (std::size_t i = 0; i < src.clearance_segments.size(); ++i)
      dst.clearance_segments[i] = TransformSegment(posed->X_WL[l], src.clearance_segments[i]);
    dst.polyhedra.resize(src.polyhedra.size());
    for (std::size_t i = 0; i < src.polyhedra.size(); ++i)
      dst.polyhedra[i] = TransformPolyhedron(posed->X_WL[l], src.polyhedra[i]);
  }
}

double CalcLinkSupportGap(const LinkCollisionShapes& link, double support_z) {
  double gap = std::numeric_limits<double>::infinity();
  for (const FingerSegment& seg : link.segments) {
    gap = std::min({gap, seg.p_A.z() - seg.radius_a - support_z, seg.p_B.z() - seg.radius_b - support_z});
  }
  for (const ConvexPolyhedron& poly : link.polyhedra) {
    for (const Eigen::Vector3d& v : poly.vertices) gap = std::min(gap, v.z() - support_z);
  }
  return gap;
}

LinkObjectProximity CalcLinkObjectProximity(const LinkCollisionShapes& link, const CollisionObject& object,
                                            const Eigen::Isometry3d& X_WO,
                                            const std::vector<OrientedPoint>& points_W) {
  LinkObjectProximity best;
  best.link = link.link;
  best.distance = kInf;
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  const auto take = [&](const SurfaceDistance& d) {
    if (d.distance < best.distance) {
      best.distance = d.distance;
      best.penetrating = d.penetrating;
      best.p_W_object = X_WO * d.p_OQ;
      best.p_W_link = X_WO * d.p_OS;
      best.n_W = X_WO.linear() * d.n_O;
    }
  };
  for (const FingerSegment& s : link.segments) {
    const Eigen::Vector3d a = X_OW * s.p_A, b = X_OW * s.p_B;
    const double dr = std::abs(s.radius_a - s.radius_b);
    const int pieces = dr == 0 ? 1 : std::min(8, std::max(1, static_cast<int>(std::ceil(dr / 0.0005))));
    for (int i = 0; i < pieces; ++i) {
      const double t0 = static_cast<double>(i) / pieces, t1 = static_cast<double>(i + 1) / pieces;
      const double r =
          std::max(s.radius_a + t0 * (s.radius_b - s.radius_a), s.radius_a + t1 * (s.radius_b - s.radius_a));
      take(object.CalcCapsuleDistance(a + t0 * (b - a), a + t1 * (b - a), r));
    }
  }
  for (const ConvexPolyhedron& poly : link.polyhedra) {
    std::vector<Eigen::Vector3d> v_O;
    v_O.reserve(poly.vertices.size());
    for (const Eigen::Vector3d& v : poly.vertices) v_O.push_back(X_OW * v);
    SurfaceDistance d = object.CalcConvexDistance(v_O);
    if (d.penetrating && !points_W.empty()) {
      // Depth from the oriented points inside the polyhedron (Kang §7.6 point inclusion).
      double depth = 0;
      int deepest = -1;
      for (std::size_t j = 0; j < points_W.size(); ++j) {
        const double pd = CalcPolyhedronPlaneDistance(poly, points_W[j].p_OP);
        if (pd < -depth) {
          depth = -pd;
          deepest = static_cast<int>(j);
        }
      }
      if (deepest >= 0) {
        d.distance = -depth;
        d.p_OQ = X_OW * points_W[deepest].p_OP;
        d.p_OS = d.p_OQ;
        d.n_O = X_OW.linear() * points_W[deepest].n_O;
      }
    }
    take(d);
  }
  return best;
}

std::vector<IncludedPoint> FindIncludedPoints(const LinkCollisionShapes& link,
                                              const std::vector<OrientedPoint>& points_W, double tolerance) {
  std::vector<IncludedPoint> out;
  Eigen::Vector3d c;
  double radius;
  CalcLinkBound(link, &c, &radius);
  if (radius < 0) return out;
  const double reach = radius + std::max(tolerance, 0.0);
  for (std::size_t j = 0; j < points_W.size(); ++j) {
    if ((points_W[j].p_OP - c).squaredNorm() > reach * reach) continue;
    const double d = CalcLinkPointDistance(link, points_W[j].p_OP);
    if (d <= tolerance) out.push_back({static_cast<int>(j), d});
  }
  return out;
}

namespace {
// The segments a finger link presents to the finger–finger test.
std::vector<FingerSegment> FingerTestSegments(const LinkCollisionShapes& l) {
  std::vector<FingerSegment> s = l.segments;
  s.insert(s.end(), l.clearance_segments.begin(), l.clearance_segments.end());
  return s;
}
}  // namespace

bool CheckFingerLinkCollides(const PosedRobotHand& posed, int link, double margin) {
  const LinkCollisionShapes& a = posed.links[link];
  if (a.role != RobotLinkRole::kFinger) return false;
  const std::vector<FingerSegment> sa_all = FingerTestSegments(a);
  for (const LinkCollisionShapes& b : posed.links) {
    if (b.role != RobotLinkRole::kFinger || b.finger == a.finger) continue;
    const std::pair<int, int> pair = std::minmax(link, b.link);
    if (std::find(posed.ignored_pairs.begin(), posed.ignored_pairs.end(), pair) != posed.ignored_pairs.end()) continue;
    for (const FingerSegment& sa : sa_all)
      for (const FingerSegment& sb : FingerTestSegments(b))
        if (CheckSegmentsCollide(sa, sb, margin)) return true;
  }
  return false;
}

std::vector<std::pair<int, int>> FindFingerCollisions(const PosedRobotHand& posed, double margin) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(posed.links.size());
  for (int i = 0; i < n; ++i) {
    const LinkCollisionShapes& a = posed.links[i];
    if (a.role != RobotLinkRole::kFinger) continue;
    for (int j = i + 1; j < n; ++j) {
      const LinkCollisionShapes& b = posed.links[j];
      if (b.role != RobotLinkRole::kFinger || b.finger == a.finger) continue;
      if (std::find(posed.ignored_pairs.begin(), posed.ignored_pairs.end(), std::make_pair(i, j)) != posed.ignored_pairs.end()) continue;
      bool hit = false;
      for (const FingerSegment& sa : FingerTestSegments(a))
        for (const FingerSegment& sb : FingerTestSegments(b))
          hit = hit || CheckSegmentsCollide(sa, sb, margin);
      if (hit) out.emplace_back(i, j);
    }
  }
  return out;
}

}  // namespace pbd

#include "core/grasp_taxonomy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "core/error.h"

namespace pbd {
namespace {

struct TypeInfo {
  GraspType type;
  const char* id;
};
constexpr TypeInfo kTypes[] = {
    {GraspType::kCylindricalPower, "cylindrical_power"},
    {GraspType::kCoalHammerType1, "coal_hammer_type1"},
    {GraspType::kCoalHammerType2, "coal_hammer_type2"},
    {GraspType::kSphericalPower, "spherical_power"},
    {GraspType::kLateralPinch, "lateral_pinch"},
    {GraspType::kPrismaticPinch, "prismatic_pinch"},
    {GraspType::kDiscPinch, "disc_pinch"},
    {GraspType::kPrismaticPrecision, "prismatic_precision"},
    {GraspType::kDiscPrecision, "disc_precision"},
    {GraspType::kTripod, "tripod"},
};

std::string FingeredPrefix(int n) {
  static const char* const kWords[] = {"ZERO", "ONE", "TWO", "THREE", "FOUR", "FIVE", "SIX"};
  return (n >= 0 && n <= 6 ? std::string(kWords[n]) : std::to_string(n)) + "-FINGERED";  // n > 0 here
}

}  // namespace

const std::vector<GraspType>& AllGraspTypes() {
  static const std::vector<GraspType> kAll = [] {
    std::vector<GraspType> all;
    for (const TypeInfo& t : kTypes) all.push_back(t.type);
    return all;
  }();
  return kAll;
}

const char* GraspTypeId(GraspType type) {
  for (const TypeInfo& t : kTypes)
    if (t.type == type) return t.id;
  return "unknown";
}

GraspType ParseGraspType(const std::string& id, const std::string& source) {
  std::string allowed;
  for (const TypeInfo& t : kTypes) {
    if (id == t.id) return t.type;
    allowed += (allowed.empty() ? "" : ", ") + std::string(t.id);
  }
  throw InputError(source + ": grasp label '" + id + "': expected one of " + allowed);
}

std::string GraspLabelName(const GraspLabel& label) {
  switch (label.type) {
    case GraspType::kCylindricalPower: return "CYLINDRICAL POWER GRASP";
    case GraspType::kCoalHammerType1: return "TYPE 1 'COAL-HAMMER' CYLINDRICAL GRASP";
    case GraspType::kCoalHammerType2: return "TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP";
    case GraspType::kSphericalPower: return "SPHERICAL POWER GRASP";
    case GraspType::kLateralPinch: return "LATERAL PINCH GRASP";
    case GraspType::kPrismaticPinch: return "PRISMATIC PINCH GRASP";
    case GraspType::kDiscPinch: return "DISC PINCH GRASP";
    // Kang §8.5 "FIVE-FINGERED PRISMATIC GRASP"; no finger count known (an operator's label on a
    // subtask without a recognised grasp, the label set offered for one): §6.3.3's "prismatic
    // precision grasp".
    case GraspType::kPrismaticPrecision:
      return label.n_fingers > 0 ? FingeredPrefix(label.n_fingers) + " PRISMATIC GRASP" : "PRISMATIC PRECISION GRASP";
    case GraspType::kDiscPrecision:
      return label.n_fingers > 0 ? FingeredPrefix(label.n_fingers) + " DISC GRASP" : "DISC PRECISION GRASP";
    case GraspType::kTripod: return "TRIPOD GRASP";
  }
  return "UNKNOWN GRASP";
}

bool IsPowerGrasp(GraspType type) {
  // Kang §5.4.2: all volar grasps are power grasps, and so is the lateral pinch.
  return type == GraspType::kCylindricalPower || type == GraspType::kCoalHammerType1 ||
         type == GraspType::kCoalHammerType2 || type == GraspType::kSphericalPower ||
         type == GraspType::kLateralPinch;
}

const std::array<VolarCategory, 3>& VolarCategories() {
  // Kang §5.7.1: the means and standard deviations printed with Tables 9, 10 and 12.
  static const std::array<VolarCategory, 3> kCategories = {{
      {"cylindrical / type 2 coal-hammer", 0.528, 0.017},
      {"type 1 coal-hammer", 0.666, 0.016},
      {"spherical", 0.409, 0.051},
  }};
  return kCategories;
}

double CalcDiscrimination(double x, double mu, double sigma) {
  const double z = (x - mu) / sigma;
  return std::exp(-0.5 * z * z);  // Kang §5.7.2: τ_i
}

double CalcTwoLineFitRms(const std::vector<Eigen::Vector3d>& group_a, const std::vector<Eigen::Vector3d>& group_b) {
  // Pooled within-group scatter: with a common direction d each line passes through its group's
  // centroid, and the squared residual is trace(S) - dᵀSd, least for d along S's top eigenvector.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  size_t n = 0;
  for (const std::vector<Eigen::Vector3d>* group : {&group_a, &group_b}) {
    if (group->empty()) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : *group) c += p;
    c /= static_cast<double>(group->size());
    for (const Eigen::Vector3d& p : *group) scatter += (p - c) * (p - c).transpose();
    n += group->size();
  }
  if (n == 0) return 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const double residual = scatter.trace() - eig.eigenvalues()(2);
  return std::sqrt(std::max(0.0, residual) / static_cast<double>(n));
}

double CalcCircleFitRms(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 3) return 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) c += p;
  c /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (ev(1) <= 1e-12 * std::max(ev(2), 1e-300)) return std::numeric_limits<double>::infinity();  // collinear
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  const Eigen::Vector3d u = eig.eigenvectors().col(2);
  const Eigen::Vector3d v = normal.cross(u);
  Eigen::VectorXd x(n), y(n), h(n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d d = points[k] - c;
    x(k) = d.dot(u);
    y(k) = d.dot(v);
    h(k) = d.dot(normal);
  }
  // Algebraic (Kåsa) fit x² + y² + D x + E y + F = 0.
  Eigen::MatrixXd a(n, 3);
  a.col(0) = x;
  a.col(1) = y;
  a.col(2).setOnes();
  const Eigen::VectorXd b = -(x.array().square() + y.array().square()).matrix();
  const Eigen::Vector3d def = a.colPivHouseholderQr().solve(b);
  Eigen::Vector3d s(-def(0) / 2.0, -def(1) / 2.0, 0.0);  // (centre x, centre y, radius)
  s(2) = std::sqrt(std::max(0.0, s(0) * s(0) + s(1) * s(1) - def(2)));
  // Gauss-Newton on the geometric residual |p - centre| - r.
  for (int iter = 0; iter < 20; ++iter) {
    Eigen::MatrixXd j(n, 3);
    Eigen::VectorXd r(n);
    for (int k = 0; k < n; ++k) {
      const double dx = x(k) - s(0);
      const double dy = y(k) - s(1);
      const double d = std::max(std::hypot(dx, dy), 1e-300);
      r(k) = d - s(2);
      j.row(k) << -dx / d, -dy / d, -1.0;
    }
    const Eigen::Vector3d step = j.colPivHouseholderQr().solve(-r);
    if (!step.allFinite()) break;
    s += step;
    if (step.norm() <= 1e-14 * std::max(1.0, s(2))) break;
  }
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double radial = std::hypot(x(k) - s(0), y(k) - s(1)) - s(2);
    sum += radial * radial + h(k) * h(k);
  }
  const double rms = std::sqrt(sum / n);
  // A nearly collinear set can drive the radius to overflow: no finite circle, as for collinear.
  return std::isfinite(rms) ? rms : std::numeric_limits<double>::infinity();
}

GraspClassification ClassifyGrasp(const ContactWeb& web, const VirtualFingerMapping& mapping,
                                  std::optional<double> thumb_abduction, const GraspClassificationParams& params) {
  GraspClassification out;
  out.volar = web.volar;
  out.thumb_abduction = thumb_abduction;
  // Kang §5.4.2, Fig. 24: degree of fit to a prismatic ("rectangle") or disc shape.
  std::vector<Eigen::Vector3d> thumb_side, finger_side, all;
  for (const ContactPoint& c : web.contacts) {
    (c.finger <= 1 ? thumb_side : finger_side).push_back(c.p_WQ);
    all.push_back(c.p_WQ);
  }
  out.prismatic_fit_rms = CalcTwoLineFitRms(thumb_side, finger_side);
  out.disc_fit_rms = CalcCircleFitRms(all);
  const bool disc = out.disc_fit_rms < out.prismatic_fit_rms;  // ties go to prismatic
  const bool thumb = !web.intradigital[1].empty();

  if (web.volar) {
    // Kang §5.7.2, Fig. 32: the largest τ_i names the power grasp category.
    const double x = mapping.best.c_eff;
    int best = 0;
    for (int i = 0; i < 3; ++i) {
      out.gauss_values[i] = CalcDiscrimination(x, VolarCategories()[i].mu, VolarCategories()[i].sigma);
      if (out.gauss_values[i] > out.gauss_values[best]) best = i;
    }
    if (best == 1) {
      out.label.type = GraspType::kCoalHammerType1;
    } else if (best == 2) {
      out.label.type = GraspType::kSphericalPower;
    } else if (!thumb_abduction.has_value()) {
      out.label.type = GraspType::kCylindricalPower;
      out.warnings.push_back(
          "thumb abduction angle not given: cylindrical power and type 2 coal-hammer grasps not discriminated");
    } else {
      // Kang §5.7.2 / §5.8.3 footnote: high thumb abduction makes it a type 2 coal-hammer grasp.
      out.label.type = *thumb_abduction > params.thumb_abduction_threshold ? GraspType::kCoalHammerType2
                                                                           : GraspType::kCylindricalPower;
    }
    if (best == 1 && thumb)
      out.warnings.push_back("type 1 coal-hammer by the cohesive index, but the thumb touches the object");
  } else if (web.n0 == web.n1) {
    // Kang §5.8.3: fingertip grasp when N0 = N1; Fig. 31: prismatic vs disc.
    out.fingertip = true;
    out.label.n_fingers = web.n0;
    if (web.n0 == 3 && thumb)
      out.label.type = GraspType::kTripod;
    else
      out.label.type = disc ? GraspType::kDiscPrecision : GraspType::kPrismaticPrecision;
    if (web.n0 < 2) out.warnings.push_back("a single finger in contact: not a prehensile grasp");
  } else {
    // Kang §5.4.2: composite non-volar; the lateral pinch is thumb against the index finger's side.
    out.label.n_fingers = web.n0;
    const bool thumb_index_only = web.touching_fingers == std::vector<int>{1, 2};
    if (thumb_index_only)
      out.label.type = GraspType::kLateralPinch;
    else
      out.label.type = disc ? GraspType::kDiscPinch : GraspType::kPrismaticPinch;
  }
  out.power = IsPowerGrasp(out.label.type);
  return out;
}

}  // namespace pbd

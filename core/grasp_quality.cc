#include "core/grasp_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "core/error.h"
#include "core/units.h"

namespace pbd {

namespace {

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// (JJᵀ)⁺ from the eigen-decomposition of the symmetric JJᵀ (eigenvalues below 1e-12 × the
// largest count as zero).
Eigen::MatrixXd PseudoInverseSymmetric(const Eigen::MatrixXd& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  const Eigen::VectorXd& values = eig.eigenvalues();
  const double largest = values.size() > 0 ? values.cwiseAbs().maxCoeff() : 0.0;
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (values[i] > 1e-12 * largest && values[i] > 0.0) inv[i] = 1.0 / values[i];
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

double CalcManipulability(const Eigen::MatrixXd& jacobian) {
  PBD_DEMAND(AllFinite(jacobian));
  if (jacobian.rows() == 0 || jacobian.rows() > jacobian.cols()) return 0.0;
  // Kang §7.3.2 (Yoshikawa): √det(JJᵀ) = product of the singular values of J (m ≤ n).
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian);
  double product = 1.0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) product *= svd.singularValues()[i];
  return product;
}

double CalcCompatibilityIndex(const Eigen::MatrixXd& jacobian, const std::vector<CompatibilityTerm>& terms) {
  PBD_DEMAND(AllFinite(jacobian));
  const Eigen::MatrixXd jjt = jacobian * jacobian.transpose();
  bool need_inverse = false;
  for (const CompatibilityTerm& term : terms) {
    PBD_DEMAND(term.u.size() == jacobian.rows() && term.u.allFinite() && std::isfinite(term.weight));
    need_inverse = need_inverse || term.velocity;
  }
  const Eigen::MatrixXd jjt_inv = need_inverse ? PseudoInverseSymmetric(jjt) : Eigen::MatrixXd();
  // Kang §7.8.3 (Chiu): C = Σ w_i α_i^{±2} + Σ w_j β_j^{±2}, α^{-2} = uᵀ(JJᵀ)u, β^{-2} = uᵀ(JJᵀ)⁻¹u.
  double c = 0.0;
  for (const CompatibilityTerm& term : terms) {
    const double form = term.velocity ? term.u.dot(jjt_inv * term.u) : term.u.dot(jjt * term.u);
    if (term.magnitude) {
      if (form > 0.0) c += term.weight / form;
    } else {
      c += term.weight * form;
    }
  }
  return c;
}

void CalcTangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2) {
  PBD_DEMAND(t1 != nullptr && t2 != nullptr);
  int axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d a = Eigen::Vector3d::Unit(axis);
  *t1 = (a - a.dot(n) * n).normalized();
  *t2 = n.cross(*t1);
}

double CalcContactCompatibilityIndex(const Eigen::MatrixXd& jacobian, const std::vector<Eigen::Vector3d>& normals_W,
                                     double normal_weight, double tangent_weight) {
  PBD_DEMAND(jacobian.rows() == 3 * static_cast<Eigen::Index>(normals_W.size()));
  std::vector<CompatibilityTerm> terms;
  terms.reserve(3 * normals_W.size());
  const Eigen::Index m = jacobian.rows();
  for (std::size_t k = 0; k < normals_W.size(); ++k) {
    const Eigen::Vector3d n = normals_W[k].normalized();
    Eigen::Vector3d t1;
    Eigen::Vector3d t2;
    CalcTangentBasis(n, &t1, &t2);
    const Eigen::Index row = 3 * static_cast<Eigen::Index>(k);
    CompatibilityTerm force;
    force.u = Eigen::VectorXd::Zero(m);
    force.u.segment<3>(row) = n;
    force.weight = normal_weight;
    terms.push_back(force);
    for (const Eigen::Vector3d& t : {t1, t2}) {
      CompatibilityTerm velocity;
      velocity.u = Eigen::VectorXd::Zero(m);
      velocity.u.segment<3>(row) = t;
      velocity.weight = tangent_weight;
      velocity.velocity = true;
      terms.push_back(velocity);
    }
  }
  return CalcCompatibilityIndex(jacobian, terms);
}

std::vector<Wrench> CalcContactWrenches(const std::vector<WrenchContact>& contacts, const Eigen::Vector3d& p_W_centre,
                                        double object_radius, const WrenchSpaceParams& params) {
  if (!std::isfinite(params.friction) || params.friction < 0.0) {
    throw InputError("grasp quality: friction: expected a finite number >= 0, got " + FormatNumber(params.friction));
  }
  if (params.cone_edges < 3) {
    throw InputError("grasp quality: cone_edges: expected an integer >= 3, got " + std::to_string(params.cone_edges));
  }
  if (!std::isfinite(object_radius) || object_radius <= 0.0) {
    throw InputError("grasp quality: object radius: expected a finite number > 0 m, got " + FormatNumber(object_radius));
  }
  if (!std::isfinite(params.torsional_friction) || params.torsional_friction < 0.0) {
    throw InputError("grasp quality: torsional_friction: expected a finite number >= 0 m, got " +
                     FormatNumber(params.torsional_friction));
  }
  std::vector<Wrench> wrenches;
  const int edges = params.friction > 0.0 ? params.cone_edges : 1;
  wrenches.reserve(contacts.size() * static_cast<std::size_t>(edges));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const WrenchContact& contact = contacts[i];
    if (!contact.p_W.allFinite() || !contact.n_W.allFinite() || std::abs(contact.n_W.norm() - 1.0) > 1e-6) {
      throw InputError("grasp quality: contact " + std::to_string(i) +
                       ": expected a finite point and a unit normal, got |n| = " + FormatNumber(contact.n_W.norm()));
    }
    Eigen::Vector3d t1;
    Eigen::Vector3d t2;
    CalcTangentBasis(contact.n_W, &t1, &t2);
    const Eigen::Vector3d r = contact.p_W - p_W_centre;
    for (int k = 0; k < edges; ++k) {
      const double phi = 2.0 * kPi * k / edges;
      // Friction-cone edge with unit normal component (the force pushes into the object).
      const Eigen::Vector3d f =
          -contact.n_W + params.friction * (std::cos(phi) * t1 + std::sin(phi) * t2);
      Wrench w;
      w.head<3>() = f;
      w.tail<3>() = r.cross(f) / object_radius;
      wrenches.push_back(w);
    }
    if (params.torsional_friction > 0.0) {
      // Soft finger: the normal force with the largest torsional moment either way.
      for (double sign : {1.0, -1.0}) {
        Wrench w;
        w.head<3>() = -contact.n_W;
        w.tail<3>() = (r.cross(-contact.n_W) + sign * params.torsional_friction * contact.n_W) / object_radius;
        wrenches.push_back(w);
      }
    }
  }
  return wrenches;
}

double SoftFingerTorsion(double friction, double patch_radius) {
  PBD_DEMAND(std::isfinite(friction) && friction >= 0.0 && std::isfinite(patch_radius) && patch_radius >= 0.0);
  // Johnson 1985 §5.7: the full-slip torsional moment of a Hertzian contact, (3π/16) μ a N.
  return 3.0 * kPi / 16.0 * friction * patch_radius;
}

WrenchSpaceQuality CalcFerrariCannyEpsilon(const std::vector<Wrench>& wrenches) {
  WrenchSpaceQuality result;
  for (const Wrench& w : wrenches) PBD_DEMAND(w.allFinite());
  const int n = static_cast<int>(wrenches.size());
  if (n == 0) {
    result.note = "no wrenches";
    return result;
  }
  Eigen::MatrixXd w_mat(6, n);
  for (int i = 0; i < n; ++i) w_mat.col(i) = wrenches[static_cast<std::size_t>(i)];
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(w_mat);
  const Eigen::VectorXd& sigma = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma[i] > 1e-9 * sigma[0]) ++rank;
  }
  if (rank < 6) {
    result.note = std::to_string(n) + " wrenches span " + std::to_string(rank) + " of 6 dimensions";
    return result;
  }
  if (n < 7) {
    result.note = std::to_string(n) + " wrenches cannot enclose the origin in 6 dimensions (need >= 7)";
    return result;
  }

  std::vector<coordT> points(static_cast<std::size_t>(6 * n));
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 6; ++d) points[static_cast<std::size_t>(6 * i + d)] = wrenches[static_cast<std::size_t>(i)][d];
  }
  // Qhull reports into a memory stream so that it never prints (a full buffer just truncates).
  char message[512] = {0};
  FILE* errfile = fmemopen(message, sizeof(message) - 1, "w");
  if (errfile == nullptr) {
    result.note = "qhull failed: could not open its message stream";
    return result;
  }
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errfile);
  char options[] = "qhull Qt";
  const int exitcode = qh_new_qhull(qh, 6, n, points.data(), False, options, nullptr, errfile);
  double epsilon = std::numeric_limits<double>::infinity();
  Wrench weakest = Wrench::Zero();
  if (exitcode == 0) {
    facetT* facet = nullptr;
    FORALLfacets {
      // Hyperplane normal·x + offset = 0 with an outward unit normal: the origin's distance is −offset.
      const double distance = -facet->offset;
      if (distance < epsilon) {
        epsilon = distance;
        for (int d = 0; d < 6; ++d) weakest[d] = facet->normal[d];
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0;
  int totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fflush(errfile);
  std::fclose(errfile);
  if (exitcode != 0) {
    std::string text(message);
    for (char& c : text) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    if (text.size() > 160) text = text.substr(0, 160);
    result.note = "qhull failed (code " + std::to_string(exitcode) + "): " + text;
    return result;
  }
  if (!std::isfinite(epsilon) || epsilon <= 1e-12) {
    result.note = "origin outside the wrench hull";
    return result;
  }
  result.epsilon = epsilon;
  result.force_closure = true;
  result.weakest_direction = weakest;
  return result;
}

double CalcObjectRadius(const TriangleMesh& mesh, const Eigen::Vector3d& p_centre) {
  PBD_DEMAND(!mesh.vertices.empty());
  double radius = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices) radius = std::max(radius, (v - p_centre).norm());
  return radius;
}

Eigen::MatrixXd CalcGraspJacobian(const RobotModel& model, const MappedGrasp& grasp) {
  PBD_DEMAND(model.hand().has_value());
  PBD_DEMAND(grasp.q.size() == model.num_positions());
  const RobotHandDeclaration& hand = *model.hand();
  // Columns: the contact fingers' own joints, fingers ascending.
  std::vector<int> fingers;
  int rows = 0;
  for (const RobotContact& contact : grasp.contacts) {
    PBD_DEMAND(contact.finger >= -1 && contact.finger < static_cast<int>(hand.fingers.size()));
    PBD_DEMAND(contact.link >= 0 && contact.link < static_cast<int>(model.links().size()));
    if (contact.finger < 0) continue;
    rows += 3;
    if (std::find(fingers.begin(), fingers.end(), contact.finger) == fingers.end()) fingers.push_back(contact.finger);
  }
  std::sort(fingers.begin(), fingers.end());
  std::vector<int> column_of_finger(hand.fingers.size(), -1);
  int cols = 0;
  for (int f : fingers) {
    column_of_finger[static_cast<std::size_t>(f)] = cols;
    cols += static_cast<int>(hand.fingers[static_cast<std::size_t>(f)].positions.size());
  }
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(rows, cols);
  if (rows == 0) return jacobian;
  const std::vector<Eigen::Isometry3d> X_WL = model.CalcLinkPoses(grasp.q, grasp.X_WB);
  int row = 0;
  for (const RobotContact& contact : grasp.contacts) {
    if (contact.finger < 0) continue;
    const RobotFinger& finger = hand.fingers[static_cast<std::size_t>(contact.finger)];
    const Eigen::Vector3d p_LC = X_WL[static_cast<std::size_t>(contact.link)].inverse() * contact.p_WC;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> full = model.CalcJacobian(X_WL, grasp.q, contact.link, p_LC);
    const int col0 = column_of_finger[static_cast<std::size_t>(contact.finger)];
    for (std::size_t j = 0; j < finger.positions.size(); ++j) {
      jacobian.block<3, 1>(row, col0 + static_cast<int>(j)) = full.block<3, 1>(3, finger.positions[j]);
    }
    row += 3;
  }
  return jacobian;
}

RobotGraspQuality CalcRobotGraspQuality(const RobotModel& model, const MappedGrasp& grasp,
                                        const Eigen::Vector3d& p_W_centre, double object_radius,
                                        const GraspQualityParams& params) {
  RobotGraspQuality quality;
  std::vector<WrenchContact> wrench_contacts;
  std::vector<Eigen::Vector3d> normals;
  for (const RobotContact& contact : grasp.contacts) {
    WrenchContact w;
    w.p_W = contact.p_WC;
    w.n_W = contact.n_W;
    wrench_contacts.push_back(w);
    if (contact.finger >= 0) normals.push_back(contact.n_W);
  }
  const std::vector<Wrench> wrenches = CalcContactWrenches(wrench_contacts, p_W_centre, object_radius, params.wrench);
  const WrenchSpaceQuality wrench_quality = CalcFerrariCannyEpsilon(wrenches);
  quality.epsilon = wrench_quality.epsilon;
  quality.force_closure = wrench_quality.force_closure;
  const Eigen::MatrixXd jacobian = CalcGraspJacobian(model, grasp);
  if (jacobian.rows() > 0) {
    quality.manipulability = CalcManipulability(jacobian);
    quality.compatibility =
        CalcContactCompatibilityIndex(jacobian, normals, params.normal_weight, params.tangent_weight);
  }
  return quality;
}

}  // namespace pbd

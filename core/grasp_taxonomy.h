#pragma once
// Grasp classification from the contact web and the virtual-finger mapping (Kang §5.4.2, §5.7.2,
// Figs. 22-24 and 30-32): volar vs non-volar; non-volar fingertip (N0 = N1) vs composite
// (N0 < N1: lateral pinch or pinch); prismatic vs disc by the RMS fit of the contact points to two
// parallel lines vs a circle; volar: discrimination functions τ_i over the grasp cohesive index,
// then the thumb abduction angle. Every choice is in docs/grasp-recognition.md.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/contact_web.h"
#include "core/units.h"
#include "core/virtual_finger.h"

namespace pbd {

/// The grasp labels an operator override may choose from (docs/grasp-recognition.md "Labels").
enum class GraspType {
  kCylindricalPower,    ///< volar, thumb adducted ("cylindrical_power")
  kCoalHammerType1,     ///< volar, thumb off the object ("coal_hammer_type1")
  kCoalHammerType2,     ///< volar, thumb abducted on the object ("coal_hammer_type2")
  kSphericalPower,      ///< volar ("spherical_power")
  kLateralPinch,        ///< composite non-volar, thumb on the side of the index; a power grasp
  kPrismaticPinch,      ///< composite non-volar, contacts fit two lines better ("prismatic_pinch")
  kDiscPinch,           ///< composite non-volar, contacts fit a circle better ("disc_pinch")
  kPrismaticPrecision,  ///< fingertip, N-fingered ("prismatic_precision")
  kDiscPrecision,       ///< fingertip, N-fingered ("disc_precision")
  kTripod,              ///< fingertip: thumb + two fingers ("tripod")
};

/// Every GraspType in declaration order.
const std::vector<GraspType>& AllGraspTypes();
/// The override id, e.g. "coal_hammer_type2".
const char* GraspTypeId(GraspType type);
/// Parses an override id. Throws InputError "<source>: grasp label '<id>': expected one of ..."
/// (the ids in declaration order).
GraspType ParseGraspType(const std::string& id, const std::string& source);

/// A grasp label: the type and, for the N-fingered precision grasps, N (fingers in contact).
struct GraspLabel {
  GraspType type = GraspType::kCylindricalPower;
  int n_fingers = 0;
};

/// The thesis's printed name, e.g. "TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP",
/// "FIVE-FINGERED PRISMATIC GRASP", "TRIPOD GRASP"; an N-fingered precision label without a finger
/// count (n_fingers <= 0) is "PRISMATIC PRECISION GRASP" or "DISC PRECISION GRASP".
std::string GraspLabelName(const GraspLabel& label);
/// Power grasp: every volar grasp and the lateral pinch (Kang §5.4.2); others are precision.
bool IsPowerGrasp(GraspType type);

/// A volar category of Fig. 32 with the mean and standard deviation of its C_eff,max.
struct VolarCategory {
  const char* name;
  double mu;
  double sigma;
};
/// Kang §5.7.1: cylindrical incl. type 2 coal-hammer (Table 9: μ 0.528, σ 0.017), type 1
/// coal-hammer (Table 10: 0.666, 0.016), spherical (Table 12: 0.409, 0.051), in that order — the
/// order of the "Gauss values" of §5.8.3 (derivation: docs/grasp-recognition.md).
const std::array<VolarCategory, 3>& VolarCategories();

/// Kang §5.7.2: τ = exp(-½((x - μ)/σ)²).
double CalcDiscrimination(double x, double mu, double sigma);

/// RMS distance (m) of the points to two parallel lines, group A's points to one and group B's to
/// the other, best common direction (the prismatic "rectangle" fit); one line when a group is empty.
double CalcTwoLineFitRms(const std::vector<Eigen::Vector3d>& group_a, const std::vector<Eigen::Vector3d>& group_b);
/// RMS 3-D distance (m) of the points to their best-fit circle (least-squares plane, algebraic
/// circle fit refined by Gauss-Newton on the geometric distance); 0 for fewer than 3 points;
/// +infinity when the points are collinear (no finite circle).
double CalcCircleFitRms(const std::vector<Eigen::Vector3d>& points);

struct GraspClassificationParams {
  /// Thumb abduction above which a cylindrical grasp is a type 2 coal-hammer (rad). 20° from the
  /// §5.8.3 footnote (glove data, as here), not §5.7.2's 45°: docs/grasp-recognition.md.
  double thumb_abduction_threshold = DegToRad(20.0);
};

struct GraspClassification {
  GraspLabel label;
  bool power = false;
  bool volar = false;
  bool fingertip = false;  ///< non-volar with N0 = N1 (Kang §5.8.3)
  /// τ for VolarCategories() (volar grasps only; zeros otherwise).
  std::array<double, 3> gauss_values{};
  /// Prismatic fit: thumb's contacts (and the palm's) on one line, the other fingers' on a parallel
  /// one; disc fit: all contacts on one circle. RMS (m).
  double prismatic_fit_rms = 0.0;
  double disc_fit_rms = 0.0;
  std::optional<double> thumb_abduction;  ///< rad, as given
  std::vector<std::string> warnings;      ///< e.g. thumb abduction needed but not given
};

/// Kang §5.7.2, Figs. 30-32. `thumb_abduction` (rad): deviation of the thumb from its standard
/// position (extended, in the palm plane); used only to split cylindrical from type 2 coal-hammer.
GraspClassification ClassifyGrasp(const ContactWeb& web, const VirtualFingerMapping& mapping,
                                  std::optional<double> thumb_abduction,
                                  const GraspClassificationParams& params = {});

}  // namespace pbd

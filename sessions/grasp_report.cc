#include "sessions/grasp_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/units.h"
#include "io/contacts_json.h"
#include "core/error.h"

namespace pbd {
namespace {

void AppendConfiguration(std::ostringstream& s, const char* title, const VirtualFingerConfiguration& c) {
  s << title << " effective cohesive index = " << FormatFixed(c.c_eff, 6) << "; configuration " << c.notation << "\n";
  for (size_t k = 0; k < c.vfs.size(); ++k) {
    s << "Virtual finger vf" << k << " = {";
    for (int f : c.vfs[k].fingers) s << ' ' << f;
    s << " }; Cohesive index = " << FormatFixed(c.vfs[k].cohesive_index, 6) << "\n";
  }
  s << "-----\n";
}

}  // namespace

GraspReport CalcGraspReport(const std::filesystem::path& contacts_json) {
  const ContactsInput input = LoadContactsJson(contacts_json);
  GraspReport r;
  r.path = contacts_json;
  r.name = input.name;
  r.web = input.web;
  r.thumb_abduction = input.thumb_abduction;
  r.mapping = CalcVirtualFingerMapping(r.web);
  r.classification = ClassifyGrasp(r.web, r.mapping, r.thumb_abduction);
  r.oppositions = CalcOppositionSpaces(r.web, r.mapping.best);
  return r;
}

std::string FormatGraspReport(const GraspReport& r) {
  const GraspClassification& g = r.classification;
  std::ostringstream s;
  s << "Grasp recognition (Kang §5.7.2): " << r.path.filename().string();
  if (!r.name.empty()) s << " (" << r.name << ")";
  s << "\nFingers: 0 palm, 1 thumb, 2 index, 3 middle, 4 ring, 5 little\n-----\n";
  AppendConfiguration(s, "Best", r.mapping.best);
  if (r.mapping.next_best.has_value()) AppendConfiguration(s, "Next best", *r.mapping.next_best);
  s << "Contact code is " << r.web.contact_code << " (little ... palm)\n";
  s << "N_0 = " << r.web.n0 << "; N_1 = " << r.web.n1 << " (active fingers incl. palm; active segments)\n";
  s << "Contact web planarity RMS = " << FormatFixed(MToCm(r.web.planarity_rms), 6) << " (cm)\n";
  s << "Grasp is a " << (r.web.volar ? "volar" : "non-volar") << ", " << (g.power ? "power" : "precision")
    << " grasp.\n";
  if (r.web.volar) {
    s << "Gauss values = " << FormatFixed(g.gauss_values[0], 6) << ", " << FormatFixed(g.gauss_values[1], 6) << ", "
      << FormatFixed(g.gauss_values[2], 6) << " (cylindrical/type 2 coal-hammer, type 1 coal-hammer, spherical)\n";
  } else {
    s << "Grasp is " << (g.fingertip ? "Fingertip Grasp" : "Composite Non-volar Grasp") << ".\n";
  }
  s << "Thumb abduction angle = ";
  if (g.thumb_abduction.has_value())
    s << FormatFixed(RadToDeg(*g.thumb_abduction), 1) << " degs\n";
  else
    s << "not given\n";
  s << "RMS error: prismatic_fit = " << FormatFixed(MToCm(g.prismatic_fit_rms), 6) << "; disc_fit = "
    << (std::isfinite(g.disc_fit_rms) ? FormatFixed(MToCm(g.disc_fit_rms), 6) : std::string("inf")) << " (cm)\n";
  s << "Grasp is " << GraspLabelName(g.label) << ". [label " << GraspTypeId(g.label.type) << "]\n";
  s << "Number of virtual fingers = " << r.mapping.best.vfs.size() << "\n";
  s << "Number of opposition spaces = " << r.oppositions.size() << "\n";
  if (!r.oppositions.empty()) s << "Virtual fingers involved in opposition spaces:\n";
  for (size_t k = 0; k < r.oppositions.size(); ++k) {
    const OppositionSpace& o = r.oppositions[k];
    s << "  opp" << k << " : vf" << o.vf_a << ", vf" << o.vf_b << "; Opposition strength = " << FormatFixed(o.strength, 6)
      << "; " << OppositionTypeName(o.type) << "\n";
  }
  for (const std::string& w : g.warnings) s << "Warning: " << w << "\n";
  return s.str();
}

}  // namespace pbd

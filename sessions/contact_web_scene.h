#pragma once
// The contact web drawn into a 3-D scene (Kang §5.4.1, Figs. 25–29): each contact point as a
// sphere coloured by its virtual finger, the palm's effective contact point larger, the web's
// edges, and the object normals at the contacts. Filled from session results; render/ draws it.

#include <vector>

#include "core/session.h"
#include "render/camera.h"
#include "render/scene.h"

namespace pbd {

/// Display colour of virtual finger k (0-based, in the configuration's order): VF1 red, VF2 blue,
/// VF3 green; -1 (not in any VF) grey.
render::Rgba VirtualFingerColor(int vf);

struct ContactWebSceneOptions {
  double point_radius = 0.0035;   ///< m
  double palm_radius = 0.006;     ///< m
  double normal_length = 0.018;   ///< m
  float edge_width_px = 2.5f;
};

/// Adds the contact web of `grasp` to `scene`: points, edges (between the contacts of successive
/// fingers, thumb to little, closing back to the thumb; the palm joined to every finger's
/// contacts) and normals.
void AddContactWeb(const GraspRecognition& grasp, const ContactWebSceneOptions& options, render::Scene* scene);

/// Index of the virtual finger of `best` that holds `finger`, or -1.
int FindVirtualFinger(const VirtualFingerConfiguration& best, int finger);

/// The camera for a contact-web view of `grasp` (docs/rendering.md "Contact-web view"): framing
/// `scene` as MakeFramingCamera does, from the iso direction turned about the vertical in 30°
/// steps — the turn that sees a contact of the most virtual fingers, then the most contacts, then
/// the smallest turn (counter-clockwise first). A contact is seen when its outward object normal
/// is within 85° of the direction to the eye (the object hides those beyond; others that it
/// hides on a non-convex object still count).
render::Camera MakeContactWebCamera(const render::Scene& scene, const GraspRecognition& grasp, double aspect,
                                    double margin);

}  // namespace pbd

#pragma once
// The session file (docs/sessions.md, schema docs/schemas/session.schema.json) and the overrides file
// (docs/schemas/overrides.schema.json). JSON, versioned, written deterministically (the same session
// gives the same bytes) and read strictly: an unknown key, a missing field or a value of the wrong
// kind is an InputError naming the file and the field's path — never silently dropped.
//
// Units in the file: lengths in metres, angles in degrees (keys ending in `_deg`), times in seconds,
// frames as 0-based indices into the recording; poses as {"position": [x, y, z] (m),
// "quaternion": [w, x, y, z]}.

#include <string>
#include <string_view>
#include <vector>

#include "core/session.h"

namespace pbd {

/// The session as JSON text (2-space indent, trailing newline).
std::string WriteSessionJson(const Session& session);
/// Parses a session file. `source` names it in messages. Throws InputError.
Session ParseSessionJson(std::string_view text, const std::string& source);

/// The overrides file: `edit` as JSON (format "pbd-overrides", version 1).
std::string WriteOverridesJson(const OverrideEdit& edit);
/// Parses an overrides file (as the report's editor exports it). Throws InputError.
OverrideEdit ParseOverridesJson(std::string_view text, const std::string& source);

/// Canonical JSON of the overrides and of the parameters (one line, fixed key order), the inputs of
/// the results digest.
std::string CanonicalOverridesJson(const SessionOverrides& overrides);
std::string CanonicalParamsJson(const PipelineParams& params);
/// Canonical JSON of the robot targets (part of the results digest when there are any).
std::string CanonicalRobotTargetsJson(const std::vector<RobotTarget>& targets);

/// `results` written and read back: what a later reading of the session will hold, to the bit
/// (the pose quaternions and degree fields are not exact round trips). The translator plans from
/// this, so a plan made now and one made from the saved session agree exactly.
SessionResults RoundTripSessionResults(const SessionResults& results);

}  // namespace pbd

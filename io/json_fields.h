#pragma once
// Strict JSON field readers shared by the JSON formats in io (glove-export manifest and calibration,
// joint maps). INTERNAL to io: it includes <nlohmann/json.hpp>, which is acceptable only because
// only io/*.cc files include it — never include it from a public header (io/*.h, core, sessions).
//
// Every reader throws pbd::InputError with a one-line message naming the source (a file name) and
// the field's JSON path (`parent.key`, `list[3].key`; the root is "(root)"). Formats:
//   "<source>: field '<path>': expected <what>, got <value>"     (ThrowJsonFieldError)
//   "<source>: missing field '<path>'"                           (RequireJsonField)
//   "<source>: [field '<path>': ]unknown key '<key>', expected one of <a>, <b>, ..."  (CheckJsonKeys)
//   "<source>: invalid JSON: <nlohmann's message>"               (ParseJsonDocument)
// <value> is DescribeJsonValue(value).
//
// (io/recording_json.cc has its own reader on purpose: duplicate-key rejection, byte positions and a
// different message style, "<source>: <path>: expected ..., got number 3".)

#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/hand_model.h"
#include "core/segmentation.h"

namespace pbd {

/// A unit name and the factor that converts a value in it to SI.
using UnitScales = std::vector<std::pair<std::string, double>>;
extern const UnitScales kJsonLengthUnits;  // "m", "cm", "mm", "inch" -> m
extern const UnitScales kJsonAngleUnits;   // "rad", "deg" -> rad
extern const UnitScales kJsonTimeUnits;    // "s", "ms" -> s

/// `value` for a message: its dump(), cut to 37 characters + "..." when longer than 40; an array or
/// object that is larger than 4 items or not flat is summarised ("an array of 7 items", "an object").
std::string DescribeJsonValue(const nlohmann::json& value);

/// Throws InputError "<source>: field '<field>': expected <expected>, got <DescribeJsonValue(got)>".
[[noreturn]] void ThrowJsonFieldError(const std::string& source, const std::string& field,
                                      const std::string& expected, const nlohmann::json& got);

/// Parses `text` (nlohmann's DOM parser: a repeated key keeps its last value). Throws InputError
/// "<source>: invalid JSON: <what>".
nlohmann::json ParseJsonDocument(std::string_view text, const std::string& source);

/// Checks that every key of `object` is in `allowed`; throws InputError
/// "<source>: field '<where>': unknown key '<key>', expected one of <allowed, sorted, ", ">" (without
/// the "field '<where>': " part when `where` is empty, i.e. the root).
void CheckJsonKeys(const nlohmann::json& object, const std::string& source, const std::string& where,
                   const std::set<std::string>& allowed);

/// The path of `key` inside `parent`: "parent.key", or "key" when `parent` is empty (the root).
std::string JoinJsonPath(const std::string& parent, const std::string& key);

/// The member `key` of `object` (at path `parent`). Throws InputError
/// "<source>: missing field '<JoinJsonPath(parent, key)>'".
const nlohmann::json& RequireJsonField(const nlohmann::json& object, const std::string& source,
                                       const std::string& parent, const std::string& key);

/// A finite number. Throws (ThrowJsonFieldError) "expected a number" or "expected a finite number".
double ReadJsonNumber(const nlohmann::json& value, const std::string& source, const std::string& field);

/// A string (may be empty). Throws "expected a string".
std::string ReadJsonString(const nlohmann::json& value, const std::string& source, const std::string& field);

/// A non-empty string. Throws "expected a non-empty string".
std::string ReadJsonNonEmptyString(const nlohmann::json& value, const std::string& source,
                                   const std::string& field);

/// [x, y, z] of finite numbers, unconverted. Throws "expected an array of 3 numbers" (or, for an
/// element, ReadJsonNumber's message naming `field`).
Eigen::Vector3d ReadJsonVector3(const nlohmann::json& value, const std::string& source,
                                const std::string& field);

/// A rotation matrix given as 3 rows of 3 numbers. Throws "expected 3 rows of 3 numbers", or
/// "<source>: field '<field>': expected a rotation (orthonormal, det +1)" when R·Rᵀ differs from I by
/// more than 1e-6 in any entry or det R < 0.
Eigen::Matrix3d ReadJsonRotationMatrix(const nlohmann::json& value, const std::string& source,
                                       const std::string& field);

/// The SI factor of a unit name from `units`. Throws "expected one of \"m\", \"cm\", ..." (the names
/// in `units` order, quoted).
double ReadJsonUnitScale(const nlohmann::json& value, const std::string& source, const std::string& field,
                         const UnitScales& units);

/// "right" or "left". Throws "expected \"right\" or \"left\"".
Handedness ReadJsonHandedness(const nlohmann::json& value, const std::string& source,
                              const std::string& field);

/// Checks the root's "format" is the string `format` and its "version" equals `version`. Throws
/// "<source>: missing field 'format'" (or 'version'), or ThrowJsonFieldError with field 'format'
/// and expected "\"<format>\"" (field 'version', expected "<version>").
void CheckJsonFormatVersion(const nlohmann::json& root, const std::string& source, const std::string& format,
                            int version);

/// A finite number, or null for NaN/inf (how the segmentation and session files write E and margins).
nlohmann::ordered_json WriteJsonNumberOrNull(double value);

/// [i, j, ...] and ["a", "b", ...].
nlohmann::ordered_json WriteJsonInts(const std::vector<int>& values);
nlohmann::ordered_json WriteJsonStrings(const std::vector<std::string>& values);

/// A pose as every written format has it: {"position": [x, y, z], "quaternion": [w, x, y, z]}
/// (unit quaternion with w ≥ 0).
nlohmann::ordered_json WriteJsonPose(const Eigen::Isometry3d& X);
/// {"position": [x, y, z], "rotation": [[r00, r01, r02], [..], [..]]}: the rotation matrix itself
/// (rows), every number with all its digits, so the pose reads back bit-identical
/// (detail::JsonReader::ExactPose).
nlohmann::ordered_json WriteJsonExactPose(const Eigen::Isometry3d& X);

/// [x, y, z].
nlohmann::ordered_json WriteJsonVector3(const Eigen::Vector3d& v);

/// `value` as text like dump(2) (2-space indent, keys in order), except that an array of numbers,
/// strings, booleans or nulls stays on one line ("position": [0.1, 0.2, 0.3]): a long trajectory
/// reads as one line per vector, not one per number. Trailing newline.
std::string DumpJsonReadable(const nlohmann::ordered_json& value);

/// One breakpoint as the segmentation and session files write it: frame, t, kind, subtask,
/// delta_objective, relative_margin, alternative_frame (null when none), low_confidence,
/// stiller_candidate (null when none).
nlohmann::ordered_json WriteBreakpointJson(const Breakpoint& b);

}  // namespace pbd

#include "io/recording.h"

#include <algorithm>
#include <fstream>
#include <regex>

#include "core/error.h"
#include "io/file_util.h"
#include "io/glove_export.h"
#include "io/joint_map.h"
#include "io/landmarks.h"
#include "io/recording_json.h"

namespace pbd {
namespace {

// The value of the first "format" key in the file's first 4 KiB (cheap sniff; the reader then
// validates the whole file).
std::string SniffJsonFormat(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path.string() + ": no such file");
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  static const std::regex kFormat("\"format\"\\s*:\\s*\"([^\"]{0,64})\"");
  std::smatch m;
  if (std::regex_search(head, m, kFormat)) return m[1].str();
  return {};
}

}  // namespace

std::string RecordingFormatName(RecordingFormat format) {
  switch (format) {
    case RecordingFormat::kAuto: return "auto";
    case RecordingFormat::kPbdJson: return "pbd-recording";
    case RecordingFormat::kGloveExport: return "pbd-glove-export";
    case RecordingFormat::kLandmarksCsv: return "landmarks-csv";
    case RecordingFormat::kJointStreamCsv: return "joint-stream-csv";
  }
  return "unknown";
}

RecordingFormat DetectRecordingFormat(const std::filesystem::path& path,
                                      const RecordingLoadOptions& options) {
  if (options.format != RecordingFormat::kAuto) return options.format;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("cannot read " + path.string() + ": no such file");
  }
  const std::string ext = LowerExtension(path);
  if (ext == ".json") {
    const std::string format = SniffJsonFormat(path);
    if (format == "pbd-recording") return RecordingFormat::kPbdJson;
    if (format == "pbd-glove-export") return RecordingFormat::kGloveExport;
    throw InputError(path.string() + ": field 'format': expected \"pbd-recording\" or " +
                     "\"pbd-glove-export\", got " + (format.empty() ? "none" : "\"" + format + "\""));
  }
  if (ext == ".csv") {
    if (options.joint_map) return RecordingFormat::kJointStreamCsv;
    return RecordingFormat::kLandmarksCsv;
  }
  throw InputError(path.string() + ": unknown recording extension '" + ext +
                   "', expected .json (pbd-recording, pbd-glove-export) or .csv (landmarks, or a " +
                   "joint stream with --joint-map)");
}

Demonstration LoadRecording(const std::filesystem::path& path, const RecordingLoadOptions& options) {
  const RecordingFormat format = DetectRecordingFormat(path, options);
  if (format != RecordingFormat::kJointStreamCsv && options.sequence) {
    throw InputError(path.string() + ": --sequence applies only to joint streams read through a joint map");
  }
  switch (format) {
    case RecordingFormat::kPbdJson: return LoadRecordingJson(path);
    case RecordingFormat::kGloveExport: return LoadGloveExport(path);
    case RecordingFormat::kLandmarksCsv: return LoadLandmarkRecording(path);
    case RecordingFormat::kJointStreamCsv: {
      if (!options.joint_map) {
        throw InputError(path.string() + ": a joint stream needs a joint map (--joint-map FILE)");
      }
      JointStreamOptions jopt;
      jopt.sequence = options.sequence;
      return LoadJointStream(path, *options.joint_map, jopt);
    }
    case RecordingFormat::kAuto: break;
  }
  throw InternalError("LoadRecording: unhandled format");
}

}  // namespace pbd

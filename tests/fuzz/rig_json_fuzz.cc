// libFuzzer target: arbitrary bytes into ParseRigJson (docs/stereo.md "Rig file"). An InputError is
// the expected answer to bad input; anything else escaping, a crash or a sanitizer report is a
// finding. An accepted rig must write, and what is written must parse again with the same cameras.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "io/rig_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 65536) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  pbd::RigFile rig;
  try {
    rig = pbd::ParseRigJson(text, "fuzz.rig.json");
  } catch (const pbd::InputError&) {
    return 0;
  }
  try {
    const pbd::RigFile again = pbd::ParseRigJson(pbd::WriteRigJson(rig), "again.rig.json");
    if (again.rig.cameras.size() != rig.rig.cameras.size() || again.calibration.has_value() != rig.calibration.has_value()) {
      __builtin_trap();
    }
  } catch (const pbd::InputError&) {
    __builtin_trap();  // the writer produced something its reader refuses
  }
  return 0;
}

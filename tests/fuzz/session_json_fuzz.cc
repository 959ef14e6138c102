// libFuzzer target: arbitrary bytes into ParseSessionJson and ParseOverridesJson (docs/sessions.md).
// An InputError is the expected answer to bad input; anything else escaping, a crash or a sanitizer
// report is a finding. What the writer makes of an accepted session must parse again (the writer
// and the reader agree; poses pass through quaternions, so the text may differ in the last digit),
// and an accepted overrides file must write back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "io/session_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 65536) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const pbd::Session s = pbd::ParseSessionJson(text, "fuzz.session.json");
    const std::string once = pbd::WriteSessionJson(s);
    try {
      const pbd::Session again = pbd::ParseSessionJson(once, "again.session.json");
      if (again.revision != s.revision || again.results.subtasks.size() != s.results.subtasks.size() ||
          again.results.robots.size() != s.results.robots.size()) {
        __builtin_trap();
      }
    } catch (const pbd::InputError&) {
      __builtin_trap();  // the writer produced something its reader refuses
    }
  } catch (const pbd::InputError&) {
  }
  try {
    const pbd::OverrideEdit e = pbd::ParseOverridesJson(text, "fuzz.overrides.json");
    const std::string once = pbd::WriteOverridesJson(e);
    if (pbd::WriteOverridesJson(pbd::ParseOverridesJson(once, "again.json")) != once) __builtin_trap();
  } catch (const pbd::InputError&) {
  }
  return 0;
}

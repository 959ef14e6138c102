#include "core/session.h"

#include "core/error.h"

namespace pbd {

const char* AcceptanceStateName(AcceptanceState state) {
  switch (state) {
    case AcceptanceState::kPending: return "pending";
    case AcceptanceState::kAccepted: return "accepted";
    case AcceptanceState::kRejected: return "rejected";
  }
  return "pending";
}

AcceptanceState ParseAcceptanceState(const std::string& name, const std::string& source) {
  for (AcceptanceState s : {AcceptanceState::kPending, AcceptanceState::kAccepted, AcceptanceState::kRejected}) {
    if (name == AcceptanceStateName(s)) return s;
  }
  throw InputError(source + ": unknown acceptance state '" + name + "', expected pending, accepted or rejected");
}

const SubtaskOverride* FindSubtaskOverride(const SessionOverrides& overrides, int subtask) {
  for (const SubtaskOverride& o : overrides.subtasks) {
    if (o.subtask == subtask) return &o;
  }
  return nullptr;
}

}  // namespace pbd

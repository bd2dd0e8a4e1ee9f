#include "dsgx/planner/planner.h"

namespace dsgx::planner {

const char* toString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kGoalFound:
      return "goal_found";
    case PlannerStatus::kNoCandidates:
      return "no_candidates";
    case PlannerStatus::kUnreachable:
      return "unreachable";
    case PlannerStatus::kAborted:
      return "aborted";
  }
  return "unknown";
}

}  // namespace dsgx::planner

#include "quadmc/sim/status.hpp"

namespace quadmc {

const char* status_name(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kDiverged:
      return "diverged";
    case Status::kOverturned:
      return "overturned";
    case Status::kSingular:
      return "singular";
    case Status::kNonfinite:
      return "nonfinite";
    case Status::kError:
      return "error";
    case Status::kInvalid:
      return "invalid";
    case Status::kOscillating:
      return "oscillating";
    case Status::kNotRun:
      return "not_run";
  }
  return "unknown";
}

}  // namespace quadmc

#include "ismpc/common/plan.hpp"

#include <cmath>
#include <cstdio>

namespace ismpc {

const char* mode_name(Mode mode) { return mode == Mode::run ? "run" : "walk"; }

const char* side_name(Side side) {
  return side == Side::left ? "left" : side == Side::right ? "right" : "both";
}

Plan::Plan(std::vector<Footstep> steps) : footsteps(std::move(steps)) {
  if (footsteps.empty())
    throw PlanError("a plan needs at least one footstep (the current support)");
  for (std::size_t i = 1; i < footsteps.size(); ++i) {
    const Footstep& prev = footsteps[i - 1];
    const Footstep& cur = footsteps[i];
    if (std::abs(cur.start_s - prev.end_s()) > 1e-9) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "footstep %zu starts at %.6f s but step %zu ends at %.6f s: steps must follow "
                    "each other without gaps",
                    i, cur.start_s, i - 1, prev.end_s());
      throw PlanError(text);
    }
  }
}

}  // namespace ismpc

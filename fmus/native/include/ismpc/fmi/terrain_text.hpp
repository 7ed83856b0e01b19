// Terrain and footstep lists as JSON text, for the FMUs' String parameters: the keys of the
// scenario file's `terrain` and `footsteps` sections (ismpc/fmus/fmi/terrain_codec.py reads
// the same text in Python). An empty text is flat ground at z = 0, or no explicit footsteps.
#pragma once

#include <string>
#include <vector>

#include "ismpc/common/terrain.hpp"
#include "ismpc/planner/explicit.hpp"

namespace ismpc::fmi {

// ConfigError naming the bad entry (terrain.patches[1].x_m ...).
Terrain terrain_from_json(const std::string& text);
std::vector<planner::FootstepSpec> footsteps_from_json(const std::string& text);

}  // namespace ismpc::fmi

#pragma once
// A scenario's `world:` block: which families of the generated world are built and how dense
// (docs/scenarios.md, "world"; docs/world.md).
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sim/world.hpp>

namespace lb {

// Keys absent keep `out`'s values. seed, vegetation {trees, tree_spacing_m, tree_rows,
// row_gap_m, first_row_m, bushes, bush_spacing_m}, catch_fences {enabled, height_m,
// post_spacing_m, pass_probability}, buildings {enabled, pit, pit_wall_height_m},
// marshal_posts {enabled, spacing_m, parked_vehicles}, poles {enabled, spacing_m},
// signs {enabled}, runoff {gravel, grass_band_m}, overpass.
void read_world(const Fields& f, WorldConfig& out);

}  // namespace lb

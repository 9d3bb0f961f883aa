// A scenario's `world` block (docs/scenarios.md, "world").
#include <lb/scenarios/world_yaml.hpp>

namespace lb {
namespace {

// A number read into `out` when present, then checked against [lo, hi].
void number(const Fields& f, const char* key, double& out, double lo, double hi) {
  f.opt(key, out);
  f.check_range(key, out, lo, hi);
}

void integer(const Fields& f, const char* key, int& out, int lo, int hi) {
  f.opt(key, out);
  if (out < lo || out > hi)
    f.fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void read_vegetation(const Fields& f, VegetationConfig& v) {
  f.opt("trees", v.trees).opt("bushes", v.bushes);
  number(f, "tree_spacing_m", v.tree_spacing_m, 2.0, 1000.0);
  integer(f, "tree_rows", v.tree_rows, 0, 8);
  number(f, "row_gap_m", v.row_gap_m, 2.0, 50.0);
  number(f, "first_row_m", v.first_row_m, 0.0, 50.0);
  number(f, "bush_spacing_m", v.bush_spacing_m, 2.0, 1000.0);
  f.finish();
}

void read_fences(const Fields& f, CatchFenceConfig& c) {
  f.opt("enabled", c.enabled);
  number(f, "height_m", c.height_m, 0.5, 10.0);
  number(f, "post_spacing_m", c.post_spacing_m, 1.0, 50.0);
  number(f, "pass_probability", c.pass_probability, 0.0, 1.0);
  f.finish();
}

void read_buildings(const Fields& f, WorldConfig& w) {
  f.opt("enabled", w.buildings_enabled).opt("pit", w.pit.enabled);
  number(f, "pit_wall_height_m", w.pit.wall_height_m, 0.5, 3.0);
  f.finish();
}

void read_marshals(const Fields& f, MarshalConfig& m) {
  f.opt("enabled", m.enabled);
  number(f, "spacing_m", m.spacing_m, 50.0, 10000.0);
  integer(f, "parked_vehicles", m.parked_vehicles, 0, 50);
  f.finish();
}

}  // namespace

void read_world(const Fields& f, WorldConfig& out) {
  f.opt("seed", out.seed);
  if (f.has("vegetation")) read_vegetation(f.child("vegetation"), out.vegetation);
  if (f.has("catch_fences")) read_fences(f.child("catch_fences"), out.catch_fences);
  if (f.has("buildings")) read_buildings(f.child("buildings"), out);
  if (f.has("marshal_posts")) read_marshals(f.child("marshal_posts"), out.marshals);
  if (f.has("poles")) {
    const Fields p = f.child("poles");
    p.opt("enabled", out.poles);
    number(p, "spacing_m", out.pole_spacing_m, 10.0, 1000.0);
    p.finish();
  }
  if (f.has("signs")) {
    const Fields s = f.child("signs");
    s.opt("enabled", out.signs);
    s.finish();
  }
  if (f.has("runoff")) {
    const Fields r = f.child("runoff");
    r.opt("gravel", out.gravel_runoff);
    number(r, "grass_band_m", out.runoff_grass_band_m, 0.0, 50.0);
    r.finish();
  }
  f.opt("overpass", out.overpass);
  f.finish();
}

}  // namespace lb

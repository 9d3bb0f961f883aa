// The dataset YAML (datasets/*.yaml, docs/dataset.md), read through lb::Fields.
#include <lb/dataset/dataset.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/scenarios/lidar_yaml.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <stdexcept>

namespace lb {
namespace {

DatasetSplit read_split(const Fields& f, const Track& track) {
  DatasetSplit s;
  f.req("name", s.name).opt("sections", s.sections).req("scenes", s.scenes).req("seed", s.seed);
  if (s.name != "train" && s.name != "val" && s.name != "test")
    f.fail("name", "expected train, val or test");
  if (s.scenes < 0 || s.scenes > 100000) f.fail("scenes", "expected 0..100000");
  for (const std::string& name : s.sections)
    if (!track.find_section(name)) f.fail("sections", "no section '" + name + "' on the track");
  f.finish();
  return s;
}

void read_headings(const Fields& f, DatasetHeadingMix& m) {
  f.opt("along", m.along).opt("oncoming", m.oncoming).opt("angled", m.angled);
  f.opt("crossing", m.crossing).opt("angled_deg", m.angled_deg);
  f.check_range("along", m.along, 0.0, 1e6);
  f.check_range("oncoming", m.oncoming, 0.0, 1e6);
  f.check_range("angled", m.angled, 0.0, 1e6);
  f.check_range("crossing", m.crossing, 0.0, 1e6);
  if (m.along + m.oncoming + m.angled + m.crossing <= 0.0)
    f.fail("along",
           "expected a positive weight for at least one of along, oncoming, angled, "
           "crossing");
  if (!(m.angled_deg > 0.0 && m.angled_deg < 90.0)) f.fail("angled_deg", "expected 0 < x < 90");
  f.finish();
}

void read_scene(const Fields& f, DatasetConfig& c) {
  f.opt("kinds", c.kinds).opt("min_actors", c.min_actors).opt("max_actors", c.max_actors);
  f.opt("max_ahead_m", c.max_ahead_m).opt("max_behind_m", c.max_behind_m);
  f.opt("min_gap_m", c.min_gap_m).opt("yaw_jitter_deg", c.yaw_jitter_deg);
  f.opt("lateral_jitter_m", c.lateral_jitter_m);
  if (f.has("headings")) read_headings(f.child("headings"), c.headings);
  f.opt("sensor_height_min_m", c.sensor_height_min_m);
  f.opt("sensor_height_max_m", c.sensor_height_max_m);
  f.opt("noise_sigma_min_m", c.noise_sigma_min_m).opt("noise_sigma_max_m", c.noise_sigma_max_m);
  if (c.kinds.empty()) f.fail("kinds", "expected at least one kind");
  for (const std::string& k : c.kinds) {
    try {
      (void)object_class_of_kind(k);
    } catch (const std::invalid_argument&) {
      f.fail("kinds", "unknown kind '" + k +
                          "' (van, car, truck, quadricycle, motorbike, "
                          "pedestrian)");
    }
  }
  if (c.min_actors < 0 || c.min_actors > 32) f.fail("min_actors", "expected 0..32");
  if (c.max_actors < c.min_actors || c.max_actors > 32)
    f.fail("max_actors", "expected min_actors..32");
  f.check_positive("max_ahead_m", c.max_ahead_m);
  f.check_range("max_behind_m", c.max_behind_m, 0.0, 1000.0);
  f.check_range("min_gap_m", c.min_gap_m, 0.0, 10.0);
  f.check_range("yaw_jitter_deg", c.yaw_jitter_deg, 0.0, 180.0);
  f.check_range("lateral_jitter_m", c.lateral_jitter_m, 0.0, 5.0);
  f.check_range("sensor_height_min_m", c.sensor_height_min_m, 0.3, 5.0);
  f.check_range("sensor_height_max_m", c.sensor_height_max_m, c.sensor_height_min_m, 5.0);
  f.check_range("noise_sigma_min_m", c.noise_sigma_min_m, 0.0, 1.0);
  f.check_range("noise_sigma_max_m", c.noise_sigma_max_m, c.noise_sigma_min_m, 1.0);
  f.finish();
}

void read_grid(const Fields& f, FcnnGridConfig& g) {
  f.opt("cells", g.cells).opt("range_m", g.range_m).opt("min_z_m", g.min_z_m);
  f.opt("max_z_m", g.max_z_m).opt("channels", g.channels);
  try {
    lb::validate(g);
  } catch (const std::invalid_argument& e) {
    f.fail("cells", e.what());
  }
  f.finish();
}

void read_camera(const Fields& f, DatasetCameraConfig& c) {
  f.opt("labels_outside_camera", c.labels_outside_camera).opt("write_images", c.write_images);
  f.opt("fully_visible_min", c.fully_visible_min).opt("partly_visible_min", c.partly_visible_min);
  f.opt("visibility_rays", c.visibility_rays);
  f.check_range("partly_visible_min", c.partly_visible_min, 0.0, 1.0);
  f.check_range("fully_visible_min", c.fully_visible_min, c.partly_visible_min, 1.0);
  if (c.visibility_rays < 1 || c.visibility_rays > 200)
    f.fail("visibility_rays", "expected 1..200");
  f.finish();
}

}  // namespace

DatasetConfig load_dataset_config(const std::string& path) {
  DatasetConfig c;
  c.file = path;
  const Fields f(load_yaml_file(path), path);
  f.opt("track", c.track).opt("write_features", c.write_features);
  const Track track = load_track(c.track);
  const YamlNode list = f.node("splits");
  if (!list.is_sequence() || list.size() == 0) f.fail("splits", "expected a non-empty list");
  for (std::size_t i = 0; i < list.size(); ++i)
    c.splits.push_back(
        read_split(Fields(list[i], path, "splits[" + std::to_string(i) + "]"), track));
  for (std::size_t i = 0; i < c.splits.size(); ++i)
    for (std::size_t j = i + 1; j < c.splits.size(); ++j)
      if (c.splits[i].seed == c.splits[j].seed)
        f.fail("splits", "the splits must have different seeds (held-out scenes)");
  if (f.has("scene")) read_scene(f.child("scene"), c);
  if (f.has("lidar")) read_lidar_config(f.child("lidar"), c.lidar);
  if (f.has("grid")) read_grid(f.child("grid"), c.grid);
  if (f.has("camera")) read_camera(f.child("camera"), c.camera);
  f.finish();
  return c;
}

}  // namespace lb

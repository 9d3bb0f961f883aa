// lidarbench dataset --config FILE --out DIR, or --tracking-from RUN... --out DIR
// (docs/dataset.md).
#include "cmd_dataset.hpp"

#include <cstdio>
#include <lb/dataset/dataset.hpp>
#include <memory>
#include <string>
#include <vector>

namespace lb::app {

void add_dataset_command(CLI::App& root) {
  struct Args {
    std::string config, out;
    std::vector<std::string> runs;
    bool quiet = false, no_images = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = root.add_subcommand(
      "dataset",
      "Write a synthetic training set: KITTI object layout, FCNN BEV targets, point labels");
  CLI::Option* config = c->add_option("--config", a->config, "dataset YAML (datasets/*.yaml)");
  c->add_option("--tracking-from", a->runs,
                "Instead: gather these runs' KITTI tracking sequences (outputs.kitti_tracking) "
                "as sequences 0000, 0001, ...")
      ->excludes(config);
  c->add_option("--out", a->out, "output folder (created)")->required();
  c->add_flag("--quiet", a->quiet, "No progress line");
  c->add_flag("--no-images", a->no_images,
              "No image_2/ placeholder PNGs (camera.write_images: false; the KITTI converters "
              "read the image size from them)");
  c->callback([a] {
    if (!a->runs.empty()) {
      const std::size_t n = merge_kitti_tracking(
          std::vector<std::filesystem::path>(a->runs.begin(), a->runs.end()), a->out);
      std::printf("%zu tracking sequences -> %s\n", n, a->out.c_str());
      return;
    }
    if (a->config.empty()) throw CLI::RequiredError("--config or --tracking-from");
    DatasetConfig cfg = load_dataset_config(a->config);
    if (a->no_images) cfg.camera.write_images = false;
    const DatasetSummary s = generate_dataset(cfg, a->out, !a->quiet);
    std::printf(
        "%zu frames (%zu train, %zu val, %zu test), %zu labelled objects (KITTI easy %zu, "
        "moderate %zu, hard %zu), %zu points -> %s\n",
        s.frames, s.train_frames, s.val_frames, s.test_frames, s.labelled_objects, s.difficulty[0],
        s.difficulty[1], s.difficulty[2], s.points, a->out.c_str());
  });
}

}  // namespace lb::app

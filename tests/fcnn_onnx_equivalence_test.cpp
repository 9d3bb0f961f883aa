// tools/train_fcnn.py against the C++ runtime: a few PyTorch training steps on a tiny generated
// dataset, ONNX export, FcnnNet::load, and the same input through both within 1e-4.
// Skips (with a message) when python3 with torch and numpy is not installed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lb/dataset/dataset.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string python() {
  const char* p = std::getenv("LB_PYTHON");
  return p ? p : "/usr/bin/python3";
}

bool have_torch() {
  return std::system((python() + " -c 'import torch, numpy' >/dev/null 2>&1").c_str()) == 0;
}

// Runs a Python script with tools/ on the import path (train_fcnn's functions) from a temp file
// named after the test (ctest runs tests in parallel); its exit code.
int run_python(const std::string& name, const std::string& script) {
  const fs::path py = fs::temp_directory_path() / ("lb_" + name + ".py");
  std::ofstream(py) << "import sys; sys.path.insert(0, '" << LB_SOURCE_DIR << "/tools')\n"
                    << script;
  const int rc = std::system((python() + " " + py.string()).c_str());
  fs::remove(py);
  return rc;
}

// Reads a float32 C-order .npy (NumPy 1.0 header) with its shape.
struct Npy {
  std::vector<int> shape;
  std::vector<float> data;
};
Npy read_npy(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  EXPECT_GE(b.size(), 10u);
  if (b.size() < 10) return {};
  const std::size_t hlen = static_cast<unsigned char>(b[8]) |
                           (static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8);
  const std::string header = b.substr(10, hlen);
  EXPECT_NE(header.find("'<f4'"), std::string::npos) << header;
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos) << header;
  Npy n;
  std::size_t pos = header.find('(') + 1;
  const std::size_t end = header.find(')');
  while (pos < end) {
    const std::size_t comma = std::min(header.find(',', pos), end);
    const std::string tok = header.substr(pos, comma - pos);
    if (tok.find_first_of("0123456789") != std::string::npos) n.shape.push_back(std::stoi(tok));
    pos = comma + 1;
  }
  std::size_t count = 1;
  for (int d : n.shape) count *= static_cast<std::size_t>(d);
  EXPECT_EQ(b.size(), 10 + hlen + count * 4);
  n.data.resize(count);
  if (b.size() >= 10 + hlen + count * 4)
    std::memcpy(n.data.data(), b.data() + 10 + hlen, count * 4);
  return n;
}

}  // namespace

TEST(FcnnOnnxEquivalence, PyTorchExportRunsIdenticallyInOpenCv) {
  if (!have_torch())
    GTEST_SKIP() << python() << " with torch and numpy is not installed "
                 << "(apt-get install python3-torch python3-numpy; LB_PYTHON overrides)";
  const fs::path dir = fs::temp_directory_path() / "lb_fcnn_equivalence_test";
  fs::remove_all(dir);
  lb::DatasetConfig c = lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/tiny.yaml");
  c.splits[0].scenes = 1;
  lb::generate_dataset(c, dir / "data");
  const fs::path onnx = dir / "model.onnx", out = dir / "out.npy";
  const fs::path input = dir / "data" / "features" / "000001.npy";  // the val frame
  const std::string cmd = python() + " " + LB_SOURCE_DIR + "/tools/train_fcnn.py --data " +
                          (dir / "data").string() + " --variant compact --steps 2 --batch 1" +
                          " --crop 64 --threads 2 --seed 3 --flip --offset-weight 2" +
                          " --object-crops 0.5 --onnx " + onnx.string() + " --eval-input " +
                          input.string() + " --eval-output " + out.string() + " > " +
                          (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (dir / "log.txt");
  const Npy in = read_npy(input), want = read_npy(out);
  ASSERT_EQ(in.shape, (std::vector<int>{6, 128, 128}));
  ASSERT_EQ(want.shape, (std::vector<int>{12, 128, 128}));
  lb::FcnnFeatures f;
  f.channels = in.shape[0];
  f.rows = in.shape[1];
  f.cols = in.shape[2];
  f.data = in.data;
  lb::FcnnNet net = lb::FcnnNet::load(onnx.string(), "", lb::FcnnBackend::kOpenCvCpu);
  const lb::FcnnRawOutput got = net.forward(f);
  ASSERT_EQ(got.data.size(), want.data.size());
  double max_diff = 0.0, max_abs = 0.0;
  for (std::size_t i = 0; i < got.data.size(); ++i) {
    max_diff = std::max(max_diff, static_cast<double>(std::abs(got.data[i] - want.data[i])));
    max_abs = std::max(max_abs, static_cast<double>(std::abs(want.data[i])));
  }
  EXPECT_LT(max_diff, 1e-4) << "largest output " << max_abs;
  EXPECT_GT(max_abs, 1e-3);  // not a trivially zero network
  fs::remove_all(dir);
}

// --object-crops: a crop drawn around an object cell holds it, also on the grid's border and
// corners (the far range a uniform crop rarely reaches), and every legal start is drawn.
TEST(FcnnTraining, ObjectCropsHoldTheirCellAndCoverAllStarts) {
  if (!have_torch()) GTEST_SKIP() << python() << " with torch and numpy is not installed";
  const std::string script =
      "import numpy as np, train_fcnn as t\n"
      "rng = np.random.default_rng(5); size, crop = 256, 128\n"
      "for at in (0, 1, 127, 128, 200, 255):\n"
      "    starts = {int(t.crop_origin(rng, at, size, crop)) for _ in range(4000)}\n"
      "    lo, hi = max(0, at - crop + 1), min(at, size - crop)\n"
      "    assert starts == set(range(lo, hi + 1)), (at, min(starts), max(starts))\n"
      "f = np.zeros((2, 6, 64, 64), np.float32); g = np.zeros((2, 8, 64, 64), np.float32)\n"
      "g[:, 0, 63, 0] = 1.0  # one object cell, in a corner\n"
      "cells = [np.flatnonzero(x[0] > 0.5) for x in g]\n"
      "x, y = t.random_crop(rng, f, g, 50, 32, True, cells, 1.0)\n"
      "assert y[:, 0].sum() == 50, y[:, 0].sum()\n";
  EXPECT_EQ(run_python(::testing::UnitTest::GetInstance()->current_test_info()->name(), script), 0)
      << script;
}

// --mmap: crops read through memory maps of the .npy files are the stacked arrays' crops.
TEST(FcnnTraining, MemoryMappedFramesGiveTheSameCrops) {
  if (!have_torch()) GTEST_SKIP() << python() << " with torch and numpy is not installed";
  const std::string script =
      "import numpy as np, os, tempfile, train_fcnn as t\n"
      "d = tempfile.mkdtemp()\n"
      "for sub in ('ImageSets', 'features', 'targets'): os.makedirs(os.path.join(d, sub))\n"
      "r = np.random.default_rng(3)\n"
      "f = r.random((3, 6, 64, 64), dtype=np.float32); g = r.random((3, 8, 64, 64), "
      "dtype=np.float32)\n"
      "names = ['%06d' % i for i in range(3)]\n"
      "open(os.path.join(d, 'ImageSets', 'train.txt'), 'w').write('\\n'.join(names) + '\\n')\n"
      "for i, n in enumerate(names):\n"
      "    np.save(os.path.join(d, 'features', n + '.npy'), f[i])\n"
      "    np.save(os.path.join(d, 'targets', n + '.npy'), g[i])\n"
      "fm, gm = t.load_split(d, 'train', mmap=True)\n"
      "assert isinstance(fm[0], np.memmap) and len(gm) == 3\n"
      "a = t.random_crop(np.random.default_rng(9), fm, gm, 5, 32, True)\n"
      "b = t.random_crop(np.random.default_rng(9), f, g, 5, 32, True)\n"
      "assert all(np.array_equal(x.numpy(), y.numpy()) for x, y in zip(a, b))\n";
  EXPECT_EQ(run_python(::testing::UnitTest::GetInstance()->current_test_info()->name(), script), 0)
      << script;
}

// --widen-from: the full-width network built from a compact one computes the same function
// (Net2WiderNet), while the two copies of a widened channel have different weights.
TEST(FcnnTraining, WidenedFullNetworkComputesTheCompactOne) {
  if (!have_torch()) GTEST_SKIP() << python() << " with torch and numpy is not installed";
  const std::string script =
      "import numpy as np, torch, train_fcnn as t\n"
      "torch.manual_seed(4); compact = t.Fcnn('compact', 6).eval()\n"
      "full = t.widen_to_full(compact, np.random.default_rng(4)).eval()\n"
      "assert full.enc['conv2'].out_channels == 64 and full.deconv0.out_channels == 12\n"
      "x = torch.rand(1, 6, 96, 64)\n"
      "with torch.no_grad(): a, b = compact(x), full(x)\n"
      "err = float((a - b).abs().max()); big = float(a.abs().max())\n"
      "assert big > 1e-3 and err < 1e-4 * max(1.0, big), (err, big)\n"
      "w = full.refine['deconv2_1'].weight  # [out 64, in 128]: copies of input 0 are 0 and 32\n"
      "assert not torch.allclose(w[:, 0], w[:, 32])\n"
      "c = compact.refine['deconv2_1'].weight  # [out 32, in 64]\n"
      "assert torch.allclose(w[:, 0] + w[:, 32], c[:, 0].repeat(2, 1, 1))\n";
  EXPECT_EQ(run_python(::testing::UnitTest::GetInstance()->current_test_info()->name(), script), 0)
      << script;
}

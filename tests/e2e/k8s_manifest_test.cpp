// The Kubernetes Indexed Job manifest (tools/k8s/sweep-job.yaml) checked offline against the
// Kubernetes API schema by tools/k8s/validate.mjs (kubernetes-models for types, enums and
// required fields; @kubernetes/client-node's generated attribute maps for unknown fields): the
// shipped manifest passes, a misspelt field and a value outside an enum fail, naming the path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../test_util.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = LB_SOURCE_DIR;
const std::string kManifest = kSrc + "/tools/k8s/sweep-job.yaml";

lb_test::Captured validate(const std::string& file) {
  return lb_test::capture("node " + kSrc + "/tools/k8s/validate.mjs " + file + " 2>&1");
}

// The shipped manifest with `from` replaced by `to` (once), in a temporary file.
std::string variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = lb_test::slurp(kManifest);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path f = fs::temp_directory_path() / ("lb_k8s_" + std::to_string(getpid()) + name);
  std::ofstream(f) << text;
  return f.string();
}

bool ready() {
  return std::system("command -v node >/dev/null 2>&1") == 0 &&
         fs::exists(kSrc + "/tools/k8s/node_modules/kubernetes-models");
}

}  // namespace

TEST(K8sManifest, TheShippedIndexedJobPassesTheSchema) {
  if (!ready())
    GTEST_SKIP() << "node or tools/k8s/node_modules missing: ./lidarbench test installs them";
  const lb_test::Captured r = validate(kManifest);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("(Job/lidarbench-sweep): valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(Job/lidarbench-sweep-merge): valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(PersistentVolumeClaim/lidarbench-sweeps): valid"), std::string::npos)
      << r.out;
}

TEST(K8sManifest, AMisspeltFieldOrABadEnumFails) {
  if (!ready())
    GTEST_SKIP() << "node or tools/k8s/node_modules missing: ./lidarbench test installs them";
  const std::string misspelt = variant("a.yaml", "parallelism:", "parallelizm:");
  lb_test::Captured r = validate(misspelt);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("document 2 (Job/lidarbench-sweep): .spec.parallelizm: unknown field of "
                       "JobSpec (did you mean 'parallelism'?)"),
            std::string::npos)
      << r.out;
  const std::string nested = variant("b.yaml", "mountPath:", "mountPth:");
  r = validate(nested);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(".spec.template.spec.containers[0].volumeMounts[0].mountPth: unknown field"),
            std::string::npos)
      << r.out;
  const std::string bad_enum =
      variant("c.yaml", "completionMode: Indexed", "completionMode: Indexd");
  r = validate(bad_enum);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(".spec.completionMode: must be equal to one of the allowed values"),
            std::string::npos)
      << r.out;
  for (const std::string& f : {misspelt, nested, bad_enum}) fs::remove(f);
}

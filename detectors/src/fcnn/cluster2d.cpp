// Apollo's Cluster2D (modules/perception/lidar/lib/segmentation/cnnseg/cluster2d.h):
// every object cell points (by the network's centre offset) at another cell; following the
// pointers ends at a centre (a cell on a cycle); 4-adjacent centres are united; each union-find
// component is one obstacle.
#include <algorithm>
#include <cmath>
#include <lb/detectors/fcnn_cluster.hpp>
#include <numeric>

namespace lb {
namespace {

struct Graph {
  int rows = 0, cols = 0;
  std::vector<char> is_object, is_center, traversed;  // traversed: 0 no, 1 done, 2 on the path
  const FcnnMaps* maps = nullptr;
  double cells_per_m = 1.0;
  std::vector<int> parent;  // union-find
  std::vector<int> rank;
};

int find_root(Graph& g, int x) {
  while (g.parent[x] != x) {
    g.parent[x] = g.parent[g.parent[x]];  // path halving
    x = g.parent[x];
  }
  return x;
}

void unite(Graph& g, int a, int b) {
  a = find_root(g, a);
  b = find_root(g, b);
  if (a == b) return;
  if (g.rank[a] < g.rank[b]) std::swap(a, b);
  g.parent[b] = a;
  if (g.rank[a] == g.rank[b]) ++g.rank[a];
}

// Rounds a cell coordinate plus an offset [m] and clamps it onto the grid: pointers that run off
// the grid end on its border (Apollo does the same); a non-finite offset points nowhere else.
int clamped(int at, float offset_m, double cells_per_m, int size) {
  const double v = std::round(at + offset_m * cells_per_m);
  if (!std::isfinite(v)) return at;
  return static_cast<int>(std::clamp(v, 0.0, size - 1.0));
}

// The cell that cell i points at; computed on demand, as only walked cells need it.
int center_of(const Graph& g, int i) {
  const int r = i / g.cols, c = i % g.cols;
  return clamped(r, g.maps->at(kChOffsetRow, r, c), g.cells_per_m, g.rows) * g.cols +
         clamped(c, g.maps->at(kChOffsetCol, r, c), g.cells_per_m, g.cols);
}

// Apollo's Traverse(): walk the pointers from x; a walk that meets its own path has found a
// cycle, whose cells are centres. Every cell on the path joins the set of where the walk ended.
void traverse(Graph& g, int x) {
  std::vector<int> path;
  while (!g.traversed[x]) {
    path.push_back(x);
    g.traversed[x] = 2;
    x = center_of(g, x);
  }
  if (g.traversed[x] == 2) {
    for (int i = static_cast<int>(path.size()) - 1; i >= 0 && path[i] != x; --i)
      g.is_center[path[i]] = 1;
    g.is_center[x] = 1;
  }
  const int root = g.parent[x];
  for (const int y : path) {
    g.traversed[y] = 1;
    g.parent[y] = root;
  }
}

Graph build_graph(const FcnnMaps& maps, const std::vector<int>& point_cell, double cells_per_m,
                  const Cluster2DConfig& config) {
  Graph g;
  g.rows = maps.rows;
  g.cols = maps.cols;
  const int n = g.rows * g.cols;
  g.is_object.assign(n, 0);
  g.is_center.assign(n, 0);
  g.traversed.assign(n, 0);
  g.maps = &maps;
  g.cells_per_m = cells_per_m;
  g.parent.resize(n);
  g.rank.assign(n, 0);
  std::iota(g.parent.begin(), g.parent.end(), 0);
  std::vector<int> count(n, 0);
  for (const int c : point_cell)
    if (c >= 0 && c < n) ++count[c];
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const int i = r * g.cols + c;
      g.is_object[i] = (config.use_all_grids || count[i] > 0) &&
                       maps.at(kChObjectness, r, c) >= config.objectness_thresh;
    }
  }
  return g;
}

// Per-component means (Apollo's Filter and Classify), the heading vote and the centre vote.
void summarise(FcnnCluster& obs, const FcnnMaps& maps, double cells_per_m) {
  double sum_cos = 0, sum_sin = 0, sum_w = 0, sum_row = 0, sum_col = 0;
  for (const int cell : obs.cells) {
    const int r = cell / maps.cols, c = cell % maps.cols;
    const double w = maps.at(kChObjectness, r, c);
    sum_w += w;
    sum_row += w * (r + maps.at(kChOffsetRow, r, c) * cells_per_m);
    sum_col += w * (c + maps.at(kChOffsetCol, r, c) * cells_per_m);
    obs.score += maps.at(kChConfidence, r, c);
    obs.height_m += maps.at(kChHeight, r, c);
    for (int k = 0; k < kFcnnClasses; ++k) obs.class_probs[k] += maps.at(kChClass + k, r, c);
    sum_cos += maps.at(kChHeadingCos, r, c);
    sum_sin += maps.at(kChHeadingSin, r, c);
  }
  const double n = static_cast<double>(obs.cells.size());
  obs.score /= n;
  obs.height_m /= n;
  for (double& p : obs.class_probs) p /= n;
  const auto best = std::max_element(obs.class_probs.begin(), obs.class_probs.end());
  obs.cls = static_cast<ObjectClass>(best - obs.class_probs.begin());
  obs.yaw_rad = 0.5 * std::atan2(sum_sin, sum_cos);
  obs.centre_row = sum_w > 0 ? sum_row / sum_w : obs.cells.front() / maps.cols;
  obs.centre_col = sum_w > 0 ? sum_col / sum_w : obs.cells.front() % maps.cols;
}

}  // namespace

std::vector<FcnnCluster> cluster2d(const FcnnMaps& maps, const std::vector<int>& point_cell,
                                   const std::vector<LidarPoint>& points, double cells_per_m,
                                   const Cluster2DConfig& config) {
  Graph g = build_graph(maps, point_cell, cells_per_m, config);
  const int n = g.rows * g.cols;
  for (int i = 0; i < n; ++i)
    if (g.is_object[i] && !g.traversed[i]) traverse(g, i);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const int i = r * g.cols + c;
      if (!g.is_center[i]) continue;
      if (r + 1 < g.rows && g.is_center[i + g.cols]) unite(g, i, i + g.cols);
      if (c + 1 < g.cols && g.is_center[i + 1]) unite(g, i, i + 1);
    }
  }
  std::vector<int> component(n, -1), root_id(n, -1);
  std::vector<FcnnCluster> all;
  for (int i = 0; i < n; ++i) {
    if (!g.is_object[i]) continue;
    const int root = find_root(g, i);
    if (root_id[root] < 0) {
      root_id[root] = static_cast<int>(all.size());
      all.emplace_back();
    }
    component[i] = root_id[root];
    all[root_id[root]].cells.push_back(i);
  }
  for (FcnnCluster& obs : all) summarise(obs, maps, cells_per_m);
  for (std::size_t p = 0; p < points.size() && p < point_cell.size(); ++p) {
    const int cell = point_cell[p];
    if (cell < 0 || component[cell] < 0) continue;
    FcnnCluster& obs = all[component[cell]];
    if (config.height_thresh_m < 0 || points[p].z <= obs.height_m + config.height_thresh_m)
      obs.point_indices.push_back(static_cast<std::uint32_t>(p));
  }
  std::vector<FcnnCluster> kept;
  for (FcnnCluster& obs : all) {
    if (obs.score >= config.confidence_thresh &&
        static_cast<int>(obs.point_indices.size()) >= config.min_points)
      kept.push_back(std::move(obs));
  }
  return kept;
}

}  // namespace lb

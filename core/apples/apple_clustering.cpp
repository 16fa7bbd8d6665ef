// The only translation unit of the apple pipeline that includes PCL (its
// templates compile slowly; keep them here).
#include "apples/apple_clustering.h"

#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "framework/errors.h"

namespace orchard::apples {

const ParamBindings<ClusteringParams>& ClusteringParams::bindings() {
  const ClusteringParams c;
  static const auto bindings = ParamBindings<ClusteringParams>()
      .add(&ClusteringParams::tolerance, ParamSpec::real("d_th", "d_th - cluster tolerance", c.tolerance, 0.0005, 0.05, 0.0005, "m",
                      "Euclidean clustering: points closer than d_th join a cluster (paper: 3 mm)."))
      .add(&ClusteringParams::minSize, ParamSpec::integer("min_cluster", "Minimum cluster size", c.minSize, 1, 1000000, "points",
                         "Smaller clusters are dropped as noise (paper: 165 points)."))
      .add(&ClusteringParams::method, ParamSpec::choice("cluster_method", "Clustering implementation", {"auto", "kdtree"}, 0,
                        "auto: search the image grid of organized clouds with known intrinsics (same "
                        "clusters as the kd-tree, faster); kdtree: pcl::EuclideanClusterExtraction."));
  return bindings;
}

namespace {

void sortClusters(std::vector<IndexList>& clusters) {
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  // Largest first; ties by first index so the order is the same on every run.
  std::sort(clusters.begin(), clusters.end(), [](const IndexList& a, const IndexList& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  // Joins root `ra` with b's set; returns the joined set's root. (The
  // clusters do not depend on which root survives; the caller keeps its own
  // point's root and saves a find per pair.)
  std::uint32_t link(std::uint32_t ra, std::uint32_t b) {
    b = find(b);
    if (ra == b) return ra;
    parent[std::max(ra, b)] = std::min(ra, b);
    return std::min(ra, b);
  }
};

}  // namespace

std::vector<IndexList> euclideanClustersKdTree(const PointCloud& cloud, const IndexList& indices,
                                               const ClusteringParams& p) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  xyz->reserve(indices.size());
  for (std::uint32_t i : indices) {
    const auto& q = cloud.points[i];
    xyz->push_back({q.x(), q.y(), q.z()});
  }
  std::vector<IndexList> out;
  if (xyz->empty()) return out;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(xyz);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(p.tolerance);
  ec.setMinClusterSize(p.minSize);
  ec.setMaxClusterSize(p.maxSize);
  ec.setSearchMethod(tree);
  ec.setInputCloud(xyz);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  for (const auto& c : found) {
    IndexList list;
    list.reserve(c.indices.size());
    for (int k : c.indices) list.push_back(indices[static_cast<std::size_t>(k)]);
    out.push_back(std::move(list));
  }
  sortClusters(out);
  return out;
}

std::vector<IndexList> euclideanClustersGrid(const PointCloud& cloud, const IndexList& indices,
                                             const ClusteringParams& p, const CameraIntrinsics& k,
                                             const CancelToken& cancel) {
  if (!cloud.isOrganized() || static_cast<int>(cloud.width) != k.width || static_cast<int>(cloud.height) != k.height)
    throw Error("grid clustering needs an organized cloud of the intrinsics' size");
  const int w = k.width, h = k.height;
  // slot[pixel] = position in `indices` + 1 (0: not in P_r).
  std::vector<std::uint32_t> slot(static_cast<std::size_t>(w) * h, 0);
  for (std::size_t s = 0; s < indices.size(); ++s) slot[indices[s]] = static_cast<std::uint32_t>(s + 1);
  UnionFind uf(indices.size());
  std::vector<std::uint32_t> near(static_cast<std::size_t>(w));  // one window row's near neighbours
  const float d = static_cast<float>(p.tolerance), d2 = d * d;
  const double fx = k.fx, fy = k.fy;
  for (std::size_t s = 0; s < indices.size(); ++s) {
    if ((s & 0xFFFF) == 0) cancel.check();
    const std::uint32_t i = indices[s];
    const Eigen::Vector3f& q = cloud.points[i];
    const int u = static_cast<int>(i % static_cast<std::uint32_t>(w)), v = static_cast<int>(i / static_cast<std::uint32_t>(w));
    const double zNear = q.z() - p.tolerance;
    // Pixel offsets are whole numbers, so the floor of the bound suffices (+0.1 px
    // for intrinsics estimated from a cloud to 0.05 px, see estimateIntrinsics). Points
    // within d_th of the camera have no bound: search the whole image then.
    // sqrt(1 + a^2) <= 1 + a^2 / 2: a window at least as wide as the exact
    // bound's (a wider one tests more pairs and finds the same), for two
    // divisions and no square root a point.
    int ru = w, rv = h;
    if (zNear > 0) {
      const double iz = 1.0 / q.z(), a = q.x() * iz, b = q.y() * iz, reach = p.tolerance / zNear;
      ru = static_cast<int>(std::min<double>(w, std::floor(fx * reach * (1 + 0.5 * a * a) + 0.1)));
      rv = static_cast<int>(std::min<double>(h, std::floor(fy * reach * (1 + 0.5 * b * b) + 0.1)));
    }
    // Forward half-window only: a pair behind p is found from the other point,
    // whose own bound covers p.
    // The window's neighbours are collected without a branch and united
    // after: whether a neighbour is near is a coin toss on real depth (on
    // the GRAP frames, 30 % of the points in a window), and a mispredicted
    // branch per pixel was most of this stage's time. The same pairs are
    // joined as when testing each in turn, so the same clusters come out.
    const int vEnd = std::min(h - 1, v + rv);
    std::uint32_t root = uf.find(static_cast<std::uint32_t>(s));
    for (int vv = v; vv <= vEnd; ++vv) {
      const int uStart = vv == v ? u + 1 : std::max(0, u - ru);
      const int uEnd = std::min(w - 1, u + ru);
      const std::uint32_t* row = slot.data() + static_cast<std::size_t>(vv) * w;
      const Eigen::Vector3f* pts = cloud.points.data() + static_cast<std::size_t>(vv) * w;
      std::size_t n = 0;
      for (int uu = uStart; uu <= uEnd; ++uu) {
        const float dx = pts[uu].x() - q.x(), dy = pts[uu].y() - q.y(), dz = pts[uu].z() - q.z();
        near[n] = row[uu];
        n += (row[uu] != 0) & (dx * dx + dy * dy + dz * dz < d2);  // NaN: false
      }
      for (std::size_t j = 0; j < n; ++j) root = uf.link(root, near[j] - 1);
    }
  }
  // Sizes first: only the clusters kept get a list (most roots on real
  // depth are rim fragments of a few points).
  std::vector<std::uint32_t> rootOf(indices.size()), size(indices.size(), 0);
  for (std::size_t s = 0; s < indices.size(); ++s) ++size[rootOf[s] = uf.find(static_cast<std::uint32_t>(s))];
  std::vector<std::uint32_t> listOf(indices.size(), UINT32_MAX);
  std::vector<IndexList> out;
  for (std::size_t s = 0; s < indices.size(); ++s) {
    const std::uint32_t r = rootOf[s];
    if (static_cast<int>(size[r]) < p.minSize || static_cast<int>(size[r]) > p.maxSize) continue;
    if (listOf[r] == UINT32_MAX) {
      listOf[r] = static_cast<std::uint32_t>(out.size());
      out.emplace_back().reserve(size[r]);
    }
    out[listOf[r]].push_back(indices[s]);
  }
  sortClusters(out);
  return out;
}

std::vector<IndexList> euclideanClusters(const PointCloud& cloud, const IndexList& indices,
                                         const ClusteringParams& p, const CameraIntrinsics* grid,
                                         const CancelToken& cancel) {
  const bool useGrid = p.method == ClusterMethod::Grid ||
                       (p.method == ClusterMethod::Auto && grid && cloud.isOrganized() &&
                        static_cast<int>(cloud.width) == grid->width && static_cast<int>(cloud.height) == grid->height);
  if (useGrid) {
    if (!grid) throw Error("grid clustering needs the frame's intrinsics");
    return euclideanClustersGrid(cloud, indices, p, *grid, cancel);
  }
  cancel.check();
  return euclideanClustersKdTree(cloud, indices, p);
}

}  // namespace orchard::apples

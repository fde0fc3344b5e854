// nanoflann builder: a k-d tree over the particles plus periodic images of those within
// the cutoff of a periodic edge, queried by radius. Independent of the cell list (used as
// its oracle in tests) and ready for polydisperse radii.
#include <algorithm>
#include <numeric>

#include <nanoflann.hpp>

#include "shaker/neighbor/neighbor_list.hpp"
#include "shaker/neighbor/pair_density.hpp"
#include "shaker/util/parallel.hpp"

namespace shaker {

namespace {

struct ImageCloud {
  std::vector<double> x, y;
  std::vector<std::uint32_t> owner;  // particle each point is an image of

  std::size_t kdtree_get_point_count() const { return x.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return dim == 0 ? x[i] : y[i]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }

  void add(double px, double py, std::uint32_t i) {
    x.push_back(px);
    y.push_back(py);
    owner.push_back(i);
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, ImageCloud>,
                                                 ImageCloud, 2, std::uint32_t>;

ImageCloud images(const Particles& p, const Box& box, double cutoff) {
  ImageCloud cloud;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const double shifts_x[3] = {0, p.x[i] < cutoff ? box.lx : 0, p.x[i] > box.lx - cutoff ? -box.lx : 0};
    const double shifts_y[3] = {0, box.periodic_y && p.y[i] < cutoff ? box.ly : 0,
                                box.periodic_y && p.y[i] > box.ly - cutoff ? -box.ly : 0};
    for (int a = 0; a < 3; ++a) {
      if (a > 0 && shifts_x[a] == 0) continue;
      for (int b = 0; b < 3; ++b) {
        if (b > 0 && shifts_y[b] == 0) continue;
        cloud.add(p.x[i] + shifts_x[a], p.y[i] + shifts_y[b], i);
      }
    }
  }
  return cloud;
}

}  // namespace

void build_kd_tree_list(const Particles& p, const Box& box, double cutoff, NeighborList& out, EntryCounts* counts) {
  const ImageCloud cloud = images(p, box, cutoff);
  Tree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  const std::size_t n = p.size();
  std::vector<std::vector<std::uint32_t>> rows(n);
  const double r2 = cutoff * cutoff;  // L2_Simple_Adaptor works in squared distances
  const double inner2 = counts ? counts->inner * counts->inner : 0;
  const double middle2 = counts ? counts->middle * counts->middle : 0;
  std::vector<std::uint64_t> within_inner(counts ? n : 0, 0), within_middle(counts ? n : 0, 0);
  for_each_block(n, [&](std::size_t b, std::size_t e) {
    std::vector<std::pair<std::uint32_t, double>> found;
    for (std::size_t i = b; i < e; ++i) {
      const double q[2] = {p.x[i], p.y[i]};
      tree.radiusSearch(q, r2, found, nanoflann::SearchParams(0, 0, false));
      for (const auto& [k, d2] : found)
        if (cloud.owner[k] != i) {
          rows[i].push_back(cloud.owner[k]);
          if (counts) {
            within_inner[i] += d2 < inner2;
            within_middle[i] += d2 < middle2;
          }
        }
      std::sort(rows[i].begin(), rows[i].end());
    }
  });
  if (counts) {
    counts->within_inner = std::accumulate(within_inner.begin(), within_inner.end(), std::uint64_t{0});
    counts->within_middle = std::accumulate(within_middle.begin(), within_middle.end(), std::uint64_t{0});
    counts->pair_density = pair_density(p.x, p.y, box, cutoff);
  }

  out.cutoff = cutoff;
  out.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] = out.offsets[i] + rows[i].size();
  out.neighbors.resize(out.offsets[n]);
  for (std::size_t i = 0; i < n; ++i) std::copy(rows[i].begin(), rows[i].end(), out.neighbors.begin() + out.offsets[i]);
}

}  // namespace shaker

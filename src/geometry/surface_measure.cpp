#include "shapeprint/geometry/surface_measure.h"

#include <open3d/geometry/KDTreeFlann.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "../util/huge_page_allocator.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

/// Disjoint sets with path halving. The representative of a set is its smallest member, so the
/// partition, not the order of the unions, decides the result.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

/// One piece of what the measure is built from: where it sits, the area it carries (0 for a bare
/// vertex), and the sums of area x quadrature position and area x unit normal over that area.
/// Kept together, so a triangle's corner updates one cache line, not three.
struct Element {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double weight = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();

  void add_area(double w, const Eigen::Vector3d& at, const Eigen::Vector3d& normal) {
    weight += w;
    moment += w * at;
    normal_sum += w * normal;
  }
  void absorb(const Element& other) {
    weight += other.weight;
    moment += other.moment;
    normal_sum += other.normal_sum;
  }
};

/// What the measure is built from: cloud points, mesh vertices (each carrying a third of the area
/// of its small triangles) and the points of split triangles. Elements are connected by `links`
/// (mesh edges, near cloud points) and within `groups` (the corners and points of one split
/// triangle, all mutually connected).
struct Elements {
  std::vector<Element, HugePageAllocator<Element>> items;
  std::vector<std::pair<int, int>, HugePageAllocator<std::pair<int, int>>> links;
  std::vector<int> group_offsets{0};
  std::vector<int> group_members;

  int add(const Eigen::Vector3d& p, double w, const Eigen::Vector3d& n) {
    items.push_back(Element{p});
    items.back().add_area(w, p, n);
    return static_cast<int>(items.size()) - 1;
  }
};

constexpr int kPrefetchAhead = 16;  // triangles

Elements mesh_elements(const Surface& surface, double spacing) {
  Elements e;
  const int nv = static_cast<int>(surface.vertices.size());
  e.items.resize(nv);
  for (int v = 0; v < nv; ++v) e.items[v].position = surface.vertices[v];
  e.links.reserve(3 * surface.triangles.size());
  const int nt = static_cast<int>(surface.triangles.size());
  for (int t = 0; t < nt; ++t) {
    // A fine mesh's corners lie far apart in memory: ask for those of a triangle further on now,
    // so their cache misses overlap with this triangle's work.
    if (t + kPrefetchAhead < nt)
      for (int k = 0; k < 3; ++k) {
        const int v = surface.triangles[t + kPrefetchAhead][k];
        __builtin_prefetch(&surface.vertices[v]);
        __builtin_prefetch(&e.items[v], 1);
      }
    const Eigen::Vector3i& tri = surface.triangles[t];
    const Eigen::Vector3d &a = surface.vertices[tri[0]], &b = surface.vertices[tri[1]],
                          &c = surface.vertices[tri[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 0)) continue;
    const Eigen::Vector3d normal = cross.normalized();
    const double size = std::sqrt(area) / spacing;
    if (size < 0.5) {
      // Each corner takes the third of the triangle nearest to it (its barycentric dual cell,
      // whose centroid is (22 a + 7 b + 7 c) / 36).
      for (int k = 0; k < 3; ++k) {
        const int v = tri[k];
        const Eigen::Vector3d& p = surface.vertices[v];
        const Eigen::Vector3d& q = surface.vertices[tri[(k + 1) % 3]];
        const Eigen::Vector3d& r = surface.vertices[tri[(k + 2) % 3]];
        e.items[v].add_area(area / 3, (22 * p + 7 * q + 7 * r) / 36, normal);
        e.links.emplace_back(v, tri[(k + 1) % 3]);
      }
      continue;
    }
    // Sub-triangle centroids of the k x k split, in barycentric steps of 1/(3k): the upright
    // sub-triangles have (i, j) with i + j <= k - 1, the inverted ones i + j <= k - 2. The rule
    // is symmetric in the corners, so it does not depend on vertex order.
    const int k = std::max(1, static_cast<int>(std::lround(size)));
    const double weight = area / (static_cast<double>(k) * k);
    for (int m = 0; m < 3; ++m) e.group_members.push_back(tri[m]);
    auto emit = [&](double u, double v) {
      e.group_members.push_back(e.add(a + u * (b - a) + v * (c - a), weight, normal));
    };
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        emit((3 * i + 1) / (3.0 * k), (3 * j + 1) / (3.0 * k));
        if (i + j < k - 1) emit((3 * i + 2) / (3.0 * k), (3 * j + 2) / (3.0 * k));
      }
    e.group_offsets.push_back(static_cast<int>(e.group_members.size()));
  }
  return e;
}

/// Cloud points, each standing for 1 / (local density), the density estimated with the kernel
/// 1 - d^2/L^2 over the disc of radius L = the link length (its integral over the plane is
/// pi L^2 / 2): a smooth kernel avoids the lattice error a plain count has on range grids.
Elements cloud_elements(const Surface& surface, const SurfaceMeasureOptions& options,
                        double& link_length) {
  const std::vector<Eigen::Vector3d>& points = surface.vertices;
  const int n = static_cast<int>(points.size());
  link_length = options.cloud_link_factor * median_neighbour_distance(points);
  if (!(link_length > 0)) throw InputError(surface.name, "most points of the cloud coincide");
  const PointGrid grid(points, link_length);
  std::vector<double> kernel_sum(n);
  std::vector<std::vector<int>> near(n);
  tbb::parallel_for(0, n, [&](int i) {
    double sum = 0;
    grid.visit_ball(points[i], link_length, [&](int j, double d2) {
      sum += std::max(0.0, 1.0 - d2 / (link_length * link_length));
      if (j > i) near[i].push_back(j);
    });
    kernel_sum[i] = std::max(sum, 1.0);
  });
  Elements e;
  for (int i = 0; i < n; ++i) {
    e.add(points[i], 0.5 * M_PI * link_length * link_length / kernel_sum[i], surface.normals[i]);
    for (int j : near[i]) e.links.emplace_back(i, j);
  }
  return e;
}

/// Principal axes (rows) and area centroid of the elements: the frame the cells are laid out in.
/// Axis signs and order do not matter: cells of side s at multiples of s map onto themselves.
Eigen::Matrix3d principal_axes(const Elements& e, Eigen::Vector3d& centroid, double& area) {
  area = 0;
  centroid = Eigen::Vector3d::Zero();
  for (const Element& x : e.items) area += x.weight, centroid += x.moment;
  centroid /= area;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Element& x : e.items) {
    if (!(x.weight > 0)) continue;
    const Eigen::Vector3d d = x.moment / x.weight - centroid;
    scatter += x.weight * d * d.transpose();
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().transpose();
}

std::uint64_t pack_cell(const Eigen::Array3d& q) {
  constexpr double kLimit = 1 << 20;
  if ((q.abs() >= kLimit).any())
    throw std::invalid_argument(
        "quadrature spacing too small for the surface (more than 2^20 points along an axis)");
  const Eigen::Array3i c = q.floor().cast<int>() + (1 << 20);
  return (static_cast<std::uint64_t>(c.x()) << 42) | (static_cast<std::uint64_t>(c.y()) << 21) |
         static_cast<std::uint64_t>(c.z());
}

/// Unites the elements that are connected and share a cell: linked ones, and with `groups` also
/// the members of a group.
void unite_within_cells(const Elements& e, const std::vector<std::uint64_t>& cell, bool groups,
                        DisjointSets& sets) {
  for (const auto& [a, b] : e.links)
    if (cell[a] == cell[b]) sets.unite(a, b);
  if (!groups) return;
  std::vector<std::pair<std::uint64_t, int>> members;
  for (std::size_t g = 0; g + 1 < e.group_offsets.size(); ++g) {
    members.clear();
    for (int k = e.group_offsets[g]; k < e.group_offsets[g + 1]; ++k)
      members.emplace_back(cell[e.group_members[k]], e.group_members[k]);
    std::sort(members.begin(), members.end());
    for (std::size_t k = 1; k < members.size(); ++k)
      if (members[k].first == members[k - 1].first)
        sets.unite(members[k].second, members[k - 1].second);
  }
}

/// The unit tangent at point i towards `target`, or none (zero) when the target lies within
/// `reach` of the point's normal line; zero at a fold without a normal.
Eigen::Vector3d tangent_within(const SurfaceMeasure& measure, int i, const Eigen::Vector3d& target,
                               double reach) {
  const Eigen::Vector3d& n = measure.normals[i];
  Eigen::Vector3d t = target - measure.points[i];
  t -= t.dot(n) * n;
  return t.norm() > reach ? t.normalized() : Eigen::Vector3d::Zero();
}

/// AnchorRule::Plain: towards the local centroid, any perpendicular on a flat spot.
Eigen::Vector3d tangent_towards(const SurfaceMeasure& measure, int i,
                                const Eigen::Vector3d& local_centroid) {
  const Eigen::Vector3d& n = measure.normals[i];
  if (n.isZero()) return n;
  const Eigen::Vector3d t = tangent_within(measure, i, local_centroid, 1e-9 * measure.key_quantum);
  return t.isZero() ? n.unitOrthogonal() : t;
}

/// AnchorRule::Stable: towards the nearest of the anchors `index` that lies at least half a
/// quantum off the point's normal line (the second at the anchor itself), else any perpendicular.
Eigen::Vector3d tangent_towards(const SurfaceMeasure& measure, int i,
                                const Eigen::MatrixXd& anchors, const std::vector<int>& index,
                                int found) {
  const Eigen::Vector3d& n = measure.normals[i];
  if (n.isZero()) return n;
  for (int k = 0; k < found; ++k) {
    const Eigen::Vector3d t =
        tangent_within(measure, i, anchors.col(index[k]), 0.5 * measure.key_quantum);
    if (!t.isZero()) return t;
  }
  return n.unitOrthogonal();
}

/// Keys, phases and tangents from each point's distances r1 <= r2 to its two nearest *anchors*:
/// key = hash of floor(r1 / q) and floor(r2 / q), phase = frac((r1 + sqrt(2) r2) / q), with q
/// the key quantum, and the tangent towards the nearest anchor. Anchors are the points where the
/// bulge s = |x - local centroid within R| is largest within R (R = 4 q), a property of the surface
/// near them alone, so neither rigid motion nor reordering changes the keys, and an edit changes
/// keys only near it. A surface without anchors (a plane, a sphere) falls back to its area
/// centroid as the only anchor.
///
/// A copy re-saved at 6 significant digits moves every coordinate by up to ~1e-5 of the
/// diagonal, and each of these choices must survive that (docs/accuracy.md, "Invariance at file
/// precision"): the local centroid weighs its points by a kernel that falls smoothly to zero at R,
/// so a point crossing the rim does not shift it; an anchor must beat every other point within R
/// by a margin well above that rounding, so the many equal bulges of a CAD lattice make no
/// anchor instead of one chosen by rounding; and the tangent points to an anchor, a
/// direction rounding cannot turn, where the direction to the local centroid (often nearly under
/// the point) could. AnchorRule::Plain keeps algorithm 3's choices instead: a hard ball, a margin
/// of 1e-9 R and the tangent towards the local centroid.
void assign_keys(SurfaceMeasure& measure, AnchorRule rule) {
  const std::vector<Eigen::Vector3d>& positions = measure.points;
  const int n = measure.num_points();
  const double radius = 4 * measure.key_quantum;
  const bool stable = rule == AnchorRule::Stable;
  std::vector<double> bulge(n);
  std::vector<Eigen::Vector3d> local_centroids(n);
  tbb::parallel_for(0, n, [&](int i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0;
    measure.grid.visit_ball(positions[i], radius, [&](int j, double d2) {
      const double fall = stable ? 1 - d2 / (radius * radius) : 1.0;
      const double w = measure.weights[j] * fall * fall;
      sum += w * positions[j], weight += w;
    });
    local_centroids[i] = weight > 0 ? Eigen::Vector3d(sum / weight) : positions[i];
    bulge[i] = (positions[i] - local_centroids[i]).norm();
  });
  std::vector<char> is_anchor(n, 0);
  tbb::parallel_for(0, n, [&](int i) {
    // Two points whose bulges differ by less than the margin are both not anchors, whatever the
    // order or the rounding of the file: a strict comparison would pick one by rounding.
    const double margin = (stable ? 1e-3 : 1e-9) * radius;
    bool top = bulge[i] > margin;
    auto beaten_within = [&](double r) {
      measure.grid.visit_ball(positions[i], r, [&](int j, double) {
        if (j != i && bulge[j] > bulge[i] - margin) top = false;
      });
    };
    // Most points are beaten by a close neighbour: a small ball first spares them the large one.
    beaten_within(radius / 4);
    if (top) beaten_within(radius);
    is_anchor[i] = top;
  });
  Eigen::MatrixXd anchors(3, std::count(is_anchor.begin(), is_anchor.end(), 1));
  for (int i = 0, k = 0; i < n; ++i)
    if (is_anchor[i]) anchors.col(k++) = positions[i];
  if (anchors.cols() == 0) anchors = measure.centroid;
  const open3d::geometry::KDTreeFlann anchor_tree(anchors);

  measure.keys.resize(n);
  measure.phases.resize(n);
  measure.tangents.resize(n);
  tbb::parallel_for(0, n, [&](int i) {
    // The distances to the two nearest anchors: the second tells apart the points at one
    // distance from the first, so few points share a key (and with it their generator).
    std::vector<int> index(2);
    std::vector<double> d2(2);
    const int found = anchor_tree.SearchKNN(positions[i], 2, index, d2);
    const double r1 = std::sqrt(d2[0]) / measure.key_quantum;
    const double r2 = found > 1 ? std::sqrt(d2[1]) / measure.key_quantum : 0.0;
    const double phase = r1 + std::numbers::sqrt2 * r2;  // no lattice of points shares it
    measure.phases[i] = phase - std::floor(phase);
    measure.keys[i] =
        hash_combine(mix64(static_cast<std::uint64_t>(r1)), static_cast<std::uint64_t>(r2));
    measure.tangents[i] = stable ? tangent_towards(measure, i, anchors, index, found)
                                 : tangent_towards(measure, i, local_centroids[i]);
  });
}

/// Merges the elements into quadrature points (one per connected piece of a fine cell) and groups
/// those into patches (connected pieces of a coarse cell), with the patch graph and balls.
void aggregate(const Elements& e, double spacing, int cells_per_patch, SurfaceMeasure& measure) {
  const int n = static_cast<int>(e.items.size());
  Eigen::Vector3d centroid;
  const Eigen::Matrix3d axes = principal_axes(e, centroid, measure.area);
  measure.centroid = centroid;
  std::vector<std::uint64_t> fine(n), coarse(n);
  tbb::parallel_for(0, n, [&](int i) {
    const Eigen::Array3d q = (axes * (e.items[i].position - centroid)).array() / spacing;
    fine[i] = pack_cell(q);
    coarse[i] = pack_cell((q / cells_per_patch).floor());
  });
  DisjointSets fine_sets(n), coarse_sets(n);
  // The points of split triangles stay as they are: then a coarse mesh's quadrature depends on
  // its triangles alone, not on where the cells fall, and an edit elsewhere cannot move them.
  unite_within_cells(e, fine, false, fine_sets);
  unite_within_cells(e, coarse, true, coarse_sets);

  // Patches: the coarse sets, numbered by representative.
  std::vector<int> patch_of_root(n, -1);
  std::vector<int> element_patch(n);
  int patches = 0;
  for (int i = 0; i < n; ++i) {
    const int root = coarse_sets.find(i);
    if (patch_of_root[root] < 0) patch_of_root[root] = patches++;
    element_patch[i] = patch_of_root[root];
  }
  // Points: the fine sets that carry area, summed.
  std::vector<int> point_of_root(n, -1);
  std::vector<Element> sums;
  std::vector<int> point_patch;
  for (int i = 0; i < n; ++i) {
    if (!(e.items[i].weight > 0)) continue;
    const int root = fine_sets.find(i);
    if (point_of_root[root] < 0) {
      point_of_root[root] = static_cast<int>(sums.size());
      sums.emplace_back();
      point_patch.push_back(element_patch[i]);
    }
    sums[point_of_root[root]].absorb(e.items[i]);
  }
  // Points in patch order.
  const int np = static_cast<int>(sums.size());
  measure.patch_points.assign(patches + 1, 0);
  for (int p : point_patch) ++measure.patch_points[p + 1];
  std::partial_sum(measure.patch_points.begin(), measure.patch_points.end(),
                   measure.patch_points.begin());
  std::vector<int> next(measure.patch_points.begin(), measure.patch_points.end() - 1);
  measure.points.resize(np);
  measure.normals.resize(np);
  measure.weights.resize(np);
  measure.patch.resize(np);
  for (int p = 0; p < np; ++p) {
    const int slot = next[point_patch[p]]++;
    measure.points[slot] = sums[p].moment / sums[p].weight;
    const double length = sums[p].normal_sum.norm();
    // Opposite sides of a fold inside one cell cancel: such a point has no normal.
    measure.normals[slot] =
        length > 0 ? Eigen::Vector3d(sums[p].normal_sum / length) : Eigen::Vector3d::Zero();
    measure.weights[slot] = sums[p].weight;
    measure.patch[slot] = point_patch[p];
  }

  // Patch balls: centred at the patch's area centroid (its elements' mean when it has no area),
  // wide enough for every point and element of the patch.
  measure.patch_centres.assign(patches, Eigen::Vector3d::Zero());
  measure.patch_radii.assign(patches, 0.0);
  std::vector<double> patch_weight(patches, 0.0);
  std::vector<int> patch_elements(patches, 0);
  std::vector<Eigen::Vector3d> element_mean(patches, Eigen::Vector3d::Zero());
  for (int p = 0; p < np; ++p) {
    measure.patch_centres[measure.patch[p]] += measure.weights[p] * measure.points[p];
    patch_weight[measure.patch[p]] += measure.weights[p];
  }
  for (int i = 0; i < n; ++i)
    element_mean[element_patch[i]] += e.items[i].position, ++patch_elements[element_patch[i]];
  for (int q = 0; q < patches; ++q)
    measure.patch_centres[q] = patch_weight[q] > 0
                                   ? Eigen::Vector3d(measure.patch_centres[q] / patch_weight[q])
                                   : Eigen::Vector3d(element_mean[q] / patch_elements[q]);
  auto widen = [&](int q, const Eigen::Vector3d& x) {
    measure.patch_radii[q] =
        std::max(measure.patch_radii[q], (x - measure.patch_centres[q]).norm());
  };
  for (int p = 0; p < np; ++p) widen(measure.patch[p], measure.points[p]);
  for (int i = 0; i < n; ++i) widen(element_patch[i], e.items[i].position);

  // Patch graph: patches holding two connected elements touch.
  std::vector<std::pair<int, int>> touching;
  auto touch = [&](int a, int b) {
    if (a != b) touching.emplace_back(a, b), touching.emplace_back(b, a);
  };
  for (const auto& [a, b] : e.links) touch(element_patch[a], element_patch[b]);
  std::vector<int> group_patches;
  for (std::size_t g = 0; g + 1 < e.group_offsets.size(); ++g) {
    group_patches.clear();
    for (int k = e.group_offsets[g]; k < e.group_offsets[g + 1]; ++k)
      group_patches.push_back(element_patch[e.group_members[k]]);
    std::sort(group_patches.begin(), group_patches.end());
    group_patches.erase(std::unique(group_patches.begin(), group_patches.end()),
                        group_patches.end());
    for (std::size_t a = 0; a < group_patches.size(); ++a)
      for (std::size_t b = a + 1; b < group_patches.size(); ++b)
        touch(group_patches[a], group_patches[b]);
  }
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
  measure.patch_offsets.assign(patches + 1, 0);
  for (const auto& t : touching) ++measure.patch_offsets[t.first + 1];
  std::partial_sum(measure.patch_offsets.begin(), measure.patch_offsets.end(),
                   measure.patch_offsets.begin());
  measure.patch_adjacency.resize(touching.size());
  for (std::size_t k = 0; k < touching.size(); ++k) measure.patch_adjacency[k] = touching[k].second;
}

}  // namespace

SurfaceMeasure build_surface_measure(const Surface& surface, const SurfaceMeasureOptions& options,
                                     AnchorRule anchors) {
  if (!(options.spacing > 0)) throw std::invalid_argument("quadrature spacing must be positive");
  SurfaceMeasure measure;
  measure.key_quantum = options.spacing;
  const int cells_per_patch =
      options.patch_size > 0
          ? std::max(1, static_cast<int>(std::lround(options.patch_size / options.spacing)))
          : 6;
  double link_length = 0;
  const Elements elements = surface.is_point_cloud() ? cloud_elements(surface, options, link_length)
                                                     : mesh_elements(surface, options.spacing);
  aggregate(elements, options.spacing, cells_per_patch, measure);
  // The projection kernel spans a few quadrature points (and a cloud's link length).
  measure.smoothing_radius = std::max(2.0 * options.spacing, link_length);
  measure.grid = PointGrid(measure.points, measure.smoothing_radius);
  assign_keys(measure, anchors);
  return measure;
}

}  // namespace shapeprint

#include "engine/geometry/sphere_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"
#include "engine/geometry/mesh_distance.h"

namespace automoma::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The merged geometry split into connected components, each with its own
// distance tree and inside test.
struct Solid {
  std::vector<TriangleMesh> parts;
  std::vector<MeshDistance> distance;
  std::vector<bool> closed;
  std::vector<double> area;
  Eigen::AlignedBox3d box;
  VolumeProperties props;
};

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

std::vector<TriangleMesh> SplitComponents(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  // Weld identical positions so that split vertices (per-face normals) join.
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.vertices(a, k) != mesh.vertices(b, k))
        return mesh.vertices(a, k) < mesh.vertices(b, k);
    }
    return false;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 1; i < nv; ++i) {
    if (!less(order[i - 1], order[i])) parent[Find(parent, order[i])] = Find(parent, order[i - 1]);
  }
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const int a = Find(parent, mesh.triangles(t, 0));
    parent[Find(parent, mesh.triangles(t, 1))] = a;
    parent[Find(parent, mesh.triangles(t, 2))] = a;
  }
  std::vector<int> component_of_root(nv, -1);
  std::vector<std::vector<int>> triangles_of;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const int root = Find(parent, mesh.triangles(t, 0));
    if (component_of_root[root] < 0) {
      component_of_root[root] = static_cast<int>(triangles_of.size());
      triangles_of.emplace_back();
    }
    triangles_of[component_of_root[root]].push_back(t);
  }
  std::vector<TriangleMesh> parts;
  std::vector<int> remap(nv, -1);
  for (const std::vector<int>& tris : triangles_of) {
    TriangleMesh part;
    std::vector<int> used;
    for (int t : tris) {
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles(t, k);
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(used.size());
          used.push_back(v);
        }
      }
    }
    part.vertices.resize(static_cast<Eigen::Index>(used.size()), 3);
    for (size_t i = 0; i < used.size(); ++i) part.vertices.row(i) = mesh.vertices.row(used[i]);
    part.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
    for (size_t i = 0; i < tris.size(); ++i) {
      for (int k = 0; k < 3; ++k) part.triangles(i, k) = remap[mesh.triangles(tris[i], k)];
    }
    for (int v : used) remap[v] = -1;
    parts.push_back(std::move(part));
  }
  return parts;
}

absl::StatusOr<Solid> MakeSolid(const TriangleMesh& mesh) {
  if (mesh.empty()) return absl::InvalidArgumentError("sphere fit needs a non-empty mesh");
  Solid solid;
  solid.parts = SplitComponents(mesh);
  for (const TriangleMesh& part : solid.parts) {
    AUTOMOMA_ASSIGN_OR_RETURN(MeshDistance d, MeshDistance::Create(part));
    solid.distance.push_back(std::move(d));
    solid.closed.push_back(IsClosed(part));
    solid.area.push_back(SurfaceArea(part));
  }
  solid.box = BoundingBox(mesh);
  solid.props = ComputeVolumeProperties(mesh);
  return solid;
}

// Depth of Q in the solid: max over the parts containing Q of the distance
// to that part's surface; −inf if no part contains Q.
double Depth(const Solid& solid, const Eigen::Vector3d& q) {
  double depth = -kInf;
  for (size_t k = 0; k < solid.parts.size(); ++k) {
    if (IsInside(solid.parts[k], q)) depth = std::max(depth, solid.distance[k].Distance(q));
  }
  return depth;
}

// Signed distance to the union of the parts (negative inside).
double SignedDistance(const Solid& solid, const Eigen::Vector3d& q) {
  const double depth = Depth(solid, q);
  if (depth > -kInf) return -depth;
  double d = kInf;
  for (const MeshDistance& md : solid.distance) d = std::min(d, md.Distance(q));
  return d;
}

// Area-uniform samples of the solid's outer surface: each part gets its
// share of the count; samples inside another part (internal faces of
// overlapping pieces) are dropped.
struct Samples {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<int> part;
};

Samples SampleOuterSurface(const Solid& solid, int count, std::uint64_t seed) {
  Samples out;
  const double total = std::accumulate(solid.area.begin(), solid.area.end(), 0.0);
  if (!(total > 0.0)) return out;
  for (size_t k = 0; k < solid.parts.size(); ++k) {
    const int n = static_cast<int>(std::lround(count * solid.area[k] / total));
    const SurfaceSamples s = SampleSurface(solid.parts[k], n, seed + 7919 * k);
    for (int i = 0; i < s.points.rows(); ++i) {
      const Eigen::Vector3d p = s.points.row(i).transpose();
      bool internal = false;
      for (size_t j = 0; j < solid.parts.size() && !internal; ++j) {
        internal = j != k && IsInside(solid.parts[j], p);
      }
      if (internal) continue;
      out.points.push_back(p);
      out.normals.push_back(s.normals.row(i).transpose());
      out.part.push_back(static_cast<int>(k));
    }
  }
  return out;
}

// Radius of the largest ball inside `part` that touches P (outward normal
// n) — the shrinking-ball medial axis construction (Ma, Bae, Choi, Yoon 2012).
double ShrinkingBall(const MeshDistance& part, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                     double r0) {
  double r = r0;
  for (int it = 0; it < 40; ++it) {
    const Eigen::Vector3d c = p - r * n;
    const MeshDistance::Closest q = part.FindClosest(c);
    if (q.distance >= r * (1.0 - 1e-6)) break;  // ball empty: done
    const Eigen::Vector3d pq = p - q.p_MoC_M;
    const double denom = 2.0 * n.dot(pq);
    if (pq.squaredNorm() < 1e-18 || denom <= 1e-15) break;
    const double next = pq.squaredNorm() / denom;
    if (!(next < r)) break;
    r = next;
  }
  return r;
}

// Samples bucketed in a uniform grid for ball queries.
class SampleGrid {
 public:
  SampleGrid(const std::vector<Eigen::Vector3d>& points, double cell)
      : points_(points), cell_(cell) {
    lo_ = Eigen::Vector3d::Constant(kInf);
    Eigen::Vector3d hi = -lo_;
    for (const auto& p : points) {
      lo_ = lo_.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (int a = 0; a < 3; ++a)
      dims_[a] = std::max(1, static_cast<int>((hi[a] - lo_[a]) / cell) + 1);
    std::vector<std::pair<std::int64_t, int>> keyed(points.size());
    for (size_t i = 0; i < points.size(); ++i)
      keyed[i] = {Key(Cell(points[i])), static_cast<int>(i)};
    std::sort(keyed.begin(), keyed.end());
    start_.assign(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2] + 1, 0);
    order_.resize(points.size());
    for (size_t i = 0; i < keyed.size(); ++i) {
      order_[i] = keyed[i].second;
      ++start_[keyed[i].first + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
  }

  // An upper bound on the number of samples within `radius` of c: the
  // samples in the cells the ball's bounding cube meets. O(cells).
  int CountUpperBound(const Eigen::Vector3d& c, double radius) const {
    const Eigen::Vector3i a = Cell(c - Eigen::Vector3d::Constant(radius));
    const Eigen::Vector3i b = Cell(c + Eigen::Vector3d::Constant(radius));
    int count = 0;
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const std::int64_t row = Key({0, y, z});
        count += start_[row + b.x() + 1] - start_[row + a.x()];
      }
    return count;
  }

  // Calls fn(index) for every sample within `radius` of c.
  template <typename Fn>
  void ForEachWithin(const Eigen::Vector3d& c, double radius, Fn&& fn) const {
    const Eigen::Vector3i a = Cell(c - Eigen::Vector3d::Constant(radius));
    const Eigen::Vector3i b = Cell(c + Eigen::Vector3d::Constant(radius));
    const double r2 = radius * radius;
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) {
          const std::int64_t key = Key({x, y, z});
          for (int s = start_[key]; s < start_[key + 1]; ++s) {
            if ((points_[order_[s]] - c).squaredNorm() <= r2) fn(order_[s]);
          }
        }
  }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) {
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - lo_[a]) / cell_)), 0, dims_[a] - 1);
    }
    return c;
  }
  std::int64_t Key(const Eigen::Vector3i& c) const {
    return c.x() + std::int64_t{dims_[0]} * (c.y() + std::int64_t{dims_[1]} * c.z());
  }
  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  Eigen::Vector3d lo_;
  int dims_[3];
  std::vector<int> start_;
  std::vector<int> order_;
};

struct Candidate {
  Eigen::Vector3d centre;
  double radius;
};

// Interior lattice points with their sphere radius (depth + overshoot).
std::vector<Candidate> LatticeCandidates(const Solid& solid, const SphereFitOptions& o) {
  const Eigen::Vector3d extent = solid.box.sizes();
  // Fine enough to resolve walls about as thin as the buffer, at most
  // ~2·10^6 lattice points.
  double spacing = std::clamp(extent.maxCoeff() / std::max(4, o.lattice_divisions),
                              0.25 * o.collision_buffer, o.collision_buffer);
  const double volume = (extent.array() + spacing).prod();
  spacing = std::max(spacing, std::cbrt(volume / 2e6));
  Lattice lattice;
  lattice.spacing = spacing;
  for (int a = 0; a < 3; ++a) {
    lattice.dims[a] = std::max(1, static_cast<int>(std::floor(extent[a] / spacing)) + 1);
    // Centre the lattice in the box.
    lattice.origin[a] = solid.box.min()[a] + 0.5 * (extent[a] - (lattice.dims[a] - 1) * spacing);
  }
  std::vector<std::uint8_t> inside(lattice.size(), 0);
  for (size_t k = 0; k < solid.parts.size(); ++k) {
    if (solid.closed[k]) {
      MarkInsideLattice(solid.parts[k], lattice, inside);
    } else {
      const Eigen::AlignedBox3d box = BoundingBox(solid.parts[k]);
      for (int z = 0; z < lattice.dims.z(); ++z)
        for (int y = 0; y < lattice.dims.y(); ++y)
          for (int x = 0; x < lattice.dims.x(); ++x) {
            const Eigen::Vector3d p = lattice.origin + spacing * Eigen::Vector3d(x, y, z);
            const std::int64_t idx =
                x + std::int64_t{lattice.dims.x()} * (y + std::int64_t{lattice.dims.y()} * z);
            if (!inside[idx] && box.contains(p) && IsInside(solid.parts[k], p)) inside[idx] = 1;
          }
    }
  }
  std::vector<Candidate> out;
  for (int z = 0; z < lattice.dims.z(); ++z)
    for (int y = 0; y < lattice.dims.y(); ++y)
      for (int x = 0; x < lattice.dims.x(); ++x) {
        const std::int64_t idx =
            x + std::int64_t{lattice.dims.x()} * (y + std::int64_t{lattice.dims.y()} * z);
        if (!inside[idx]) continue;
        const Eigen::Vector3d p = lattice.origin + spacing * Eigen::Vector3d(x, y, z);
        double depth = -kInf;
        if (solid.parts.size() == 1) {
          depth = solid.distance[0].Distance(p);
        } else {
          depth = Depth(solid, p);
        }
        const double r = depth + o.overshoot;
        if (r >= o.min_radius) out.push_back({p, r});
      }
  return out;
}

std::vector<Candidate> MedialCandidates(const Solid& solid, const Samples& samples,
                                        const SphereFitOptions& o) {
  std::vector<Candidate> out;
  const double r0 = 0.5 * solid.box.sizes().norm();
  // At most ~8000 medial candidates: every stride-th sample.
  const size_t stride = std::max<size_t>(1, samples.points.size() / 8000);
  for (size_t i = 0; i < samples.points.size(); i += stride) {
    const Eigen::Vector3d& p = samples.points[i];
    const Eigen::Vector3d& n = samples.normals[i];
    const double r = ShrinkingBall(solid.distance[samples.part[i]], p, n, r0);
    const Eigen::Vector3d c = p - r * n;
    const double depth = solid.parts.size() == 1 && solid.closed[0]
                             ? (IsInside(solid.parts[0], c) ? solid.distance[0].Distance(c) : -kInf)
                             : Depth(solid, c);
    const double radius = depth + o.overshoot;
    if (radius >= o.min_radius) out.push_back({c, radius});
  }
  return out;
}

// Greedy set cover of the samples by the candidates' buffered balls.
// Spheres already in `chosen` count as cover; new ones are appended.
void GreedyCover(const std::vector<Candidate>& candidates,
                 const std::vector<Eigen::Vector3d>& samples, const SphereFitOptions& o,
                 std::vector<Sphere>* chosen) {
  const double b = o.collision_buffer;
  const double cell = std::max(2.0 * b, 1e-4);
  std::vector<char> covered(samples.size(), 0);
  size_t num_covered = 0;
  for (size_t p = 0; p < samples.size(); ++p) {
    for (const Sphere& c : *chosen) {
      if ((samples[p] - c.p_LoC_L).norm() - c.radius <= b) {
        covered[p] = 1;
        ++num_covered;
        break;
      }
    }
  }
  // The grid holds only the samples still uncovered when it was built; it
  // is rebuilt whenever half of them have been covered since, so that the
  // many small-gain queries of the tail stay cheap.
  std::vector<Eigen::Vector3d> live;
  std::vector<int> live_index;
  std::optional<SampleGrid> grid;
  auto rebuild = [&] {
    live.clear();
    live_index.clear();
    for (size_t p = 0; p < samples.size(); ++p) {
      if (!covered[p]) {
        live.push_back(samples[p]);
        live_index.push_back(static_cast<int>(p));
      }
    }
    grid.emplace(live, cell);
  };
  rebuild();
  // Lazy greedy: a candidate's gain never grows, so stale heap entries are
  // upper bounds and exact gains are computed only when popped. Max-heap on
  // (gain, radius, −index) for a deterministic tie-break.
  auto gain_of = [&](int i) {
    int gain = 0;
    grid->ForEachWithin(candidates[i].centre, candidates[i].radius + b,
                        [&](int s) { gain += covered[live_index[s]] == 0; });
    return gain;
  };
  using Entry = std::tuple<int, double, int>;
  std::priority_queue<Entry> heap;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const int bound = grid->CountUpperBound(candidates[i].centre, candidates[i].radius + b);
    if (bound > 0) heap.emplace(bound, candidates[i].radius, -static_cast<int>(i));
  }
  const auto target = static_cast<size_t>(std::ceil(o.fit_coverage * samples.size()));
  std::vector<Sphere>& out = *chosen;
  while (!heap.empty() && num_covered < target && static_cast<int>(out.size()) < o.max_spheres) {
    auto [gain, radius, neg] = heap.top();
    heap.pop();
    const int i = -neg;
    const int actual = gain_of(i);
    if (actual == 0) continue;
    if (actual < gain) {
      heap.emplace(actual, radius, neg);
      continue;
    }
    grid->ForEachWithin(candidates[i].centre, candidates[i].radius + b, [&](int s) {
      if (!covered[live_index[s]]) {
        covered[live_index[s]] = 1;
        ++num_covered;
      }
    });
    out.push_back({candidates[i].centre, candidates[i].radius});
    if (2 * (samples.size() - num_covered) < live.size()) rebuild();
  }
}

double CoveredFraction(const std::vector<Sphere>& spheres,
                       const std::vector<Eigen::Vector3d>& samples, double b) {
  if (samples.empty()) return 0.0;
  int covered = 0;
  for (const Eigen::Vector3d& p : samples) {
    for (const Sphere& s : spheres) {
      if ((p - s.p_LoC_L).norm() - s.radius <= b) {
        ++covered;
        break;
      }
    }
  }
  return static_cast<double>(covered) / samples.size();
}

// k-means of the interior lattice points, k grown (doubling, then bisection)
// until the fitting coverage is met.
std::vector<Sphere> KMeansFit(const Solid& solid, const std::vector<Candidate>& lattice,
                              const std::vector<Eigen::Vector3d>& samples,
                              const SphereFitOptions& o) {
  auto run = [&](int k) {
    Rng rng(o.seed);
    std::vector<Eigen::Vector3d> centres;
    // k-means++ seeding.
    std::vector<double> d2(lattice.size(), kInf);
    centres.push_back(lattice[rng.Next() % lattice.size()].centre);
    while (static_cast<int>(centres.size()) < k) {
      double total = 0.0;
      for (size_t i = 0; i < lattice.size(); ++i) {
        d2[i] = std::min(d2[i], (lattice[i].centre - centres.back()).squaredNorm());
        total += d2[i];
      }
      if (!(total > 0.0)) break;
      double u = rng.Uniform(0.0, total);
      size_t pick = 0;
      for (; pick + 1 < lattice.size() && u > d2[pick]; ++pick) u -= d2[pick];
      centres.push_back(lattice[pick].centre);
    }
    std::vector<int> label(lattice.size(), 0);
    for (int it = 0; it < 25; ++it) {
      for (size_t i = 0; i < lattice.size(); ++i) {
        double best = kInf;
        for (size_t j = 0; j < centres.size(); ++j) {
          const double d = (lattice[i].centre - centres[j]).squaredNorm();
          if (d < best) {
            best = d;
            label[i] = static_cast<int>(j);
          }
        }
      }
      std::vector<Eigen::Vector3d> sum(centres.size(), Eigen::Vector3d::Zero());
      std::vector<int> count(centres.size(), 0);
      for (size_t i = 0; i < lattice.size(); ++i) {
        sum[label[i]] += lattice[i].centre;
        ++count[label[i]];
      }
      for (size_t j = 0; j < centres.size(); ++j) {
        if (count[j] > 0) centres[j] = sum[j] / count[j];
      }
    }
    std::vector<Sphere> spheres;
    for (size_t j = 0; j < centres.size(); ++j) {
      // A centroid outside the solid snaps to its deepest member.
      double depth = Depth(solid, centres[j]);
      Eigen::Vector3d c = centres[j];
      if (!(depth + o.overshoot >= o.min_radius)) {
        double best = -kInf;
        for (size_t i = 0; i < lattice.size(); ++i) {
          if (label[i] == static_cast<int>(j) && lattice[i].radius > best) {
            best = lattice[i].radius;
            c = lattice[i].centre;
          }
        }
        depth = best - o.overshoot;
      }
      if (depth + o.overshoot >= o.min_radius) spheres.push_back({c, depth + o.overshoot});
    }
    return spheres;
  };
  int lo = 0, hi = 1;
  std::vector<Sphere> best = run(1);
  while (CoveredFraction(best, samples, o.collision_buffer) < o.fit_coverage &&
         hi < o.max_spheres) {
    lo = hi;
    hi = std::min(2 * hi, o.max_spheres);
    best = run(hi);
  }
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    std::vector<Sphere> s = run(mid);
    if (CoveredFraction(s, samples, o.collision_buffer) >= o.fit_coverage) {
      hi = mid;
      best = std::move(s);
    } else {
      lo = mid;
    }
  }
  return best;
}

// Centroid of the union of the spheres' volumes, on a lattice of ~64 points
// across the longest extent.
Eigen::Vector3d UnionCentroid(const std::vector<Sphere>& spheres) {
  Eigen::AlignedBox3d box;
  for (const Sphere& s : spheres) {
    box.extend(s.p_LoC_L - Eigen::Vector3d::Constant(s.radius));
    box.extend(s.p_LoC_L + Eigen::Vector3d::Constant(s.radius));
  }
  const double step = box.sizes().maxCoeff() / 64.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::int64_t count = 0;
  for (double z = box.min().z() + step / 2; z < box.max().z(); z += step)
    for (double y = box.min().y() + step / 2; y < box.max().y(); y += step)
      for (double x = box.min().x() + step / 2; x < box.max().x(); x += step) {
        const Eigen::Vector3d p(x, y, z);
        for (const Sphere& s : spheres) {
          if ((p - s.p_LoC_L).squaredNorm() <= s.radius * s.radius) {
            sum += p;
            ++count;
            break;
          }
        }
      }
  return count > 0 ? Eigen::Vector3d(sum / count) : box.center();
}

int SampleCount(double area, double b, int lo, int hi) {
  // ~16 samples per b² of area: spacing b/4, so that covering the samples
  // covers the surface between them.
  const double n = 16.0 * area / (b * b);
  return static_cast<int>(std::clamp(n, static_cast<double>(lo), static_cast<double>(hi)));
}

SphereFitReport Evaluate(const Solid& solid, const std::vector<Sphere>& spheres, double b,
                         int num_samples, std::uint64_t seed) {
  SphereFitReport report;
  report.num_spheres = static_cast<int>(spheres.size());
  const Samples samples = SampleOuterSurface(solid, num_samples, seed);
  report.num_eval_samples = static_cast<int>(samples.points.size());
  if (samples.points.empty()) return report;
  // Mark covered samples sphere by sphere, then the gap of the rest.
  const SampleGrid grid(samples.points, std::max(2.0 * b, 1e-4));
  std::vector<char> covered(samples.points.size(), 0);
  for (const Sphere& s : spheres) {
    grid.ForEachWithin(s.p_LoC_L, s.radius + b, [&](int i) { covered[i] = 1; });
  }
  int num_covered = 0;
  double max_gap = -kInf;
  for (size_t i = 0; i < samples.points.size(); ++i) {
    if (covered[i]) {
      ++num_covered;
      continue;
    }
    double gap = kInf;
    for (const Sphere& s : spheres)
      gap = std::min(gap, (samples.points[i] - s.p_LoC_L).norm() - s.radius);
    max_gap = std::max(max_gap, gap);
  }
  if (num_covered == static_cast<int>(samples.points.size())) {
    // Every sample covered: the largest gap is still of interest (≤ b).
    for (size_t i = 0; i < samples.points.size(); i += 1) {
      double gap = kInf;
      for (const Sphere& s : spheres)
        gap = std::min(gap, (samples.points[i] - s.p_LoC_L).norm() - s.radius);
      max_gap = std::max(max_gap, gap);
    }
  }
  report.coverage = static_cast<double>(num_covered) / samples.points.size();
  report.max_gap = max_gap;
  double overshoot = -kInf;
  for (const Sphere& s : spheres) {
    overshoot = std::max(overshoot, s.radius + SignedDistance(solid, s.p_LoC_L));
  }
  report.overshoot = spheres.empty() ? 0.0 : overshoot;
  return report;
}

}  // namespace

absl::StatusOr<SphereFit> FitSpheres(const TriangleMesh& mesh_L, const SphereFitOptions& o) {
  if (!(o.collision_buffer > 0.0)) {
    return absl::InvalidArgumentError("sphere fit: collision_buffer must be positive");
  }
  if (!(o.overshoot > -o.collision_buffer) || !(o.overshoot < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("sphere fit: need -collision_buffer < overshoot, got overshoot ", o.overshoot,
                     ", buffer ", o.collision_buffer));
  }
  if (o.max_spheres < 1 || !(o.min_radius > 0.0) ||
      !(o.fit_coverage > 0.0 && o.fit_coverage <= 1.0)) {
    return absl::InvalidArgumentError(
        "sphere fit: need max_spheres >= 1, min_radius > 0, 0 < fit_coverage <= 1");
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const Solid solid, MakeSolid(mesh_L));
  const double area = std::accumulate(solid.area.begin(), solid.area.end(), 0.0);
  const int n_fit = SampleCount(area, o.collision_buffer, o.min_samples, o.max_samples);
  const Samples fit = SampleOuterSurface(solid, n_fit, o.seed);

  std::vector<Candidate> candidates = LatticeCandidates(solid, o);
  std::vector<Sphere> spheres;
  if (o.method == SphereFitMethod::kGreedyCover) {
    const std::vector<Candidate> medial = MedialCandidates(solid, fit, o);
    candidates.insert(candidates.end(), medial.begin(), medial.end());
  }
  if (candidates.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sphere fit: geometry too thin for a sphere of radius ", o.min_radius,
                     " with overshoot ", o.overshoot));
  }
  if (o.method == SphereFitMethod::kGreedyCover) {
    GreedyCover(candidates, fit.points, o, &spheres);
  } else {
    spheres = KMeansFit(solid, candidates, fit.points, o);
  }
  double shift = 0.0, centroid_error = 0.0;
  if (o.align_centroid && !spheres.empty()) {
    Eigen::Vector3d delta = solid.props.centroid - UnionCentroid(spheres);
    centroid_error = delta.norm();
    if (centroid_error > o.max_centroid_shift) delta *= o.max_centroid_shift / centroid_error;
    for (Sphere& s : spheres) s.p_LoC_L += delta;
    shift = delta.norm();
    // The shift can uncover samples: top up from the (unshifted) candidates.
    if (o.method == SphereFitMethod::kGreedyCover) GreedyCover(candidates, fit.points, o, &spheres);
  }
  const int num_candidates = static_cast<int>(candidates.size());
  SphereFit result;
  result.report = Evaluate(solid, spheres, o.collision_buffer, 2 * n_fit, o.seed + 1000003);
  result.report.centroid_shift = shift;
  result.report.centroid_error = centroid_error;
  result.report.num_candidates = num_candidates;
  result.report.num_fit_samples = static_cast<int>(fit.points.size());
  result.spheres = std::move(spheres);
  return result;
}

absl::StatusOr<SphereFit> FitLinkSpheres(const LinkDescription& link,
                                         const SphereFitOptions& options) {
  if (link.collisions.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("link ", link.name, " has no collision geometry to fit spheres to"));
  }
  TriangleMesh merged;
  for (const GeometryInstance& g : link.collisions) {
    AUTOMOMA_ASSIGN_OR_RETURN(const TriangleMesh mesh_G, MeshFromGeometry(g.geometry));
    AppendMesh(TransformMesh(mesh_G, g.X_LG), &merged);
  }
  return FitSpheres(merged, options);
}

SphereFitReport EvaluateSpheres(const TriangleMesh& mesh_L, std::span<const Sphere> spheres,
                                double collision_buffer, int num_samples, std::uint64_t seed) {
  auto solid = MakeSolid(mesh_L);
  if (!solid.ok()) return {};
  return Evaluate(*solid, std::vector<Sphere>(spheres.begin(), spheres.end()), collision_buffer,
                  num_samples, seed);
}

}  // namespace automoma::geometry

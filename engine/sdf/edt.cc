#include "engine/sdf/edt.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <vector>

#include "engine/sdf/parallel_internal.h"
#include "engine/sdf/voxel_grid.h"

namespace automoma::sdf {

void SquaredDistanceTransform1D(const float* f, int n, float* d, int* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = -1;  // index of the rightmost parabola in the envelope
  for (int q = 0; q < n; ++q) {
    const float fq = f[q];
    if (!(fq < std::numeric_limits<float>::infinity())) continue;
    const double cq = static_cast<double>(fq) + static_cast<double>(q) * q;
    double s = -kInf;
    while (k >= 0) {
      const int p = v[k];
      s = (cq - (static_cast<double>(f[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s <= z[k]) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    z[k] = (k == 0) ? -kInf : s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, std::numeric_limits<float>::infinity());
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const int p = v[j];
    const float dq = static_cast<float>(q - p);
    d[q] = dq * dq + f[p];
  }
}

StopReason SquaredEdt(std::span<const std::uint8_t> mask, const Eigen::Vector3i& dims,
                      bool sites_are_set, std::span<float> out, int num_threads,
                      const StopCondition& stop) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::int64_t n = std::int64_t{nx} * ny * nz;
  if (n <= 0 || static_cast<std::int64_t>(mask.size()) != n ||
      static_cast<std::int64_t>(out.size()) != n) {
    return StopReason::kNone;
  }
  // Shared by every thread's poller: the first to see the stop ends them all.
  std::atomic<int> latch{0};
  if (const StopReason reason = stop.Check(); reason != StopReason::kNone) return reason;
  const int threads = internal::ResolveThreads(num_threads);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const std::uint8_t* m = mask.data();
  float* o = out.data();

  // Pass 1, along x: distance to the nearest site in the row, squared.
  internal::ParallelFor(std::int64_t{ny} * nz, threads,
                        [&](std::int64_t begin, std::int64_t end, int) {
                          StopPoller poller(stop, &latch);
                          for (std::int64_t row = begin; row < end; ++row) {
                            if (poller.ShouldStop()) return;
                            const std::uint8_t* mr = m + row * nx;
                            float* r = o + row * nx;
                            float dist = kInf;
                            for (int i = 0; i < nx; ++i) {
                              dist = ((mr[i] != 0) == sites_are_set) ? 0.0f : dist + 1.0f;
                              r[i] = dist;
                            }
                            dist = kInf;
                            for (int i = nx - 1; i >= 0; --i) {
                              dist = (r[i] == 0.0f) ? 0.0f : dist + 1.0f;
                              const float best = std::min(r[i], dist);
                              r[i] = best * best;
                            }
                          }
                        });

  const int max_line = std::max({nx, ny, nz});
  struct Scratch {
    std::vector<float> f, d, plane;
    std::vector<int> v;
    std::vector<double> z;
  };
  std::vector<Scratch> scratch(threads);
  for (auto& s : scratch) {
    s.f.resize(max_line);
    s.d.resize(max_line);
    s.v.resize(max_line);
    s.z.resize(max_line + 1);
  }

  // Pass 2, along y, one z-slice (contiguous nx·ny block) at a time.
  if (LatchedReason(latch) != StopReason::kNone) return LatchedReason(latch);
  internal::ParallelFor(nz, threads, [&](std::int64_t begin, std::int64_t end, int t) {
    Scratch& s = scratch[t];
    StopPoller poller(stop, &latch);
    for (std::int64_t k = begin; k < end; ++k) {
      float* slice = o + k * nx * ny;
      for (int i = 0; i < nx; ++i) {
        if (poller.ShouldStop()) return;
        bool all_zero = true;
        for (int j = 0; j < ny; ++j) {
          s.f[j] = slice[i + std::int64_t{nx} * j];
          all_zero &= s.f[j] == 0.0f;
        }
        if (all_zero) continue;  // a column of sites stays zero
        SquaredDistanceTransform1D(s.f.data(), ny, s.d.data(), s.v.data(), s.z.data());
        for (int j = 0; j < ny; ++j) slice[i + std::int64_t{nx} * j] = s.d[j];
      }
    }
  });

  // Pass 3, along z: gather the (x, z) plane of each y so reads stay
  // contiguous in x, transform its columns, scatter back.
  if (LatchedReason(latch) != StopReason::kNone) return LatchedReason(latch);
  for (auto& s : scratch) s.plane.resize(static_cast<size_t>(nx) * nz);
  internal::ParallelFor(ny, threads, [&](std::int64_t begin, std::int64_t end, int t) {
    Scratch& s = scratch[t];
    float* plane = s.plane.data();
    StopPoller poller(stop, &latch);
    for (std::int64_t j = begin; j < end; ++j) {
      if (poller.ShouldStop()) return;
      for (int k = 0; k < nz; ++k) {
        std::copy_n(o + VoxelIndex(0, static_cast<int>(j), k, nx, ny), nx,
                    plane + std::int64_t{k} * nx);
      }
      for (int i = 0; i < nx; ++i) {
        bool all_zero = true;
        for (int k = 0; k < nz; ++k) {
          s.f[k] = plane[i + std::int64_t{k} * nx];
          all_zero &= s.f[k] == 0.0f;
        }
        if (all_zero) continue;
        SquaredDistanceTransform1D(s.f.data(), nz, s.d.data(), s.v.data(), s.z.data());
        for (int k = 0; k < nz; ++k) plane[i + std::int64_t{k} * nx] = s.d[k];
      }
      for (int k = 0; k < nz; ++k) {
        std::copy_n(plane + std::int64_t{k} * nx, nx,
                    o + VoxelIndex(0, static_cast<int>(j), k, nx, ny));
      }
    }
  });
  return LatchedReason(latch);
}

}  // namespace automoma::sdf

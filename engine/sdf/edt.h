#pragma once
// Exact Euclidean distance transforms on voxel grids (Felzenszwalb and
// Huttenlocher, "Distance Transforms of Sampled Functions", Theory of
// Computing 8, 2012).

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "engine/common/stop.h"

namespace automoma::sdf {

/// 1D squared distance transform of a sampled function:
///   d[q] = min_p ((q − p)² + f[p]),  0 ≤ q, p < n,
/// over the samples p with finite f[p] (the lower envelope of the parabolas
/// rooted at them); d[q] = +inf when no f[p] is finite. f and d must not
/// overlap. Scratch: v holds n ints, z holds n + 1 doubles. O(n), no allocation.
void SquaredDistanceTransform1D(const float* f, int n, float* d, int* v, double* z);

/// Exact squared Euclidean distance, in voxel units² (integers stored as
/// float), from every voxel centre to the nearest centre of a *site* voxel:
/// a voxel with (mask[idx] != 0) == sites_are_set. 0 at sites, +inf for all
/// voxels when there is no site. Separable: an exact 1D pass along x (two
/// sweeps), then the 1D transform above along y and along z, each parallel
/// over lines on `num_threads` threads (0 = all cores).
/// Requires mask.size() == out.size() == nx·ny·nz (x fastest) and squared
/// distances below 2^24 (exact in float): dims up to ~2300 per axis.
/// Cost O(nx·ny·nz) time; O((nx + ny + nz) + nx·nz) scratch per thread.
/// `stop` is polled per row / column of every pass (StopPoller, one per
/// thread): a fired stop ends every thread at its next line and returns why;
/// `out` is then partial. kNone when the transform is complete.
StopReason SquaredEdt(std::span<const std::uint8_t> mask, const Eigen::Vector3i& dims,
                      bool sites_are_set, std::span<float> out, int num_threads = 0,
                      const StopCondition& stop = {});

}  // namespace automoma::sdf

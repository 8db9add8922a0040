#include "engine/sdf/esdf.h"

#include <cmath>
#include <limits>
#include <memory>
#include <span>

#include "absl/strings/str_cat.h"
#include "engine/common/limits.h"
#include "engine/common/status_macros.h"
#include "engine/sdf/edt.h"
#include "engine/sdf/parallel_internal.h"

namespace automoma::sdf {

EsdfView Esdf::view() const {
  EsdfView v;
  v.data = grid_.data.data();
  for (int a = 0; a < 3; ++a) {
    v.origin[a] = grid_.spec.origin_W[a];
    v.dims[a] = grid_.spec.dims[a];
  }
  v.resolution = grid_.spec.resolution;
  return v;
}

double Esdf::Distance(const Eigen::Vector3d& p_WoQ_W, Eigen::Vector3d* grad_W) const {
  const EsdfView v = view();
  return EsdfDistance(v, p_WoQ_W.x(), p_WoQ_W.y(), p_WoQ_W.z(),
                      grad_W != nullptr ? grad_W->data() : nullptr);
}

absl::Status Esdf::DistanceBatch(std::span<const double> points, std::span<double> distance,
                                 std::span<double> gradient) const {
  if (points.size() != 3 * distance.size() ||
      (!gradient.empty() && gradient.size() != points.size())) {
    return absl::InvalidArgumentError(
        absl::StrCat("DistanceBatch: ", points.size(), " coordinates, ", distance.size(),
                     " distances, ", gradient.size(), " gradient entries (want 3n, n, 3n or 0)"));
  }
  EsdfDistanceBatch(view(), points.data(), static_cast<std::int64_t>(distance.size()),
                    distance.data(), gradient.empty() ? nullptr : gradient.data());
  return absl::OkStatus();
}

absl::Status MarkShape(const EsdfShape& shape, OccupancyGrid* grid, const EsdfOptions& options) {
  const Geometry& g = shape.geometry;
  switch (g.kind) {
    case Geometry::Kind::kBox:
      if (!(g.box_size.array() > 0.0).all()) {
        return absl::InvalidArgumentError("box obstacle needs positive extents");
      }
      break;
    case Geometry::Kind::kSphere:
      if (!(g.radius > 0.0)) return absl::InvalidArgumentError("sphere obstacle needs radius > 0");
      break;
    case Geometry::Kind::kCylinder:
      if (!(g.radius > 0.0 && g.length > 0.0)) {
        return absl::InvalidArgumentError("cylinder obstacle needs radius and length > 0");
      }
      break;
    case Geometry::Kind::kMesh: {
      if (shape.mesh != nullptr) {
        MarkMesh(geometry::TransformMesh(*shape.mesh, shape.X_WG), grid, options.mesh_fill);
      } else {
        AUTOMOMA_ASSIGN_OR_RETURN(const geometry::TriangleMesh mesh,
                                  geometry::LoadMesh(g.mesh_path, g.mesh_scale));
        MarkMesh(geometry::TransformMesh(mesh, shape.X_WG), grid, options.mesh_fill);
      }
      return absl::OkStatus();
    }
  }
  MarkPrimitive(g, shape.X_WG, grid);
  return absl::OkStatus();
}

absl::Status CheckEsdfSize(const GridSpec& spec) {
  if (spec.size() <= limits::kMaxEsdfVoxels) return absl::OkStatus();
  return absl::ResourceExhaustedError(absl::StrCat(
      "ESDF grid of ", spec.dims.x(), " x ", spec.dims.y(), " x ", spec.dims.z(), " = ",
      spec.size(), " voxels at resolution ", spec.resolution, " m exceeds the limit of ",
      limits::kMaxEsdfVoxels, " voxels (kMaxEsdfVoxels); use a coarser resolution"));
}

absl::Status StoppedStatus(StopReason reason, const char* what) {
  switch (reason) {
    case StopReason::kNone:
      return absl::OkStatus();
    case StopReason::kCancelled:
      return absl::CancelledError(absl::StrCat(what, " was cancelled"));
    case StopReason::kTimedOut:
      break;
  }
  return absl::DeadlineExceededError(absl::StrCat("deadline passed while building ", what));
}

absl::StatusOr<Esdf> ComputeEsdf(const OccupancyGrid& occupancy, int num_threads,
                                 const StopCondition& stop) {
  const GridSpec& spec = occupancy.spec;
  if (!(spec.dims.array() >= 2).all() || !(spec.resolution > 0.0) ||
      static_cast<std::int64_t>(occupancy.data.size()) != spec.size()) {
    return absl::InvalidArgumentError("ComputeEsdf: malformed occupancy grid");
  }
  AUTOMOMA_RETURN_IF_ERROR(CheckEsdfSize(spec));
  AUTOMOMA_RETURN_IF_ERROR(StoppedStatus(stop.Check(), "the ESDF"));
  const int threads = internal::ResolveThreads(num_threads);
  const std::int64_t n = spec.size();
  DistanceGrid out;
  out.spec = spec;
  out.data.resize(static_cast<size_t>(n));
  // Not value-initialized: pass 1 of SquaredEdt writes every voxel, inside
  // its stop-polled loop, so the pages are first touched there (zero-filling
  // 4N bytes up front took ~0.5 s at 51M voxels, deaf to the deadline).
  const std::unique_ptr<float[]> inside_buffer(new float[static_cast<size_t>(n)]);
  const std::span<float> inside(inside_buffer.get(), static_cast<size_t>(n));
  AUTOMOMA_RETURN_IF_ERROR(StoppedStatus(
      SquaredEdt(occupancy.data, spec.dims, /*sites_are_set=*/true, out.data, threads, stop),
      "the ESDF"));
  AUTOMOMA_RETURN_IF_ERROR(StoppedStatus(
      SquaredEdt(occupancy.data, spec.dims, /*sites_are_set=*/false, inside, threads, stop),
      "the ESDF"));

  const float h = static_cast<float>(spec.resolution);
  const float far = static_cast<float>(spec.resolution * spec.dims.cast<double>().norm());
  const std::uint8_t* occ = occupancy.data.data();
  float* o = out.data.data();
  const float* in = inside.data();
  internal::ParallelFor(n, threads, [&](std::int64_t begin, std::int64_t end, int) {
    for (std::int64_t i = begin; i < end; ++i) {
      if (occ[i] != 0) {
        const float d2 = in[i];
        o[i] = d2 < std::numeric_limits<float>::infinity() ? h - std::sqrt(d2) * h : -far;
      } else {
        const float d2 = o[i];
        o[i] = d2 < std::numeric_limits<float>::infinity() ? std::sqrt(d2) * h : far;
      }
    }
  });
  return Esdf(std::move(out));
}

absl::StatusOr<Esdf> BuildEsdf(std::span<const EsdfShape> shapes, const Eigen::Vector3d& box_min_W,
                               const Eigen::Vector3d& box_max_W, double resolution,
                               const EsdfOptions& options, const StopCondition& stop) {
  AUTOMOMA_ASSIGN_OR_RETURN(const GridSpec spec, MakeGridSpec(box_min_W, box_max_W, resolution));
  AUTOMOMA_RETURN_IF_ERROR(CheckEsdfSize(spec));
  AUTOMOMA_RETURN_IF_ERROR(StoppedStatus(stop.Check(), "the ESDF"));
  OccupancyGrid occupancy(spec, 0);
  for (const EsdfShape& shape : shapes) {
    AUTOMOMA_RETURN_IF_ERROR(StoppedStatus(stop.Check(), "the ESDF"));
    AUTOMOMA_RETURN_IF_ERROR(MarkShape(shape, &occupancy, options));
  }
  return ComputeEsdf(occupancy, options.num_threads, stop);
}

}  // namespace automoma::sdf

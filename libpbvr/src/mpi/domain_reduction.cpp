// pbvr: the whole mesh's quantities from the ranks' parts, exactly.
#include <algorithm>
#include <limits>
#include <vector>

#include "domain_reduction.hpp"
#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi {

Bounds reduceBounds(MPI_Comm comm, const Bounds& local) {
  // min of (min, -max): one reduction; min and negation are exact.
  double values[6], reduced[6];
  for (int k = 0; k < 3; ++k) {
    values[k] = local.min[k];
    values[3 + k] = -local.max[k];
  }
  detail::check(MPI_Allreduce(values, reduced, 6, MPI_DOUBLE, MPI_MIN, comm), "MPI_Allreduce");
  return {{reduced[0], reduced[1], reduced[2]}, {-reduced[3], -reduced[4], -reduced[5]}};
}

Bounds pointBounds(const PointsView& points) {
  const double inf = std::numeric_limits<double>::infinity();
  Bounds bounds{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (std::int64_t p = 0; p < points.count(); ++p) {
    const double c[3] = {points.x.at(p), points.y.at(p), points.z.at(p)};
    for (int k = 0; k < 3; ++k) {
      bounds.min[k] = std::min(bounds.min[k], c[k]);
      bounds.max[k] = std::max(bounds.max[k], c[k]);
    }
  }
  return bounds;
}

namespace detail {

double reduceVolume(MPI_Comm comm, int ranks, const ExactSum& local) {
  std::vector<std::uint64_t> all(static_cast<std::size_t>(ranks) * ExactSum::kLimbs);
  check(MPI_Allgather(local.limbs().data(), ExactSum::kLimbs, MPI_UINT64_T, all.data(),
                      ExactSum::kLimbs, MPI_UINT64_T, comm),
        "MPI_Allgather");
  ExactSum total;
  for (int r = 0; r < ranks; ++r) {
    ExactSum::Limbs limbs;
    std::copy_n(all.data() + static_cast<std::size_t>(r) * ExactSum::kLimbs, ExactSum::kLimbs,
                limbs.begin());
    total.add(ExactSum::fromLimbs(limbs));
  }
  return total.value();
}

CandidateSum reduceCandidates(MPI_Comm comm, int ranks, const CandidateSum& local) {
  const std::uint64_t mine[2] = {local.hi, local.lo};
  std::vector<std::uint64_t> all(2 * static_cast<std::size_t>(ranks));
  check(MPI_Allgather(mine, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, comm), "MPI_Allgather");
  CandidateSum total;
  for (int r = 0; r < ranks; ++r) total.add({all[2 * r], all[2 * r + 1]});
  return total;
}

}  // namespace detail
}  // namespace pbvr::mpi

#pragma once
// Internal: lattice sizing shared by the RIB and mesh builders.
#include <cstddef>
#include <functional>

#include "wavecue/physics/hull.hpp"

namespace wavecue::physics::detail {

/// Returns the cube edge for `voxel`: cube_size_m when given; otherwise h such that
/// count(h) is as close as possible to target_cubes (bisection on log h, bounded iterations).
/// volume_m3 (estimate of the solid's volume) seeds the bracket.
double choose_cube_size(const VoxelSpec& voxel, double volume_m3,
                        const std::function<std::size_t(double)>& count);

}  // namespace wavecue::physics::detail

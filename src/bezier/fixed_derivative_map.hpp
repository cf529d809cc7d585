#pragma once
/// @file fixed_derivative_map.hpp
/// derivative_map() (asvp/bezier.hpp) in a fixed-size matrix, for callers in the planning
/// loop that must not allocate: the same function, the same doubles (derivative_map() returns
/// its top rows).

#include <Eigen/Core>

#include "asvp/bezier.hpp"

namespace asvp::detail {

/// The derivative map of one quintic segment in a 6 x 6 matrix: rows 0 .. 5 - order hold
/// derivative_map(order, duration), the rest are zero.
/// @pre 0 <= order <= 5, duration > 0.
using FixedDerivativeMap = Eigen::Matrix<double, kBezierControlPoints, kBezierControlPoints>;
[[nodiscard]] FixedDerivativeMap fixed_derivative_map(int order, double duration);

}  // namespace asvp::detail

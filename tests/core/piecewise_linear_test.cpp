#include "wavecue/core/piecewise_linear.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "alloc_counter.hpp"

using wavecue::PiecewiseLinear;

TEST(PiecewiseLinear, InterpolatesAndClamps) {
  std::array<double, 4> x{500, 2000, 5000, 7000}, y{50, 300, 500, 200};
  PiecewiseLinear f(x, y);
  EXPECT_DOUBLE_EQ(f(0), 50);
  EXPECT_DOUBLE_EQ(f(1250), 175);
  EXPECT_DOUBLE_EQ(f(6000), 350);
  EXPECT_DOUBLE_EQ(f(9000), 200);
  EXPECT_TRUE(std::isnan(f(std::nan(""))));
}

TEST(PiecewiseLinear, RefusesBadTables) {
  std::array<double, 2> x{1, 1}, y{0, 0};
  EXPECT_THROW(PiecewiseLinear(x, y), std::invalid_argument);
  std::array<double, 2> xn{0, std::nan("")};
  EXPECT_THROW(PiecewiseLinear(xn, y), std::invalid_argument);
}

TEST(PiecewiseLinear, EvaluationDoesNotAllocate) {
  std::array<double, 3> x{0, 1, 2}, y{0, 1, 0};
  PiecewiseLinear f(x, y);
  wavecue::test::AllocationCounter c;
  double s = 0;
  for (int i = 0; i < 10000; ++i) s += f(i * 1e-3);
  EXPECT_EQ(c.allocations(), 0u);
  EXPECT_GT(s, 0);
}

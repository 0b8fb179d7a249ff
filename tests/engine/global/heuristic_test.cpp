#include "engine/global/heuristic.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace drift {
namespace {

TEST(Heuristic, FormulasOfPaperSection23) {
  EXPECT_DOUBLE_EQ(heuristic_cells(Heuristic::Euclidean, 3, 4), 5.0);
  EXPECT_DOUBLE_EQ(heuristic_cells(Heuristic::Manhattan, 3, 4), 7.0);
  EXPECT_DOUBLE_EQ(heuristic_cells(Heuristic::Chebyshev, 3, 4), 4.0);
  EXPECT_DOUBLE_EQ(heuristic_cells(Heuristic::Octile, 3, 4), 1.0 + 3.0 * std::sqrt(2.0));
}

TEST(Heuristic, NamesRoundTripAndUnknownNamesAreRejected) {
  for (Heuristic h : {Heuristic::Euclidean, Heuristic::Manhattan, Heuristic::Chebyshev, Heuristic::Octile}) {
    EXPECT_EQ(heuristic_from_string(to_string(h)), h);
  }
  EXPECT_EQ(heuristic_from_string("diagonal"), Heuristic::Octile);
  EXPECT_FALSE(heuristic_from_string("Octile"));
  EXPECT_FALSE(heuristic_from_string(""));
}

}  // namespace
}  // namespace drift

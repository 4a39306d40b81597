#include "tactile/eval/thesis_table.hpp"

#include <gtest/gtest.h>

namespace tactile::eval {
namespace {

DistanceStats stats(double mean, double std) {
  DistanceStats s;
  s.count = 10;
  s.mean = mean;
  s.std = std;
  return s;
}

TEST(ThesisTable, FullLayoutMatchesTable51Columns) {
  ThesisTableRow row{"1",
                     stats(0.75, 0.53),
                     stats(0.017, 0.93),
                     stats(0.75, 0.54),
                     stats(-0.009, 0.32),
                     stats(0.01, 0.38),
                     stats(0.005, 0.43)};
  EXPECT_EQ(thesis_table_markdown({row}, ThesisTableLayout::Full),
            "| Surfaces | Unsigned C/M (mm) | Signed C/M (mm) | C/C (mm) | C/C (X) (mm) | C/C (Y) "
            "(mm) | C/C (Z) (mm) |\n|---|---|---|---|---|---|---|\n"
            "| 1 | 0.750 ± 0.530 | 0.017 ± 0.930 | 0.750 ± 0.540 | -0.009 ± 0.320 | 0.010 ± "
            "0.380 | 0.005 ± 0.430 |\n");
}

TEST(ThesisTable, CloudOnlyLayoutMatchesTable53AndMarksMissingMetrics) {
  ThesisTableRow row{"Mug", {}, {}, stats(1.4, 1.24), stats(0.3, 0.8), stats(0.9, 1.1), {}};
  EXPECT_EQ(
      thesis_table_markdown({row}, ThesisTableLayout::CloudOnly, "Objects", 2),
      "| Objects | C/C (mm) | C/C (X) (mm) | C/C (Y) (mm) | C/C (Z) (mm) |\n|---|---|---|---|---|\n"
      "| Mug | 1.40 ± 1.24 | 0.30 ± 0.80 | 0.90 ± 1.10 | n/a |\n");
}

}  // namespace
}  // namespace tactile::eval

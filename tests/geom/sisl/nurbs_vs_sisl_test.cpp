#include <gtest/gtest.h>
TEST(Placeholder, SislOracleMissing) { GTEST_SKIP() << "written by the NURBS work"; }

#include "tactile/eval/eval_shard.hpp"

#include <gtest/gtest.h>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

TEST(EvalShard, ParsesKOfN) {
  const Shard s = parse_shard("3/8");
  EXPECT_EQ(s.index, 3u);
  EXPECT_EQ(s.count, 8u);
  for (const char* bad : {"0/4", "5/4", "1/0", "a/2", "1/", "/2", "12", "1/2/3", "-1/2", ""}) {
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  }
}

TEST(EvalShard, ShardsPartitionThePairs) {
  std::vector<int> seen(20, 0);
  for (std::size_t k = 1; k <= 6; ++k) {
    for (std::size_t i : shard_pairs(20, {k, 6})) {
      EXPECT_EQ(i % 6, k - 1);
      ++seen[i];
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_TRUE(shard_pairs(2, {3, 4}).empty());
}

TEST(EvalShard, ChecksTheSetOfParts) {
  EXPECT_NO_THROW(check_shard_set({{2, 2}, {1, 2}}, {1, 0, 2}, 3, "w"));
  EXPECT_THROW(check_shard_set({{1, 2}}, {0, 2}, 3, "w"), InputError);  // shard 2 missing
  EXPECT_THROW(check_shard_set({{1, 2}, {1, 2}}, {0, 1, 2}, 3, "w"), InputError);  // twice
  EXPECT_THROW(check_shard_set({{1, 2}, {2, 3}}, {0, 1, 2}, 3, "w"), InputError);  // other N
  EXPECT_THROW(check_shard_set({{1, 2}, {2, 2}}, {0, 2}, 3, "w"), InputError);     // pair 1
  EXPECT_THROW(check_shard_set({{1, 2}, {2, 2}}, {0, 1, 1, 2}, 3, "w"), InputError);
  EXPECT_THROW(check_shard_set({{1, 2}, {2, 2}}, {0, 1, 5}, 3, "w"), InputError);
  EXPECT_THROW(check_shard_set({}, {}, 0, "w"), InputError);
}

}  // namespace
}  // namespace tactile::eval

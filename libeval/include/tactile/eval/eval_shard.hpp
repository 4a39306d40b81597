#pragma once
// Sharding a batch of evaluation pairs (`tactile eval --manifest M --shard K/N`): shard K
// of N takes every N-th pair, pairs K-1, K-1+N, K-1+2N, ... (0-based), so that shards get
// near-equal counts and neighbouring (often similar-sized) pairs land on different shards.
// The shard outputs are joined by `tactile eval merge`, which puts every pair back at its
// manifest index. See doc/batch.md.
#include <cstddef>
#include <string>
#include <vector>

namespace tactile::eval {

struct Shard {
  std::size_t index = 1;  // K, 1-based
  std::size_t count = 1;  // N
};

// "K/N" with 1 <= K <= N (decimal integers). Throws InputError("--shard", ...) otherwise.
Shard parse_shard(const std::string& text);

// The 0-based pair indices of `shard` among `total` pairs, increasing. May be empty (N > total).
std::vector<std::size_t> shard_pairs(std::size_t total, const Shard& shard);

// Checks that `parts` (the shard of each part file) are shards 1..N of one N, each exactly
// once, and that `pair_indices` (the manifest index of every pair found in them, any order)
// are exactly 0..total-1, each once. Throws InputError(where, reason) naming the first
// problem: a missing or repeated shard, parts of different N, a missing or repeated pair.
// `item` names what is sharded in the messages ("pair"; seed studies: "seed index").
void check_shard_set(const std::vector<Shard>& parts, const std::vector<std::size_t>& pair_indices,
                     std::size_t total, const std::string& where, const std::string& item = "pair");

}  // namespace tactile::eval

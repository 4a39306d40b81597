#include "tactile/eval/eval_shard.hpp"

#include <algorithm>
#include <cctype>

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

bool parse_count(const std::string& text, std::size_t& out) {
  if (text.empty() || text.size() > 9) return false;
  out = 0;
  for (char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    out = out * 10 + static_cast<std::size_t>(c - '0');
  }
  return true;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !parse_count(text.substr(0, slash), shard.index) ||
      !parse_count(text.substr(slash + 1), shard.count) || shard.index < 1 ||
      shard.index > shard.count) {
    throw InputError("--shard", "'" + text + "' is not K/N with 1 <= K <= N");
  }
  return shard;
}

std::vector<std::size_t> shard_pairs(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = shard.index - 1; i < total; i += shard.count) out.push_back(i);
  return out;
}

void check_shard_set(const std::vector<Shard>& parts, const std::vector<std::size_t>& pair_indices,
                     std::size_t total, const std::string& where, const std::string& item) {
  if (parts.empty()) throw InputError(where, "no shard outputs to merge");
  const std::size_t n = parts.front().count;
  std::vector<int> seen(n, 0);
  for (const Shard& s : parts) {
    if (s.count != n) {
      throw InputError(where, "shards of different counts (" + std::to_string(n) + " and " +
                                  std::to_string(s.count) + ")");
    }
    if (++seen[s.index - 1] > 1) {
      throw InputError(
          where, "shard " + std::to_string(s.index) + "/" + std::to_string(n) + " given twice");
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!seen[k]) {
      throw InputError(where,
                       "shard " + std::to_string(k + 1) + "/" + std::to_string(n) + " is missing");
    }
  }
  std::vector<int> pairs(total, 0);
  for (std::size_t i : pair_indices) {
    if (i >= total) {
      throw InputError(where, item + " " + std::to_string(i) + " beyond the " +
                                  std::to_string(total) + " of the batch");
    }
    if (++pairs[i] > 1) throw InputError(where, item + " " + std::to_string(i) + " appears twice");
  }
  const auto missing = std::find(pairs.begin(), pairs.end(), 0);
  if (missing != pairs.end()) {
    throw InputError(where, item + " " + std::to_string(missing - pairs.begin()) + " is missing");
  }
}

}  // namespace tactile::eval

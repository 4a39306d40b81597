#pragma once
// Private: exact vertex merging for the mesh readers. Positions equal bit for bit (with
// -0 and +0 one position) get one index; nothing is merged by tolerance, so reading never
// moves or welds distinct vertices.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace tactile::geom::detail {

class VertexIndex {
 public:
  void reserve(std::size_t count) { index_.reserve(count); }

  // Index of p in `vertices`, appended to them when p is new.
  int index_of(const Eigen::Vector3d& p, std::vector<Eigen::Vector3d>& vertices) {
    const Key key{bits(p.x()), bits(p.y()), bits(p.z())};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(vertices.size()));
    if (inserted) vertices.push_back(p);
    return it->second;
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept {
      std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the three words
      for (std::uint64_t w : k) h = (h ^ w) * 1099511628211ull;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  static std::uint64_t bits(double d) {
    if (d == 0.0) d = 0.0;  // -0 -> +0
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    return b;
  }
  std::unordered_map<Key, int, KeyHash> index_;
};

}  // namespace tactile::geom::detail

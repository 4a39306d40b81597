// Zero level set on a lattice, cubes cut into Kuhn tetrahedra (marching_cubes.hpp).
#include "tactile/geom/marching_cubes.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

constexpr double kMaxLatticePoints = 5e7;

void check_sizes(int nx, int ny, int nz, const Eigen::Vector3d& step) {
  if (nx < 2 || ny < 2 || nz < 2) {
    throw InputError("marching cubes", "the lattice needs at least 2 points along each axis");
  }
  if (!step.allFinite() || step.minCoeff() <= 0.0) {
    throw InputError("marching cubes", "the step must be finite and > 0");
  }
  if (static_cast<double>(nx) * ny * nz > kMaxLatticePoints) {
    throw InputError("marching cubes", "the lattice would exceed 50,000,000 points");
  }
}

// The six tetrahedra of a cube's Kuhn subdivision: corner c has offset (c & 1, c >> 1 & 1,
// c >> 2 & 1); each tetrahedron walks from corner 0 to corner 7 adding one axis at a time.
constexpr std::array<std::array<int, 4>, 6> kTetrahedra = {
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

class Extractor {
 public:
  explicit Extractor(const ScalarLattice& lattice) : l_(lattice) {}

  Mesh run() {
    for (int k = 0; k + 1 < l_.nz; ++k) {
      for (int j = 0; j + 1 < l_.ny; ++j) {
        for (int i = 0; i + 1 < l_.nx; ++i) cube(i, j, k);
      }
    }
    return std::move(mesh_);
  }

 private:
  std::int64_t index(int i, int j, int k) const {
    return (static_cast<std::int64_t>(k) * l_.ny + j) * l_.nx + i;
  }

  void cube(int i, int j, int k) {
    std::array<std::int64_t, 8> id;
    std::array<double, 8> v;
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1;
      const int dj = (c >> 1) & 1;
      const int dk = (c >> 2) & 1;
      id[c] = index(i + di, j + dj, k + dk);
      v[c] = l_.values[static_cast<std::size_t>(id[c])];
      inside += v[c] < 0.0 ? 1 : 0;
    }
    if (inside == 0 || inside == 8) return;
    for (const auto& tet : kTetrahedra) {
      std::array<std::int64_t, 4> tid;
      std::array<double, 4> tv;
      for (int q = 0; q < 4; ++q) {
        tid[q] = id[tet[q]];
        tv[q] = v[tet[q]];
      }
      tetrahedron(tid, tv);
    }
  }

  Eigen::Vector3d position(std::int64_t id) const {
    const std::int64_t nx = l_.nx;
    const std::int64_t ny = l_.ny;
    const int i = static_cast<int>(id % nx);
    const int j = static_cast<int>((id / nx) % ny);
    const int k = static_cast<int>(id / (nx * ny));
    return l_.point(i, j, k);
  }

  // The vertex where the level set crosses the edge between lattice points a and b.
  int crossing(std::int64_t a, double va, std::int64_t b, double vb) {
    if (a > b) {
      std::swap(a, b);
      std::swap(va, vb);
    }
    const std::uint64_t key =
        static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(kMaxLatticePoints) +
        static_cast<std::uint64_t>(b);
    const auto found = vertices_.find(key);
    if (found != vertices_.end()) return found->second;
    const double t = va / (va - vb);
    const Eigen::Vector3d pa = position(a);
    const Eigen::Vector3d pb = position(b);
    const int vertex = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.push_back(pa + t * (pb - pa));
    vertices_.emplace(key, vertex);
    return vertex;
  }

  void triangle(int a, int b, int c, const Eigen::Vector3d& outward) {
    if (a == b || b == c || a == c) return;
    const Eigen::Vector3d& pa = mesh_.vertices[a];
    const Eigen::Vector3d n = (mesh_.vertices[b] - pa).cross(mesh_.vertices[c] - pa);
    if (n.dot(outward) < 0.0) std::swap(b, c);
    mesh_.triangles.emplace_back(a, b, c);
  }

  void tetrahedron(const std::array<std::int64_t, 4>& id, const std::array<double, 4>& v) {
    std::array<int, 4> in;
    std::array<int, 4> out;
    int n_in = 0;
    int n_out = 0;
    for (int q = 0; q < 4; ++q) {
      if (v[q] < 0.0) {
        in[n_in++] = q;
      } else {
        out[n_out++] = q;
      }
    }
    if (n_in == 0 || n_out == 0) return;
    Eigen::Vector3d centre_in = Eigen::Vector3d::Zero();
    Eigen::Vector3d centre_out = Eigen::Vector3d::Zero();
    for (int q = 0; q < n_in; ++q) centre_in += position(id[in[q]]) / n_in;
    for (int q = 0; q < n_out; ++q) centre_out += position(id[out[q]]) / n_out;
    const Eigen::Vector3d outward = centre_out - centre_in;
    const auto x = [&](int p, int q) { return crossing(id[p], v[p], id[q], v[q]); };
    if (n_in == 1 || n_in == 3) {
      const int lone = n_in == 1 ? in[0] : out[0];
      const std::array<int, 4>& others = n_in == 1 ? out : in;
      triangle(x(lone, others[0]), x(lone, others[1]), x(lone, others[2]), outward);
      return;
    }
    // Two inside (a, b), two outside (c, d): the quad ac-ad-bd-bc.
    const int ac = x(in[0], out[0]);
    const int ad = x(in[0], out[1]);
    const int bd = x(in[1], out[1]);
    const int bc = x(in[1], out[0]);
    triangle(ac, ad, bd, outward);
    triangle(ac, bd, bc, outward);
  }

  const ScalarLattice& l_;
  Mesh mesh_;
  std::unordered_map<std::uint64_t, int> vertices_;
};

}  // namespace

ScalarLattice sample_lattice(const std::function<double(const Eigen::Vector3d&)>& f,
                             const Eigen::Vector3d& origin, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& step, int nx, int ny, int nz) {
  check_sizes(nx, ny, nz, step);
  ScalarLattice lattice;
  lattice.origin = origin;
  lattice.rotation = rotation;
  lattice.step = step;
  lattice.nx = nx;
  lattice.ny = ny;
  lattice.nz = nz;
  lattice.values.resize(static_cast<std::size_t>(nx) * ny * nz);
  tbb::parallel_for(tbb::blocked_range<int>(0, nz * ny), [&](const tbb::blocked_range<int>& r) {
    for (int kj = r.begin(); kj != r.end(); ++kj) {
      const int k = kj / ny;
      const int j = kj % ny;
      for (int i = 0; i < nx; ++i) {
        lattice.values[(static_cast<std::size_t>(k) * ny + j) * nx + i] = f(lattice.point(i, j, k));
      }
    }
  });
  return lattice;
}

Mesh marching_cubes(const ScalarLattice& lattice) {
  check_sizes(lattice.nx, lattice.ny, lattice.nz, lattice.step);
  if (lattice.values.size() != static_cast<std::size_t>(lattice.nx) * lattice.ny * lattice.nz) {
    throw InputError(
        "marching cubes",
        "the lattice has " + std::to_string(lattice.values.size()) + " values, its sizes need " +
            std::to_string(static_cast<std::size_t>(lattice.nx) * lattice.ny * lattice.nz));
  }
  for (double v : lattice.values) {
    if (!std::isfinite(v)) throw InputError("marching cubes", "the lattice has a non-finite value");
  }
  return Extractor(lattice).run();
}

}  // namespace tactile::geom

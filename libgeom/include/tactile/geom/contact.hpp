#pragma once
// A tactile contact and the m x n grid of them that a probing session produces.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

namespace tactile::geom {

struct Contact {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // mm, robot base frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit outward surface normal
  std::optional<Eigen::Quaterniond> orientation;       // module orientation, if known
  int row = 0;                                         // grid index
  int col = 0;
  std::uint32_t flags = 0;  // quality flags (libsense sets them; 0 = good)
};

// Row-major m x n array of contacts; contact (r, c) is at index r * cols + c. Rows run
// along the first grid direction, columns along the second; neighbours in the grid are
// neighbours on the surface (about 20 mm apart in the thesis).
class ContactGrid {
 public:
  ContactGrid() = default;
  // Throws InputError when rows < 2 or cols < 2, when the sizes disagree, or when a
  // contact's (row, col) does not match its place in the array.
  ContactGrid(int rows, int cols, std::vector<Contact> contacts);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  const Contact& at(int r, int c) const { return contacts_[index(r, c)]; }
  Contact& at(int r, int c) { return contacts_[index(r, c)]; }
  const std::vector<Contact>& contacts() const { return contacts_; }

 private:
  std::size_t index(int r, int c) const { return static_cast<std::size_t>(r) * cols_ + c; }
  int rows_ = 0;
  int cols_ = 0;
  std::vector<Contact> contacts_;
};

}  // namespace tactile::geom

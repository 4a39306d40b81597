#include "tactile/geom/contact.hpp"

#include <string>

#include "tactile/geom/error.hpp"

namespace tactile::geom {

ContactGrid::ContactGrid(int rows, int cols, std::vector<Contact> contacts)
    : rows_(rows), cols_(cols), contacts_(std::move(contacts)) {
  if (rows < 2 || cols < 2) {
    throw InputError("contact grid", "needs at least 2 x 2 contacts, got " +
                                         std::to_string(rows) + " x " + std::to_string(cols));
  }
  if (contacts_.size() != static_cast<std::size_t>(rows) * cols) {
    throw InputError("contact grid", std::to_string(contacts_.size()) + " contacts for a " +
                                         std::to_string(rows) + " x " + std::to_string(cols) +
                                         " grid");
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Contact& contact = at(r, c);
      if (contact.row != r || contact.col != c) {
        throw InputError("contact grid", "contact at place (" + std::to_string(r) + ", " +
                                             std::to_string(c) + ") says it is (" +
                                             std::to_string(contact.row) + ", " +
                                             std::to_string(contact.col) + ")");
      }
    }
  }
}

}  // namespace tactile::geom

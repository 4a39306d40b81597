#pragma once
// Contact grids as CSV (doc/formats.md, "Contacts CSV"): a header naming the columns in any
// order, `row,col,x,y,z,nx,ny,nz` required, `qw,qx,qy,qz` (all four or none) and `flags`
// optional; one contact per line, positions in mm, normals of any non-zero length
// (normalised on read). Every (row, col) of the m x n grid must be present exactly once.
#include <string>

#include "tactile/geom/contact.hpp"

namespace tactile::geom {

// Reads and validates a contacts file. Throws InputError(path, reason) naming the line and
// column for: a missing file, a missing or unknown column, a wrong field count, a field
// that is not a finite number, a negative or non-integer index, a zero normal, a duplicate
// (row, col), a hole in the grid, or fewer than 2 x 2 contacts.
ContactGrid read_contacts_csv(const std::string& path);

// The same from text in memory; `name` is used in error messages.
ContactGrid parse_contacts_csv(const std::string& text, const std::string& name);

// Writes the grid (17 significant digits, so that read(write(g)) == g), atomically.
void write_contacts_csv(const std::string& path, const ContactGrid& grid);
std::string contacts_to_csv(const ContactGrid& grid);

}  // namespace tactile::geom

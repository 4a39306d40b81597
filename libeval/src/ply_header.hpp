#pragma once
// libeval's names for libgeom's PLY header parser (tactile/geom/ply_header.hpp), the one
// parser for meshes and clouds.
#include "tactile/geom/ply_header.hpp"

namespace tactile::eval::detail {

using geom::parse_ply_header;
using geom::ply_type_size;
using geom::PlyElement;
using geom::PlyFormat;
using geom::PlyHeader;
using geom::PlyProperty;
using geom::PlyType;
using geom::printable_excerpt;

}  // namespace tactile::eval::detail

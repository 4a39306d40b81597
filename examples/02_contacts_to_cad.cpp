// Example 02: tactile contacts -> NURBS patches -> STL (for viewing, printing, evaluating)
// and STEP (for CAD), the thesis' reconstruction (Section 3.3) in a few calls.
//
//   example_02_contacts_to_cad CONTACTS.csv OUT.stl OUT.stp [hermite|thesis|coons]
//
// CONTACTS.csv: header row,col,x,y,z,nx,ny,nz (mm, unit outward normals; doc/formats.md),
// one contact per grid node. Each 2x2 cell of contacts becomes one patch.
#include <cstdio>

#include "tactile/geom/cad_export.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/stl_io.hpp"
#include "tactile/geom/tessellate.hpp"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: %s CONTACTS.csv OUT.stl OUT.stp [hermite|thesis|coons]\n",
                 argv[0]);
    return 2;
  }
  using namespace tactile::geom;
  try {
    const ContactGrid contacts = read_contacts_csv(argv[1]);
    PatchGridOptions options;
    // hermite (C1 bicubic, the default) or the thesis' quadratic patches.
    if (argc == 5) options.method = parse_patch_method(argv[4]);
    const PatchGrid patches(contacts, options);

    TessellationOptions tessellation;
    tessellation.samples_per_side = 16;  // triangles per patch edge
    const Mesh mesh = tessellate(patches, tessellation);
    write_stl(argv[2], mesh);                // binary STL, mm
    write_step(argv[3], patches.patches());  // one B-spline face per patch (OpenCASCADE)

    std::printf("%dx%d contacts -> %zu %s patches -> %zu triangles, %.1f mm^2\n", contacts.rows(),
                contacts.cols(), patches.patches().size(), to_string(patches.method()),
                mesh.triangle_count(), surface_area(mesh));
  } catch (const tactile::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}

// Reconstruction pipeline on thesis surface 5: 11 x 9 contacts -> 80 patches -> mesh at
// 16 x 16 samples per patch -> binary STL bytes (target: well under 5 ms).
#include <benchmark/benchmark.h>

#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/geom/stl_io.hpp"
#include "tactile/geom/tessellate.hpp"

namespace {

using namespace tactile::geom;

ContactGrid surface5_contacts() { return sample_contact_grid(*reference_height_field("5"), 20.0); }

void run_pipeline(benchmark::State& state, PatchMethod method) {
  const ContactGrid contacts = surface5_contacts();
  PatchGridOptions options;
  options.method = method;
  TessellationOptions tess;
  tess.samples_per_side = 16;
  for (auto _ : state) {
    const PatchGrid patches(contacts, options);
    const Mesh mesh = tessellate(patches, tess);
    std::string bytes = stl_to_bytes(mesh, StlFormat::Binary, "bench");
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["patches"] = static_cast<double>((contacts.rows() - 1) * (contacts.cols() - 1));
}

void BM_Surface5_Hermite_ToStl(benchmark::State& state) {
  run_pipeline(state, PatchMethod::Hermite);
}
void BM_Surface5_Thesis_ToStl(benchmark::State& state) { run_pipeline(state, PatchMethod::Thesis); }
BENCHMARK(BM_Surface5_Hermite_ToStl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Surface5_Thesis_ToStl)->Unit(benchmark::kMillisecond);

}  // namespace

#pragma once
// The thesis' experiments as `tactile experiment` subcommands, one experiment_*.cpp each,
// and the stages they share: probe a ground-truth surface in simulation, extract the
// contacts with the real-data code (sense::extract_contacts, as `tactile reconstruct
// --recording` does), reconstruct, evaluate against the truth (libeval, automatic
// alignment). Kinect experiments (table-5.2, table-5.3) add their own file and a line in
// cmd_experiment.cpp.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "active_probing_cli.hpp"
#include "commands.hpp"
#include "experiment_outputs.hpp"
#include "kinect_view.hpp"
#include "seed_study.hpp"
#include "simulation_options.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/thesis_table.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/probing_contacts.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::cli {

Command add_table51_experiment(CLI::App& parent);
Command add_sensitivity_experiment(CLI::App& parent);
Command add_table52_experiment(CLI::App& parent);
Command add_table53_experiment(CLI::App& parent);

// Options every experiment takes.
struct ExperimentSettings {
  std::uint64_t seed = 1;
  double spacing = 20.0;  // mm
  NoiseSettings noise;
  std::string output;                // RUN/ folder
  double resolution = 1.0;           // mm, ground-truth meshes
  std::size_t eval_samples = 20000;  // points sampled on the reconstruction (reference: 2x)
  int threads = 0;
  // placement: ICP from the simulation's frame perturbed by the placement uncertainty
  // below (what a user who knows roughly where the object stands can do), automatic
  // alignment when that ICP result contradicts the uncertainty; oracle: ICP from the
  // simulation's exact frame (a best case no user has; reported beside the others as
  // "oracle"); auto: libeval's automatic alignment (coarse + ICP); best: auto and oracle,
  // the lower ICP RMS kept (the rule before placement existed).
  std::string align = "placement";
  double placement_sigma_mm = 3.0;
  double placement_sigma_deg = 2.0;
  // The module's compliant body (sense::CompliantModuleOptions::body_radius_mm): its width
  // sets the tilt stiffness, hence when a tilted face detaches on one side (a what-if; the
  // default is the face's own 10 mm).
  double body_radius_mm = 10.0;
};

// The run's settings as every table.json records them: seed, spacing_mm, noise,
// resolution_mm, eval_samples, align, placement sigmas, body_radius_mm.
nlohmann::json settings_json(const ExperimentSettings& settings);

// The seed of the index-th surface (0-based) of a run. One rule for every experiment that
// probes the thesis surfaces, so that table-5.2's and table-5.4's tactile side repeats
// table-5.1's numbers.
std::uint64_t surface_seed(const ExperimentSettings& settings, std::size_t index);

// "oracle" or its older name "icp": ICP from the simulation's exact frame.
bool is_oracle_alignment(const std::string& align);

// The --align values of the experiments: placement, oracle (icp), auto, best.
std::vector<std::string> experiment_align_names();

// --seed, --spacing, the noise options, -o, --resolution, --eval-samples, --threads.
void add_experiment_options(CLI::App& app, ExperimentSettings& settings);

// --method: the method of the tactile reconstructions (hermite, thesis, coons, gpis).
void add_patch_method_option(CLI::App& app, std::string& method);

// geom::patch_method_names() and "none" (a --compare-method that skips the comparison).
std::vector<std::string> patch_method_names_or_none();

// One thesis surface as the experiments probe it.
struct SurfaceCase {
  std::string name;       // "surface1"
  std::string reference;  // geom reference surface name, "1"
  double module_offset_mm = 0.0;
};

// Surfaces 1-5 (Figure 4.12) with surface 2's +20 mm module offset (Section 5.1.1).
std::vector<SurfaceCase> thesis_surfaces();

// The surfaces of a list such as "1,3,5", in its order. Throws InputError("--surfaces", ...)
// for an item that is not 1..5 or an empty list.
std::vector<SurfaceCase> select_thesis_surfaces(const std::string& list);

// One "mean ± std" cell of a thesis table (mm).
struct ThesisValue {
  double mean;
  double std;
};

// A thesis row: 6 cells (U C/M, S C/M, C/C, C/C X, Y, Z) or 4 (C/C, X, Y, Z).
eval::ThesisTableRow thesis_values_row(const std::string& name,
                                       const std::vector<ThesisValue>& cells);

// The object turned (a proper rotation permuting the axes) so that its longest extent runs
// along x and its smallest is vertical: how one lays a bottle or a can on a table.
geom::Mesh lay_down(geom::Mesh mesh);

// A grid over the top of a lying object: the central `fraction` of the short side, the
// long side inset by the module's 10 mm radius (table-5.3's objects, the active mug).
sense::GridPlan object_plan(const geom::Mesh& truth, double spacing, double fraction);

// Probing + contacts of one surface.
struct ProbedSurface {
  geom::Mesh truth;  // placed in front of the arm
  sense::ProbingSimulation simulation;
  sense::ProbingResult contacts;  // from the recording, by the real-data code
};

// Throws what the simulator and extract_contacts throw.
ProbedSurface probe_surface(const SurfaceCase& surface, const ExperimentSettings& settings,
                            std::uint64_t seed);

// Probes an already placed mesh (base frame) along `plan` with the given module offset.
ProbedSurface probe_mesh(const geom::Mesh& truth, sense::GridPlan plan, double module_offset_mm,
                         const ExperimentSettings& settings, std::uint64_t seed);

// Reconstruction of probed contacts and its evaluation against the truth. `error` is set
// (and `evaluation` empty) when the reconstruction could not be made, e.g. missing points.
struct SurfaceEvaluation {
  std::string method;
  std::optional<geom::Mesh> reconstruction;
  std::optional<eval::EvaluationResult> evaluation;
  // The same reconstruction aligned by ICP from the simulation's exact frame, C2M only:
  // the best case beside the chosen alignment (unset when --align oracle).
  std::optional<eval::EvaluationResult> oracle;
  std::string error;
};

SurfaceEvaluation reconstruct_and_evaluate(const geom::Mesh& truth,
                                           const std::vector<geom::Contact>& contacts,
                                           const std::string& method,
                                           const ExperimentSettings& settings);

// libeval's evaluate() with the experiments' sampling, seeds and --align rule. C2M needs a
// mesh reference (skipped for a cloud).
eval::EvaluationResult evaluate_aligned(const eval::Geometry& reference,
                                        const eval::Geometry& compared,
                                        const ExperimentSettings& settings);

// The best case beside it: ICP from the simulation's exact frame, C2M only (the other
// metrics would double the evaluation's cost for a column nobody compares).
eval::EvaluationResult evaluate_oracle(const eval::Geometry& reference,
                                       const eval::Geometry& compared,
                                       const ExperimentSettings& settings);

// {"name", "c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"} (stats_json objects),
// plus "alignment" ({"method", "rms_mm", "fallback", "tied_hypotheses", "tie_offset_mm"}),
// "oracle" ({"c2m", "alignment"}) when computed, and, on failure, "error".

nlohmann::json table_row_json(const std::string& name, const SurfaceEvaluation& e);

// The table's "alignment" summary from its rows: {"method", "placement_sigma_mm",
// "placement_sigma_deg", "rows", "fallbacks", "tied"}: how often the placement ICP was
// rejected for the automatic alignment, and how many rows had tied hypotheses.
nlohmann::json alignment_summary(const nlohmann::json& rows, const ExperimentSettings& settings);

// Markdown: per row the alignment used, its fallback, and C/M beside the oracle's.
std::string alignment_markdown(const nlohmann::json& rows);

// The experiments as functions: the commands parse their options into these structs, the
// pipeline's stages fill them from the configuration; each writes into settings.output and
// returns what it wrote. Throw InputError / Error as the commands report them.
struct Table51Options {
  ExperimentSettings settings;
  std::string method = "hermite";
  std::string compare_method = "thesis";  // "none": no second method
  std::string surfaces = "1,2,3,4,5";
  double surface2_offset = 20.0;
  bool keep_recordings = false;  // RUN/surfaceN/{recording.csv, plan.json, truth.stl}
  bool keep_truth = false;       // RUN/surfaceN/{plan.json, truth.stl} only
};
ExperimentFiles run_table51(const Table51Options& options);

struct SensitivityOptions {
  ExperimentSettings settings;
  std::string method = "hermite";
  std::string surfaces = "1,3,5";
  std::string spacings = "10,15,20,25,30";  // mm
  std::string tilts = "0,1,2,4";            // degrees
};
ExperimentFiles run_sensitivity(const SensitivityOptions& options);

struct Table52Options {
  ExperimentSettings settings;
  KinectViewSettings kinect;
  std::string method = "hermite";
  std::string surfaces = "1,2,3,4,5";
  std::string tactile_table;  // a table-5.1 table.json instead of probing here
  bool no_tactile = false;
};
ExperimentFiles run_table52(const Table52Options& options);

struct Table53Options {
  ExperimentSettings settings;
  KinectViewSettings kinect;
  std::string method = "hermite";
  std::string objects = "mug,shampoo,comb,aerosol";
  double probe_fraction = 0.5;  // of the short side probed (the top of a lying object)
};
ExperimentFiles run_table53(const Table53Options& options);

// tactile experiment active (experiment_active.cpp, issue 21): grid, random and active
// probing orders, C/M against the number of contacts. Writes active.json, active.md and
// active_<surface>.png.
struct ActiveOptions {
  ExperimentSettings settings;  // --eval-samples defaults to 5000 here
  std::string surfaces = "1,2,3,4,5,mug";
  int seeds = 5;                                              // settings.seed, seed + 1, ...
  std::vector<double> fractions = {0.4, 0.5, 0.6, 0.8, 1.0};  // checkpoints (of the grid)
  ActiveProbingOptions probing;  // seed grid, candidate step, tilt limit
  double gpis_step_mm = 2.0;     // lattice of the checkpoint reconstructions
  bool quick = false;
};
ExperimentFiles run_active(const ActiveOptions& options);
Command add_active_experiment(CLI::App& parent);

// A seed study of an experiment whose table.json has table_row_json rows (table-5.1,
// table-5.2, table-5.3; experiment_seed_study.cpp): run(settings) once per seed of the
// shard, with settings.seed and settings.output set, each summarised by its rows' metric
// means ("surface1 c2m mean", ...).
int run_experiment_seed_study(const SeedStudyOptions& study, const nlohmann::json& identity,
                              const ExperimentSettings& settings,
                              const std::function<ExperimentFiles(const ExperimentSettings&)>& run);

// The command of an experiment that takes --seeds / --shard / --part (added to `app`
// here): run(*options) once, or a seed study of it, with `name` ("table-5.1") in the
// study's identity.
template <class Options>
Command experiment_with_seed_study(CLI::App* app, std::shared_ptr<Options> options,
                                   const std::string& name,
                                   ExperimentFiles (*run)(const Options&)) {
  auto study = std::make_shared<SeedStudyOptions>();
  add_seed_study_options(*app, *study);
  return {app, [app, options, name, run, study] {
            if (!study->active()) return print_experiment_result(run(*options));
            return run_experiment_seed_study(*study, study_identity(*app, "experiment " + name),
                                             options->settings, [&](const ExperimentSettings& s) {
                                               Options one = *options;
                                               one.settings = s;
                                               return run(one);
                                             });
          }};
}

// "%g" of v: short numbers for tables and messages.
std::string format_number(double v);

// Prints a stage on stderr with the elapsed time.
void log_stage(const std::string& what);

}  // namespace tactile::cli

#pragma once
// The thesis' experiments as `tactile experiment` subcommands, one experiment_*.cpp each,
// and the stages they share: probe a ground-truth surface in simulation, extract the
// contacts with the real-data code (sense::extract_contacts, as `tactile reconstruct
// --recording` does), reconstruct, evaluate against the truth (libeval, automatic
// alignment). Kinect experiments (table-5.2, table-5.3) add their own file and a line in
// cmd_experiment.cpp.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "simulation_options.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/thesis_table.hpp"
#include "tactile/geom/mesh.hpp"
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
  // auto: libeval's automatic alignment (coarse + ICP); icp: ICP from the simulation's own
  // frame (the thesis' manual point pairs give such a start); best: both, the lower ICP
  // RMS kept (a periodic surface such as 5 can trap the coarse stage a period away).
  std::string align = "best";
};

// The --align values of the experiments: auto, icp, best (eval::AlignMethod names).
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
  std::string error;
};

SurfaceEvaluation reconstruct_and_evaluate(const geom::Mesh& truth,
                                           const std::vector<geom::Contact>& contacts,
                                           const std::string& method,
                                           const ExperimentSettings& settings);

// {"name", "c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"} (stats_json objects),
// plus "alignment" and, on failure, "error".
// libeval's evaluate() with the experiments' sampling, seeds and --align rule (auto, icp,
// or best of both by ICP RMS). C2M needs a mesh reference (skipped for a cloud).
eval::EvaluationResult evaluate_aligned(const eval::Geometry& reference,
                                        const eval::Geometry& compared,
                                        const ExperimentSettings& settings);

nlohmann::json table_row_json(const std::string& name, const SurfaceEvaluation& e);

// "%g" of v: short numbers for tables and messages.
std::string format_number(double v);

// Prints a stage on stderr with the elapsed time.
void log_stage(const std::string& what);

}  // namespace tactile::cli

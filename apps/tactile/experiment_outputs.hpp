#pragma once
// The files of one experiment run (`tactile experiment NAME -o RUN`): staged under
// temporary names and renamed into RUN/ together, so that a failed run leaves none of them,
// and listed as they are staged, so that a caller (the pipeline's report) learns what was
// written from the return value instead of probing file names.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactile/geom/atomic_file.hpp"

namespace tactile::cli {

// What a run wrote; file names are relative to the run folder.
struct ExperimentFiles {
  struct Table {
    std::string title;
    std::string markdown;  // e.g. "table-5.1.md"
    std::string json;      // e.g. "table.json"
  };
  struct Figure {
    std::string file;  // a PNG
    std::string caption;
  };
  struct MeshPair {  // a reconstruction and the ground truth it is measured against (STL)
    std::string name;
    std::string reconstruction;
    std::string truth;
  };
  std::vector<Table> tables;
  std::vector<Figure> figures;
  std::vector<MeshPair> meshes;
  std::string text;  // the Markdown of the (first) table, as printed on stdout
};

class ExperimentOutputs {
 public:
  using Writer = std::function<void(const std::string& tmp_path)>;

  // Creates the run folder.
  explicit ExperimentOutputs(const std::string& run_dir);

  // JSON_NAME and MD_NAME with the table's JSON and Markdown.
  void table(const std::string& title, const std::string& json_name, const nlohmann::json& json,
             const std::string& md_name, const std::string& markdown);
  void figure(const std::string& file, const std::string& caption, const Writer& write);
  // A mesh pair for the report's 3D view; both files must be staged with file() too.
  void mesh_pair(const std::string& name, const std::string& reconstruction,
                 const std::string& truth);
  // Any other file (a sub-folder is created); not listed.
  void file(const std::string& name, const Writer& write);

  // Renames every staged file into place and returns the listing.
  ExperimentFiles commit();

 private:
  std::string path(const std::string& name) const;

  std::string dir_;
  geom::StagedOutputs staged_;
  ExperimentFiles files_;
};

// What `tactile experiment NAME` does with a run's result: "done" on stderr, the table's
// Markdown on stdout, exit code 0.
int print_experiment_result(const ExperimentFiles& files);

}  // namespace tactile::cli

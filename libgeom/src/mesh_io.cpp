#include "tactile/geom/mesh_io.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <unordered_map>

#include "file_bytes.hpp"
#include "off_io.hpp"
#include "ply_io.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/file_extension.hpp"
#include "tactile/geom/file_view.hpp"
#include "tactile/geom/stl_io.hpp"
#include "vertex_index.hpp"

namespace tactile::geom {
namespace {

// ---------------------------------------------------------------------------------------
// Reading through assimp

// assimp messages may span lines; the CLI prints one line per error.
std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text.empty() ? "unknown assimp error" : text;
}

// Appends the triangles of assimp meshes to one indexed mesh, merging equal positions:
// assimp keeps vertices apart that differ in normal or texture coordinate only, which
// would cut the surface open along such seams.
class SceneMerger {
 public:
  explicit SceneMerger(const std::string& where) : where_(where) {}

  void add(const aiMesh& in) {
    std::vector<int> merged(in.mNumVertices);
    normals_complete_ = normals_complete_ && in.HasNormals();
    for (unsigned v = 0; v < in.mNumVertices; ++v) {
      const Eigen::Vector3d p(in.mVertices[v].x, in.mVertices[v].y, in.mVertices[v].z);
      if (!p.allFinite()) throw InputError(where_, "has a non-finite vertex coordinate");
      merged[v] = index_of(p);
      // Once a mesh lacked normals, normals_ no longer lines up with the vertices.
      if (normals_complete_) record_normal(merged[v], in.mNormals[v]);
    }
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
      const aiFace& face = in.mFaces[f];
      if (face.mNumIndices != 3) continue;  // a point or a line: not part of a surface
      Eigen::Vector3i t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= in.mNumVertices) {
          throw InputError(where_, "a face refers to a vertex that does not exist");
        }
        t[k] = merged[face.mIndices[k]];
      }
      mesh_.triangles.push_back(t);
    }
  }

  Mesh take() {
    if (normals_complete_ && !normals_conflict_) {
      mesh_.normals = std::move(normals_);
    }
    return std::move(mesh_);
  }

 private:
  int index_of(const Eigen::Vector3d& p) { return index_.index_of(p, mesh_.vertices); }

  void record_normal(int vertex, const aiVector3D& n) {
    const Eigen::Vector3d normal(n.x, n.y, n.z);
    if (static_cast<std::size_t>(vertex) == normals_.size()) {
      normals_.push_back(normal);
    } else if (normals_[vertex] != normal) {
      normals_conflict_ = true;  // one position, two normals: a crease, keep none
    }
  }

  const std::string& where_;
  Mesh mesh_;
  detail::VertexIndex index_;
  std::vector<Eigen::Vector3d> normals_;
  bool normals_complete_ = true;
  bool normals_conflict_ = false;
};

bool has_faces(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    if (mesh.mNumFaces > 0 && (mesh.mPrimitiveTypes & ~aiPrimitiveType_POINT) != 0) return true;
  }
  return false;
}

bool has_vertices(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    if (scene.mMeshes[m]->mNumVertices > 0) return true;
  }
  return false;
}

Mesh read_with_assimp(const std::string& path, const std::string& extension) {
  detail::check_readable_file(path);
  Assimp::Importer importer;
  if (extension.empty()) throw InputError(path, "unsupported mesh format (no file extension)");
  if (!importer.IsExtensionSupported(extension)) {
    throw InputError(path, "unsupported mesh format '" + extension + "'");
  }
  const aiScene* scene = importer.ReadFile(path, 0);  // imported as it stands
  if (scene == nullptr) {
    throw InputError(path, "cannot read mesh: " + one_line(importer.GetErrorString()));
  }
  if (!has_faces(*scene)) {
    throw InputError(path, has_vertices(*scene) ? "has no faces (a point cloud?)" : "no triangles");
  }
  // Validated first: an importer that read a malformed file into out-of-range face indices
  // made the later steps abort inside assimp (an OFF, found by fuzz_mesh_assimp, before OFF
  // got its own reader); now that is an error. Then triangulate and join only: no step that
  // moves, smooths or drops vertices.
  scene = importer.ApplyPostProcessing(aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                       aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    throw InputError(path, "cannot read mesh: " + one_line(importer.GetErrorString()));
  }
  SceneMerger merger(path);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) merger.add(*scene->mMeshes[m]);
  Mesh mesh = merger.take();
  if (mesh.triangles.empty()) throw InputError(path, "no triangles");
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Writing

void check_writable(const Mesh& mesh, const std::string& where) {
  if (mesh.triangles.empty()) throw InputError(where, "mesh has no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError(where, "vertex index " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int index = mesh.triangles[t][k];
      if (index < 0 || static_cast<std::size_t>(index) >= mesh.vertices.size()) {
        throw InputError(where, "triangle index " + std::to_string(t) + " refers to vertex index " +
                                    std::to_string(index) + ", but the mesh has " +
                                    std::to_string(mesh.vertices.size()) + " vertices");
      }
    }
  }
}

bool has_vertex_normals(const Mesh& mesh) {
  return !mesh.normals.empty() && mesh.normals.size() == mesh.vertices.size();
}

// %.17g in the C locale: 17 significant digits identify a double.
void append_double_text(std::string& out, double d) {
  char buffer[40];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, d, std::chars_format::general, 17);
  out.append(buffer, result.ptr);
}

void append_vector_line(std::string& out, const char* prefix, const Eigen::Vector3d& v) {
  out += prefix;
  for (int c = 0; c < 3; ++c) {
    out += ' ';
    append_double_text(out, v[c]);
  }
  out += '\n';
}

std::string obj_bytes(const Mesh& mesh) {
  const bool with_normals = has_vertex_normals(mesh);
  std::string out = "# written by tactile (units: mm)\n";
  out.reserve(mesh.vertices.size() * (with_normals ? 120 : 60) + mesh.triangles.size() * 30);
  for (const Eigen::Vector3d& v : mesh.vertices) append_vector_line(out, "v", v);
  if (with_normals) {
    for (const Eigen::Vector3d& n : mesh.normals) append_vector_line(out, "vn", n);
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string index = std::to_string(t[k] + 1);  // OBJ counts from 1
      out += ' ';
      out += index;
      if (with_normals) out += "//" + index;
    }
    out += '\n';
  }
  return out;
}

void write_bytes_atomically(const std::string& path, const std::string& bytes) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".stl") return read_stl(path);
  if (extension == ".ply") return detail::parse_ply(FileView(path).bytes(), path);
  if (extension == ".off") return detail::parse_off(FileView(path).bytes(), path);
  return read_with_assimp(path, extension);
}

Mesh parse_ply_mesh(std::string_view bytes, const std::string& name) {
  return detail::parse_ply(bytes, name);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".stl") {
    write_stl(path, mesh, StlFormat::Binary);
    return;
  }
  if (extension != ".ply" && extension != ".obj") {
    throw InputError(path, "unknown mesh format '" + extension + "' (write .stl, .ply or .obj)");
  }
  check_writable(mesh, path);
  if (has_vertex_normals(mesh)) {
    for (const Eigen::Vector3d& n : mesh.normals) {
      if (!n.allFinite()) throw InputError(path, "mesh has a non-finite normal");
    }
  }
  write_bytes_atomically(path, extension == ".ply" ? detail::ply_to_bytes(mesh) : obj_bytes(mesh));
}

void write_mesh_ply(const std::string& path, const Mesh& mesh,
                    const std::map<std::string, std::vector<double>>& vertex_scalars) {
  if (lowercase_extension(path) != ".ply") {
    throw InputError(path, "scalar fields are written to .ply only");
  }
  check_writable(mesh, path);
  for (const auto& [name, values] : vertex_scalars) {
    if (name.empty() || name.find_first_of(" \t\r\n,;") != std::string::npos) {
      throw InputError(path, "bad scalar field name '" + name + "'");
    }
    if (values.size() != mesh.vertices.size()) {
      throw InputError(path, "scalar field '" + name + "' has " + std::to_string(values.size()) +
                                 " values for " + std::to_string(mesh.vertices.size()) +
                                 " vertices");
    }
    for (double v : values) {
      if (!std::isfinite(v)) throw InputError(path, "scalar field '" + name + "' is not finite");
    }
  }
  if (has_vertex_normals(mesh)) {
    for (const Eigen::Vector3d& n : mesh.normals) {
      if (!n.allFinite()) throw InputError(path, "mesh has a non-finite normal");
    }
  }
  write_bytes_atomically(path, detail::ply_to_bytes(mesh, vertex_scalars));
}

}  // namespace tactile::geom

#pragma once
// Reads the points of a binary PLY cloud a block at a time, for clouds too large to hold
// (tactile eval --chunk). Only what is needed for that: the x, y, z of a vertex element
// with fixed-size rows (no list properties), little- or big-endian, any scalar types;
// every other property is skipped. The values are those read_cloud gives for the same
// file (same scale, same checks and messages), point for point. doc/formats.md.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace tactile::eval {

class PlyChunkReader {
 public:
  // Opens `path` and reads its header. Throws InputError(path, ...) for an unreadable
  // file, a bad header, an ASCII PLY, a vertex element with list properties or without
  // x, y, z, elements with lists before the vertices, a file too short for its vertices,
  // or a scale that is not finite and > 0.
  explicit PlyChunkReader(const std::string& path, double scale = 1.0);

  std::size_t size() const { return count_; }     // points in the file
  std::size_t position() const { return next_; }  // points read so far
  // Whether x, y and z are stored as float32 and the scale is 1, so that every point read
  // is exactly a float.
  bool coordinates_are_float() const { return floats_; }

  // The next min(max_points, size() - position()) points, mm, into `points` (resized);
  // returns how many (0 at the end). Throws InputError(path, "point I has a non-finite
  // coordinate") or ("point I overflows when scaled by S") as read_cloud does, and for a
  // read error.
  std::size_t read(std::size_t max_points, std::vector<Eigen::Vector3d>& points);
  void rewind() { next_ = 0; }

 private:
  std::string path_;
  std::ifstream file_;
  double scale_ = 1.0;
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  std::uint64_t body_ = 0;  // file offset of the first vertex row
  std::size_t stride_ = 0;  // bytes a row
  std::size_t offset_[3] = {0, 0, 0};
  int type_[3] = {0, 0, 0};  // geom::PlyType of x, y, z
  bool swap_ = false;
  bool floats_ = false;
  std::vector<unsigned char> rows_;
};

}  // namespace tactile::eval

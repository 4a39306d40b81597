// PCD -> PointCloud through PCL's reader (the only cloud reader that includes PCL), from
// memory: the bytes are validated first (pcd_header.cpp), then PCL decodes them into a
// pcl::PCLPointCloud2, whose fields are copied out whatever their types.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <mutex>
#include <set>
#include <sstream>

#include "pcd_header.hpp"
#include "ply_header.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using detail::PcdData;
using detail::PcdHeader;

// PCL prints its warnings and errors on the console; the toolkit reports its own.
void silence_pcl() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

double field_value(const std::uint8_t* p, std::uint8_t datatype) {
  const auto load = [p](auto value) {
    std::memcpy(&value, p, sizeof value);
    return static_cast<double>(value);
  };
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return load(std::int8_t{});
    case pcl::PCLPointField::UINT8:
      return load(std::uint8_t{});
    case pcl::PCLPointField::INT16:
      return load(std::int16_t{});
    case pcl::PCLPointField::UINT16:
      return load(std::uint16_t{});
    case pcl::PCLPointField::INT32:
      return load(std::int32_t{});
    case pcl::PCLPointField::UINT32:
      return load(std::uint32_t{});
    case pcl::PCLPointField::INT64:
      return load(std::int64_t{});
    case pcl::PCLPointField::UINT64:
      return load(std::uint64_t{});
    case pcl::PCLPointField::FLOAT32:
      return load(float{});
    case pcl::PCLPointField::FLOAT64:
      return load(double{});
    default:
      return 0.0;  // not reached: pcd_header.cpp admits only the types above
  }
}

std::size_t datatype_size(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32:
      return 4;
    case pcl::PCLPointField::INT64:
    case pcl::PCLPointField::UINT64:
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

// How one PCL field maps onto the cloud.
struct FieldTarget {
  const pcl::PCLPointField* field;
  enum Kind { kCoordinate, kNormal, kScalars, kPackedColor } kind;
  int axis = 0;                               // coordinate or normal component
  std::vector<std::vector<double>*> columns;  // kScalars: one per count; kPackedColor: r g b [a]
};

std::vector<FieldTarget> field_targets(const pcl::PCLPointCloud2& blob, geom::PointCloud* cloud,
                                       const std::string& name) {
  const char* axes[3] = {"x", "y", "z"};
  const char* normal_names[3] = {"normal_x", "normal_y", "normal_z"};
  int normals_found = 0;
  for (const pcl::PCLPointField& f : blob.fields) {
    for (const char* n : normal_names) normals_found += (f.name == n && f.count == 1);
  }
  const bool has_normals = normals_found == 3;
  std::vector<FieldTarget> targets;
  std::set<std::string> used;
  const auto add_column = [&](FieldTarget& t, const std::string& column) {
    if (!used.insert(column).second) {
      throw InputError(
          name, "two fields give the scalar field '" + detail::printable_excerpt(column) + "'");
    }
    t.columns.push_back(&cloud->scalars[column]);
  };
  for (const pcl::PCLPointField& f : blob.fields) {
    if (f.name == "_") continue;  // PCL's padding
    FieldTarget t{&f, FieldTarget::kScalars, 0, {}};
    bool placed = false;
    for (int k = 0; k < 3 && !placed; ++k) {
      if (f.name == axes[k] && f.count == 1) {
        t.kind = FieldTarget::kCoordinate, t.axis = k, placed = true;
      } else if (has_normals && f.name == normal_names[k]) {
        t.kind = FieldTarget::kNormal, t.axis = k, placed = true;
      }
    }
    if (!placed && (f.name == "rgb" || f.name == "rgba") && f.count == 1 &&
        datatype_size(f.datatype) == 4) {
      // PCL packs colour as the bytes of one 32-bit value 0xAARRGGBB.
      t.kind = FieldTarget::kPackedColor;
      for (const char* c : {"red", "green", "blue"}) add_column(t, c);
      if (f.name == "rgba") add_column(t, "alpha");
      placed = true;
    }
    if (!placed) {
      for (std::uint32_t c = 0; c < f.count; ++c) {
        add_column(t, f.count == 1 ? f.name : f.name + "_" + std::to_string(c));
      }
    }
    targets.push_back(std::move(t));
  }
  return targets;
}

void check_blob_layout(const pcl::PCLPointCloud2& blob, const PcdHeader& header,
                       const std::string& name) {
  // PCL's view of the file must be the one that was validated; anything else is refused
  // rather than read out of bounds.
  const std::uint64_t n = static_cast<std::uint64_t>(blob.width) * blob.height;
  bool ok = n == header.points && blob.point_step == header.point_size() &&
            blob.data.size() >= n * blob.point_step &&
            blob.row_step == blob.point_step * blob.width;
  for (const pcl::PCLPointField& f : blob.fields) {
    ok = ok && datatype_size(f.datatype) > 0 &&
         f.offset + std::uint64_t{f.count} * datatype_size(f.datatype) <= blob.point_step;
  }
  if (!ok) throw InputError(name, "PCL reads the file differently from its header");
}

geom::PointCloud blob_to_cloud(const pcl::PCLPointCloud2& blob, const std::string& name) {
  geom::PointCloud cloud;
  std::vector<FieldTarget> targets = field_targets(blob, &cloud, name);
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  const bool has_normals = std::any_of(targets.begin(), targets.end(), [](const FieldTarget& t) {
    return t.kind == FieldTarget::kNormal;
  });
  cloud.points.resize(n, Eigen::Vector3d::Zero());
  if (has_normals) cloud.normals.resize(n, Eigen::Vector3d::Zero());
  for (FieldTarget& t : targets) {
    for (std::vector<double>* column : t.columns) column->resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* point = blob.data.data() + i * blob.point_step;
    for (const FieldTarget& t : targets) {
      const std::uint8_t* p = point + t.field->offset;
      switch (t.kind) {
        case FieldTarget::kCoordinate:
          cloud.points[i][t.axis] = field_value(p, t.field->datatype);
          break;
        case FieldTarget::kNormal:
          cloud.normals[i][t.axis] = field_value(p, t.field->datatype);
          break;
        case FieldTarget::kPackedColor: {
          std::uint32_t bits;
          std::memcpy(&bits, p, sizeof bits);
          for (std::size_t c = 0; c < t.columns.size(); ++c) {
            const int shift = c < 3 ? 16 - 8 * static_cast<int>(c) : 24;  // r g b, then a
            (*t.columns[c])[i] = static_cast<double>((bits >> shift) & 0xffu);
          }
          break;
        }
        case FieldTarget::kScalars: {
          const std::size_t size = datatype_size(t.field->datatype);
          for (std::size_t c = 0; c < t.columns.size(); ++c) {
            (*t.columns[c])[i] = field_value(p + c * size, t.field->datatype);
          }
          break;
        }
      }
    }
  }
  return cloud;
}

pcl::PCLPointCloud2 read_with_pcl(const std::string& bytes, const PcdHeader& header,
                                  const std::string& name) {
  silence_pcl();
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int data_type = 0;
  unsigned int data_idx = 0;
  // Only the validated header goes to readHeader: PCL would otherwise keep parsing the
  // data as header lines until one fails to look like a keyword.
  std::istringstream header_stream(bytes.substr(0, header.data_offset));
  if (reader.readHeader(header_stream, blob, origin, orientation, version, data_type, data_idx) <
      0) {
    throw InputError(name, "PCL rejects the header");
  }
  const int expected_type = header.data == PcdData::kAscii    ? 0
                            : header.data == PcdData::kBinary ? 1
                                                              : 2;
  if (data_type != expected_type || data_idx != header.data_offset) {
    throw InputError(name, "PCL reads the header differently");
  }
  check_blob_layout(blob, header, name);
  int rc = 0;
  if (header.data == PcdData::kAscii) {
    std::istringstream body(bytes.substr(header.data_offset));
    rc = reader.readBodyASCII(body, blob, version);
  } else {
    rc = reader.readBodyBinary(reinterpret_cast<const unsigned char*>(bytes.data()), blob, version,
                               header.data == PcdData::kBinaryCompressed, data_idx);
  }
  if (rc < 0) throw InputError(name, "PCL cannot decode the point data");
  check_blob_layout(blob, header, name);
  return blob;
}

}  // namespace

geom::PointCloud parse_pcd_cloud(const std::string& bytes, const std::string& name) {
  const PcdHeader header = detail::parse_pcd_header(bytes, name);
  detail::check_pcd_body(bytes, header, name);
  if (header.points == 0) return {};
  try {
    return blob_to_cloud(read_with_pcl(bytes, header, name), name);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // PCL throws e.g. pcl::IOException or std::bad_alloc on input it cannot handle.
    throw InputError(name, "PCL: " + detail::printable_excerpt(e.what(), 120));
  }
}

}  // namespace tactile::eval

#include "tactile/geom/cad_export.hpp"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESData_IGESWriter.hxx>
#include <IGESSelect_WorkLibrary.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Precision.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <XSControl_WorkSession.hxx>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <ostream>
#include <utility>

#include "file_bytes.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/file_extension.hpp"

namespace tactile::geom {
namespace {

// ---------------------------------------------------------------------------------------
// Quiet OpenCASCADE

// While alive, OpenCASCADE's default messenger has no printers, so the translators'
// banners and statistics do not reach the console; the printers come back afterwards.
class QuietOpenCascade {
 public:
  QuietOpenCascade() : messenger_(Message::DefaultMessenger()), saved_(messenger_->Printers()) {
    messenger_->ChangePrinters().Clear();
  }
  ~QuietOpenCascade() { messenger_->ChangePrinters() = saved_; }
  QuietOpenCascade(const QuietOpenCascade&) = delete;
  QuietOpenCascade& operator=(const QuietOpenCascade&) = delete;

 private:
  Handle(Message_Messenger) messenger_;
  Message_SequenceOfPrinters saved_;
};

// Runs `body`, turning OpenCASCADE's exceptions into one InputError about `where`.
template <class Body>
auto guarded(const std::string& where, const std::string& context, Body&& body) {
  try {
    return body();
  } catch (const Standard_Failure& failure) {
    const char* message = failure.GetMessageString();
    throw InputError(where, context + " rejected by OpenCASCADE: " +
                                (message && *message ? message : failure.DynamicType()->Name()));
  }
}

// ---------------------------------------------------------------------------------------
// NurbsSurface <-> Geom_BSplineSurface

// A flat knot vector as OpenCASCADE stores it: distinct values and their multiplicities.
struct DistinctKnots {
  std::vector<double> values;
  std::vector<int> multiplicities;
};

DistinctKnots distinct_knots(const std::vector<double>& flat) {
  DistinctKnots out;
  for (double k : flat) {
    if (!out.values.empty() && out.values.back() == k) {
      ++out.multiplicities.back();
    } else {
      out.values.push_back(k);
      out.multiplicities.push_back(1);
    }
  }
  return out;
}

TColStd_Array1OfReal to_array(const std::vector<double>& v) {
  TColStd_Array1OfReal a(1, static_cast<int>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a(static_cast<int>(i) + 1) = v[i];
  return a;
}

TColStd_Array1OfInteger to_array(const std::vector<int>& v) {
  TColStd_Array1OfInteger a(1, static_cast<int>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a(static_cast<int>(i) + 1) = v[i];
  return a;
}

// Same degrees, knots, poles and weights. OpenCASCADE indexes poles (u index, v index)
// from 1, which is our point_at(i, j) shifted by one.
Handle(Geom_BSplineSurface) to_opencascade(const NurbsSurface& patch) {
  TColgp_Array2OfPnt poles(1, patch.count_u(), 1, patch.count_v());
  TColStd_Array2OfReal weights(1, patch.count_u(), 1, patch.count_v());
  for (int i = 0; i < patch.count_u(); ++i) {
    for (int j = 0; j < patch.count_v(); ++j) {
      const Eigen::Vector3d& p = patch.point_at(i, j);
      poles(i + 1, j + 1) = gp_Pnt(p.x(), p.y(), p.z());
      weights(i + 1, j + 1) = patch.weight_at(i, j);
    }
  }
  const DistinctKnots u = distinct_knots(patch.knots_u());
  const DistinctKnots v = distinct_knots(patch.knots_v());
  return new Geom_BSplineSurface(poles, weights, to_array(u.values), to_array(v.values),
                                 to_array(u.multiplicities), to_array(v.multiplicities),
                                 patch.degree_u(), patch.degree_v());
}

std::vector<double> flat_knots(const TColStd_Array1OfReal& sequence) {
  std::vector<double> knots;
  for (int i = sequence.Lower(); i <= sequence.Upper(); ++i) knots.push_back(sequence(i));
  return knots;
}

NurbsSurface from_opencascade(const Geom_BSplineSurface& surface) {
  const int count_u = surface.NbUPoles();
  const int count_v = surface.NbVPoles();
  TColStd_Array1OfReal knots_u(1, count_u + surface.UDegree() + 1);
  TColStd_Array1OfReal knots_v(1, count_v + surface.VDegree() + 1);
  surface.UKnotSequence(knots_u);
  surface.VKnotSequence(knots_v);
  const bool rational = surface.IsURational() || surface.IsVRational();
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int i = 1; i <= count_u; ++i) {
    for (int j = 1; j <= count_v; ++j) {
      const gp_Pnt& p = surface.Pole(i, j);
      points.emplace_back(p.X(), p.Y(), p.Z());
      weights.push_back(rational ? surface.Weight(i, j) : 1.0);
    }
  }
  return NurbsSurface(surface.UDegree(), surface.VDegree(), flat_knots(knots_u),
                      flat_knots(knots_v), count_u, count_v, std::move(points), std::move(weights));
}

// The B-spline under a face, or null for other surface types.
Handle(Geom_BSplineSurface) bspline_of(const TopoDS_Face& face) {
  Handle(Geom_Surface) surface = BRep_Tool::Surface(face);
  while (auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(surface)) {
    surface = trimmed->BasisSurface();
  }
  Handle(Geom_BSplineSurface) bspline = Handle(Geom_BSplineSurface)::DownCast(surface);
  if (bspline.IsNull()) return bspline;
  if (bspline->IsUPeriodic() || bspline->IsVPeriodic()) {
    bspline = Handle(Geom_BSplineSurface)::DownCast(bspline->Copy());
    if (bspline->IsUPeriodic()) bspline->SetUNotPeriodic();
    if (bspline->IsVPeriodic()) bspline->SetVNotPeriodic();
  }
  return bspline;
}

// One untrimmed face per patch, bounded by its parameter rectangle.
std::vector<TopoDS_Face> faces_of(const std::vector<NurbsSurface>& patches,
                                  const std::string& where) {
  if (patches.empty()) throw InputError(where, "no patches to write");
  std::vector<TopoDS_Face> faces;
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const std::string context = "patch " + std::to_string(k);
    faces.push_back(guarded(where, context, [&] {
      BRepBuilderAPI_MakeFace make(to_opencascade(patches[k]), Precision::Confusion());
      if (!make.IsDone()) throw InputError(where, context + ": OpenCASCADE cannot make a face");
      return make.Face();
    }));
  }
  return faces;
}

// ---------------------------------------------------------------------------------------
// Files

// OpenCASCADE prints reals with 10 (IGES) or 13 (STEP) significant digits by default; 17
// recover every double. '#' keeps the decimal point both formats require ("1.0000...").
// Zero suppression must stay off: OpenCASCADE's only looks at the first 16 characters
// and would cut longer numbers short.
constexpr const char* kExactRealFormat = "%#.17G";

// OpenCASCADE formats each real into a 24-byte buffer. "%#.17G" needs 25 for a negative
// number with a three-digit exponent, so such values are refused before writing.
constexpr double kSmallestWritable = 1e-99;
constexpr double kLargestWritable = 1e99;

void check_writable_value(double value, std::size_t patch, const char* what,
                          const std::string& where) {
  const double magnitude = std::fabs(value);
  if (value == 0.0 || (magnitude >= kSmallestWritable && magnitude <= kLargestWritable)) return;
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  throw InputError(where, "patch " + std::to_string(patch) + " has a " + what + " (" + text +
                              ") that is neither 0 nor of magnitude 1e-99 to 1e99");
}

void check_writable_values(const std::vector<NurbsSurface>& patches, const std::string& where) {
  for (std::size_t k = 0; k < patches.size(); ++k) {
    for (const Eigen::Vector3d& p : patches[k].points()) {
      for (int c = 0; c < 3; ++c) check_writable_value(p[c], k, "coordinate", where);
    }
    for (double w : patches[k].weights()) check_writable_value(w, k, "weight", where);
    for (double t : patches[k].knots_u()) check_writable_value(t, k, "knot", where);
    for (double t : patches[k].knots_v()) check_writable_value(t, k, "knot", where);
  }
}

void write_iges_stream(std::ostream& out, const std::string& path,
                       const std::vector<TopoDS_Face>& faces) {
  IGESControl_Controller::Init();
  Interface_Static::SetCVal("write.iges.unit", "MM");
  Interface_Static::SetCVal("write.iges.brep.mode", "Faces");
  IGESControl_Writer writer("MM", 0);  // 0: faces (entities 144 on 128), not BRep solids
  for (const TopoDS_Face& face : faces) writer.AddShape(face);
  writer.ComputeModel();
  IGESData_GlobalSection global = writer.Model()->GlobalSection();
  global.SetFileName(
      new TCollection_HAsciiString(std::filesystem::path(path).filename().string().c_str()));
  writer.Model()->SetGlobalSection(global);
  // What IGESControl_Writer::Write does, with an exact float format.
  IGESData_IGESWriter iges(writer.Model());
  iges.FloatWriter().SetFormat(kExactRealFormat);
  iges.SendModel(IGESSelect_WorkLibrary::DefineProtocol());
  if (!iges.Print(out)) throw Error(path, "OpenCASCADE could not write the IGES file");
}

void write_step_stream(std::ostream& out, const std::string& path,
                       const std::vector<TopoDS_Face>& faces) {
  STEPControl_Controller::Init();
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  for (const TopoDS_Face& face : faces) builder.Add(compound, face);
  STEPControl_Writer writer;
  if (writer.Transfer(compound, STEPControl_AsIs) != IFSelect_RetDone) {
    throw Error(path, "OpenCASCADE could not translate the patches to STEP");
  }
  // What STEPControl_Writer::Write does, with an exact float format.
  StepData_StepWriter step(writer.Model());
  step.FloatWriter().SetFormat(kExactRealFormat);
  step.SendModel(Handle(StepData_Protocol)::DownCast(writer.WS()->Protocol()));
  if (!step.Print(out)) throw Error(path, "OpenCASCADE could not write the STEP file");
}

using StreamWriter = std::function<void(std::ostream& out, const std::string& path,
                                        const std::vector<TopoDS_Face>& faces)>;

void write_cad(const std::string& path, const std::vector<NurbsSurface>& patches,
               const StreamWriter& write) {
  QuietOpenCascade quiet;
  check_writable_values(patches, path);
  const std::vector<TopoDS_Face> faces = faces_of(patches, path);
  write_file_atomically(
      path, [&](std::ostream& out) { guarded(path, "file", [&] { write(out, path, faces); }); });
}

template <class Reader>
TopoDS_Shape read_shape(Reader& reader, const std::string& path, const char* format) {
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone) {
    throw InputError(path, std::string("cannot read ") + format + " file");
  }
  // The IGES reader accepts any text and finds nothing in it.
  if (reader.Model().IsNull() || reader.Model()->NbEntities() == 0) {
    throw InputError(path, std::string("cannot read ") + format + " file: no entities in it");
  }
  reader.TransferRoots();
  return reader.OneShape();
}

TopoDS_Shape read_cad_shape(const std::string& path) {
  const std::string extension = lowercase_extension(path);
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  if (extension == ".igs" || extension == ".iges") {
    IGESControl_Controller::Init();
    // Keep surfaces as written: no splitting at C0 knots to raise continuity.
    Interface_Static::SetIVal("read.iges.bspline.continuity", 0);
    IGESControl_Reader reader;
    return read_shape(reader, path, "IGES");
  }
  if (extension == ".stp" || extension == ".step") {
    STEPControl_Controller::Init();
    STEPControl_Reader reader;
    return read_shape(reader, path, "STEP");
  }
  throw InputError(path, "unknown CAD format '" + extension + "' (use .igs, .iges, .stp or .step)");
}

}  // namespace

void write_iges(const std::string& path, const std::vector<NurbsSurface>& patches) {
  write_cad(path, patches, write_iges_stream);
}

void write_step(const std::string& path, const std::vector<NurbsSurface>& patches) {
  write_cad(path, patches, write_step_stream);
}

std::vector<NurbsSurface> read_cad_surfaces(const std::string& path) {
  QuietOpenCascade quiet;
  detail::check_readable_file(path);
  const TopoDS_Shape shape = guarded(path, "file", [&] { return read_cad_shape(path); });
  std::vector<NurbsSurface> surfaces;
  std::size_t other_faces = 0;
  for (TopExp_Explorer it(shape, TopAbs_FACE); it.More(); it.Next()) {
    const Handle(Geom_BSplineSurface) bspline = bspline_of(TopoDS::Face(it.Current()));
    if (bspline.IsNull()) {
      ++other_faces;
      continue;
    }
    try {
      surfaces.push_back(from_opencascade(*bspline));
    } catch (const InputError& e) {
      throw InputError(path, "surface " + std::to_string(surfaces.size()) + ": " + e.reason());
    }
  }
  if (surfaces.empty()) {
    throw InputError(path, "contains no B-spline surface (" + std::to_string(other_faces) +
                               " faces of other types)");
  }
  return surfaces;
}

std::vector<Eigen::Vector3d> evaluate_with_opencascade(const NurbsSurface& patch,
                                                       const std::vector<Eigen::Vector2d>& uv) {
  const Handle(Geom_BSplineSurface) surface =
      guarded("NURBS patch", "patch", [&] { return to_opencascade(patch); });
  std::vector<Eigen::Vector3d> points;
  points.reserve(uv.size());
  for (const Eigen::Vector2d& p : uv) {
    gp_Pnt s;
    surface->D0(p.x(), p.y(), s);
    points.emplace_back(s.X(), s.Y(), s.Z());
  }
  return points;
}

}  // namespace tactile::geom

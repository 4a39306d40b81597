// libeval is built up file by file; this translation unit keeps the archive non-empty.
namespace tactile::eval {
const char* library_name() { return "tactile::eval"; }
}  // namespace tactile::eval

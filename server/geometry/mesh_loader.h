// graspd/server/geometry/mesh_loader.h: STL, OBJ and PLY meshes from bytes or files.
//
// What. ParseMeshBytes reads a raw triangle mesh with assimp (polygons are triangulated,
// points and lines dropped, node transforms applied); LoadMeshFrom{Bytes,File} then run
// ValidateAndRepairMesh (mesh_validation.h). Before assimp sees the data, the declared sizes
// are checked against the limits so that a hostile header cannot make it allocate: the
// triangle count of a binary STL (and that it matches the byte count), the element counts of
// a PLY header, the number of face lines of an OBJ, and the total byte count.
// Positions are read as given and multiplied by the caller's scale_to_m (1: the file is in
// metres): graspd does not guess units (the validation's extent limits, applied after the
// scaling, catch millimetre files and say so). assimp stores positions as single-precision
// floats: about 7 significant digits, 0.1 um on a 1 m object.
// Errors. Data beyond a size limit (bytes; a binary STL's triangle count that matches its
// size; PLY element counts its data can hold; OBJ face lines; the parsed triangle count)
// throws MeshTooLargeError; malformed data (including a header that claims more than its
// bytes can hold) throws plain std::invalid_argument.
// Thread-safe: each call uses its own assimp importer.
// Known issue: Debian's assimp 5.2 leaks about 1.3 KB (the mesh it was filling) each time its
// ASCII STL or PLY reader throws on malformed text; binary STL never reaches that path (the
// header checks above reject inconsistent files first).
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "server/geometry/mesh.h"
#include "server/geometry/mesh_validation.h"

namespace graspd::geometry {

enum class MeshFormat { kStl, kObj, kPly };

// Mesh data beyond a size limit, as opposed to malformed: the input may be fine, the server
// will not take that much (a service answers RESOURCE_EXHAUSTED, not INVALID_ARGUMENT). A
// std::invalid_argument, so that callers that only need "refused" catch both alike.
class MeshTooLargeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The format of mesh bytes from their content: a binary STL (its 84-byte header counts
// exactly the 50-byte triangles that follow), an ASCII STL ("solid"), a PLY ("ply" line) or
// an OBJ (its first statement an OBJ keyword such as v, f, o, g or mtllib).
// @throws std::invalid_argument naming `source` when the bytes look like none of them.
MeshFormat GuessMeshFormat(std::string_view bytes, std::string_view source = "mesh bytes");

// "stl", ".STL", "obj", "ply" (case-insensitive, optional leading dot).
// @throws std::invalid_argument naming the hint and the accepted formats.
MeshFormat ParseMeshFormat(std::string_view hint);
std::string_view MeshFormatName(MeshFormat format);

// The raw mesh as the file describes it; `source` names it in messages.
// @throws std::invalid_argument if the data is empty, too large for the limits, claims more
//         triangles than max_triangles, is truncated, or cannot be parsed (assimp's reason is
//         quoted), or holds no triangles.
TriangleMesh ParseMeshBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                            std::string_view source = "mesh bytes");

// ParseMeshBytes, every position multiplied by `scale_to_m` (the file's unit in metres,
// finite and > 0), then ValidateAndRepairMesh (its limits are in metres).
// @throws std::invalid_argument as both do, or for a bad scale.
ValidatedMesh LoadMeshFromBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                                std::string_view source = "mesh bytes", double scale_to_m = 1.0);

// The format comes from `format` or else the file extension.
// @throws std::invalid_argument if the file cannot be read, and as LoadMeshFromBytes.
ValidatedMesh LoadMeshFromFile(const std::filesystem::path& path, const MeshLimits& limits,
                               std::optional<MeshFormat> format = std::nullopt);

}  // namespace graspd::geometry

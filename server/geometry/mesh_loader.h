// graspd/server/geometry/mesh_loader.h: STL, OBJ and PLY meshes from bytes or files.
//
// What. ParseMeshBytes reads a raw triangle mesh with assimp (polygons are triangulated,
// points and lines dropped, node transforms applied); LoadMeshFrom{Bytes,File} then run
// ValidateAndRepairMesh (mesh_validation.h). Before assimp sees the data, the declared sizes
// are checked against the limits so that a hostile header cannot make it allocate: the
// triangle count of a binary STL (and that it matches the byte count), the element counts of
// a PLY header, the number of face lines of an OBJ, and the total byte count.
// Positions are read as given, in metres: graspd does not guess units (the validation's
// extent limits catch millimetre files and say so). assimp stores positions as
// single-precision floats: about 7 significant digits, 0.1 um on a 1 m object.
// Thread-safe: each call uses its own assimp importer.
// Known issue: Debian's assimp 5.2 leaks about 1.3 KB (the mesh it was filling) each time its
// ASCII STL or PLY reader throws on malformed text; binary STL never reaches that path (the
// header checks above reject inconsistent files first).
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>

#include "server/geometry/mesh.h"
#include "server/geometry/mesh_validation.h"

namespace graspd::geometry {

enum class MeshFormat { kStl, kObj, kPly };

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

// ParseMeshBytes followed by ValidateAndRepairMesh.
// @throws std::invalid_argument as both do.
ValidatedMesh LoadMeshFromBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                                std::string_view source = "mesh bytes");

// The format comes from `format` or else the file extension.
// @throws std::invalid_argument if the file cannot be read, and as LoadMeshFromBytes.
ValidatedMesh LoadMeshFromFile(const std::filesystem::path& path, const MeshLimits& limits,
                               std::optional<MeshFormat> format = std::nullopt);

}  // namespace graspd::geometry

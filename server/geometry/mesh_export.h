// graspd/server/geometry/mesh_export.h: a triangle mesh as STL, OBJ or PLY bytes.
//
// What. Writers for handing tessellations to clients and viewers, and for the tests, which
// round-trip meshes through the loader. Binary STL stores single-precision floats (about
// 7 significant digits); the ASCII writers print 17 significant digits (exact for doubles;
// the loader's assimp reads them back as floats). Units: metres, object frame O.
#pragma once

#include <string>

#include "server/geometry/mesh.h"

namespace graspd::geometry {

std::string WriteBinaryStl(const TriangleMesh& mesh);
std::string WriteAsciiStl(const TriangleMesh& mesh);
std::string WriteObj(const TriangleMesh& mesh);
std::string WriteAsciiPly(const TriangleMesh& mesh);

}  // namespace graspd::geometry

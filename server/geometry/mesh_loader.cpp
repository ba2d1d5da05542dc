#include "server/geometry/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/mesh.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "server/common/check.h"

namespace graspd::geometry {
namespace {

std::string Lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool StartsWithWord(std::string_view bytes, std::string_view word) {
  std::size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i])) != 0)
    ++i;
  return bytes.substr(i, word.size()) == word;
}

void CheckStlHeader(std::string_view bytes, const MeshLimits& limits, const std::string& name) {
  if (bytes.size() >= 84) {
    std::uint32_t claimed = 0;
    std::memcpy(&claimed, bytes.data() + 80, sizeof claimed);  // little-endian by the format
    const std::uint64_t needed = 84 + 50 * static_cast<std::uint64_t>(claimed);
    if (needed == bytes.size()) {
      GRASPD_CHECK_ARG(
          claimed <= limits.max_triangles,
          name + ": the binary STL claims " + std::to_string(claimed) +
              " triangles, more than max_triangles = " + std::to_string(limits.max_triangles));
      return;
    }
    if (StartsWithWord(bytes, "solid")) return;  // ASCII STL; assimp parses and we count after
    GRASPD_CHECK_ARG(
        claimed <= limits.max_triangles,
        name + ": the binary STL header claims " + std::to_string(claimed) +
            " triangles, more than max_triangles = " + std::to_string(limits.max_triangles));
    ThrowInvalidArgument(name + ": the binary STL header claims " + std::to_string(claimed) +
                         " triangles, which need " + std::to_string(needed) +
                         " bytes, but the data has " + std::to_string(bytes.size()) +
                         " bytes (truncated, or not an STL file)");
  }
  GRASPD_CHECK_ARG(StartsWithWord(bytes, "solid"),
                   name + ": " + std::to_string(bytes.size()) +
                       " bytes are too short for a binary STL (84-byte header) and do not "
                       "start with \"solid\" (ASCII STL)");
}

void CheckPlyHeader(std::string_view bytes, const MeshLimits& limits, const std::string& name) {
  GRASPD_CHECK_ARG(bytes.substr(0, 3) == "ply",
                   name + ": not a PLY file (it does not start with \"ply\")");
  const std::size_t end = bytes.find("end_header");
  GRASPD_CHECK_ARG(end != std::string_view::npos && end < 65536,
                   name + ": the PLY header has no end_header line in its first 64 KiB");
  const std::string_view header = bytes.substr(0, end);
  std::size_t pos = 0;
  while (pos < header.size()) {
    std::size_t eol = header.find('\n', pos);
    if (eol == std::string_view::npos) eol = header.size();
    const std::string line(header.substr(pos, eol - pos));
    pos = eol + 1;
    char element[32] = {0};
    unsigned long long count = 0;
    if (std::sscanf(line.c_str(), "element %31s %llu", element, &count) != 2) continue;
    const std::string kind = element;
    if (kind == "face") {
      GRASPD_CHECK_ARG(
          count <= limits.max_triangles,
          name + ": the PLY header claims " + std::to_string(count) +
              " faces, more than max_triangles = " + std::to_string(limits.max_triangles));
    } else if (kind == "vertex") {
      GRASPD_CHECK_ARG(
          count <= 3 * static_cast<unsigned long long>(limits.max_triangles),
          name + ": the PLY header claims " + std::to_string(count) +
              " vertices, more than 3 max_triangles = " + std::to_string(3 * limits.max_triangles));
    }
  }
}

void CheckObjFaceCount(std::string_view bytes, const MeshLimits& limits, const std::string& name) {
  std::size_t faces = 0;
  bool line_start = true;
  for (std::size_t i = 0; i + 1 < bytes.size(); ++i) {
    if (line_start && bytes[i] == 'f' && (bytes[i + 1] == ' ' || bytes[i + 1] == '\t')) ++faces;
    line_start = bytes[i] == '\n';
  }
  GRASPD_CHECK_ARG(
      faces <= limits.max_triangles,
      name + ": the OBJ data has " + std::to_string(faces) +
          " face lines, more than max_triangles = " + std::to_string(limits.max_triangles));
}

void AppendNode(const aiScene& scene, const aiNode& node, TriangleMesh& out,
                std::size_t* dropped_primitives) {
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::int32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out.vertices.emplace_back(static_cast<double>(p.x), static_cast<double>(p.y),
                                static_cast<double>(p.z));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++*dropped_primitives;
        continue;
      }
      out.triangles.push_back({base + static_cast<std::int32_t>(face.mIndices[0]),
                               base + static_cast<std::int32_t>(face.mIndices[1]),
                               base + static_cast<std::int32_t>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNode(scene, *node.mChildren[c], out, dropped_primitives);
  }
}

}  // namespace

MeshFormat ParseMeshFormat(std::string_view hint) {
  std::string h = Lower(hint);
  if (!h.empty() && h.front() == '.') h.erase(0, 1);
  if (h == "stl") return MeshFormat::kStl;
  if (h == "obj") return MeshFormat::kObj;
  if (h == "ply") return MeshFormat::kPly;
  ThrowInvalidArgument("unknown mesh format \"" + std::string(hint) +
                       "\": graspd reads stl, obj and ply");
}

std::string_view MeshFormatName(MeshFormat format) {
  switch (format) {
    case MeshFormat::kStl:
      return "stl";
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kPly:
      return "ply";
  }
  return "unknown";
}

TriangleMesh ParseMeshBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                            std::string_view source) {
  limits.Check();
  const std::string name(source);
  GRASPD_CHECK_ARG(!bytes.empty(), name + ": the mesh data is empty (0 bytes)");
  GRASPD_CHECK_ARG(
      bytes.size() <= limits.max_input_bytes,
      name + ": the mesh data has " + std::to_string(bytes.size()) +
          " bytes, more than max_input_bytes = " + std::to_string(limits.max_input_bytes));
  switch (format) {
    case MeshFormat::kStl:
      CheckStlHeader(bytes, limits, name);
      break;
    case MeshFormat::kPly:
      CheckPlyHeader(bytes, limits, name);
      break;
    case MeshFormat::kObj:
      CheckObjFaceCount(bytes, limits, name);
      break;
  }

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType |
                         aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure;
  const std::string hint(MeshFormatName(format));
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, hint.c_str());
  if (scene == nullptr) {
    ThrowInvalidArgument(name + ": cannot parse the data as " + hint + ": " +
                         importer.GetErrorString());
  }
  TriangleMesh out;
  std::size_t vertex_count = 0, face_count = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertex_count += scene->mMeshes[m]->mNumVertices;
    face_count += scene->mMeshes[m]->mNumFaces;
  }
  out.vertices.reserve(vertex_count);  // pre-transformed: each mesh is used once
  out.triangles.reserve(face_count);
  std::size_t dropped = 0;
  if (scene->mRootNode != nullptr) AppendNode(*scene, *scene->mRootNode, out, &dropped);
  GRASPD_CHECK_ARG(!out.triangles.empty(), name + ": the " + hint + " data holds no triangles");
  GRASPD_CHECK_ARG(
      out.triangles.size() <= limits.max_triangles,
      name + ": the mesh has " + std::to_string(out.triangles.size()) +
          " triangles, more than max_triangles = " + std::to_string(limits.max_triangles));
  return out;
}

ValidatedMesh LoadMeshFromBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                                std::string_view source) {
  return ValidateAndRepairMesh(ParseMeshBytes(bytes, format, limits, source), limits, source);
}

ValidatedMesh LoadMeshFromFile(const std::filesystem::path& path, const MeshLimits& limits,
                               std::optional<MeshFormat> format) {
  const std::string name = path.string();
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  GRASPD_CHECK_ARG(!error, name + ": cannot read the file: " + error.message());
  GRASPD_CHECK_ARG(size <= limits.max_input_bytes, name + ": the file has " + std::to_string(size) +
                                                       " bytes, more than max_input_bytes = " +
                                                       std::to_string(limits.max_input_bytes));
  const MeshFormat resolved = format ? *format : ParseMeshFormat(path.extension().string());
  std::ifstream in(path, std::ios::binary);
  GRASPD_CHECK_ARG(static_cast<bool>(in), name + ": cannot open the file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  GRASPD_CHECK_ARG(static_cast<std::uintmax_t>(in.gcount()) == size,
                   name + ": could not read the whole file");
  return LoadMeshFromBytes(bytes, resolved, limits, name);
}

}  // namespace graspd::geometry

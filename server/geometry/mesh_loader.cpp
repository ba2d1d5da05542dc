#include "server/geometry/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/mesh.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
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

[[noreturn]] void ThrowTooLarge(const std::string& message) {
  throw MeshTooLargeError(message);
}

// The triangle count a binary STL's header claims (bytes 80-83, little-endian by the format).
std::uint32_t StlClaimedTriangles(std::string_view bytes) {
  std::uint32_t claimed = 0;
  std::memcpy(&claimed, bytes.data() + 80, sizeof claimed);
  return claimed;
}

std::uint64_t StlBytesFor(std::uint32_t triangles) {
  return 84 + 50 * static_cast<std::uint64_t>(triangles);
}

bool IsBinaryStl(std::string_view bytes) {
  return bytes.size() >= 84 && StlBytesFor(StlClaimedTriangles(bytes)) == bytes.size();
}

void CheckStlHeader(std::string_view bytes, const MeshLimits& limits, const std::string& name) {
  if (IsBinaryStl(bytes)) {
    const std::uint32_t claimed = StlClaimedTriangles(bytes);
    if (claimed > limits.max_triangles) {
      ThrowTooLarge(
          name + ": the binary STL has " + std::to_string(claimed) +
          " triangles, more than max_triangles = " + std::to_string(limits.max_triangles));
    }
    return;
  }
  if (StartsWithWord(bytes, "solid")) return;  // ASCII STL; assimp parses and we count after
  if (bytes.size() >= 84) {
    // A count its bytes cannot hold is a lie or a truncation, whatever the limit: malformed.
    const std::uint32_t claimed = StlClaimedTriangles(bytes);
    ThrowInvalidArgument(name + ": the binary STL header claims " + std::to_string(claimed) +
                         " triangles, which need " + std::to_string(StlBytesFor(claimed)) +
                         " bytes, but the data has " + std::to_string(bytes.size()) +
                         " bytes (truncated, or not an STL file)");
  }
  ThrowInvalidArgument(name + ": " + std::to_string(bytes.size()) +
                       " bytes are too short for a binary STL (84-byte header) and do not "
                       "start with \"solid\" (ASCII STL)");
}

// The vertex and face counts of a PLY header (0 for an element it does not declare).
struct PlyCounts {
  unsigned long long vertices = 0, faces = 0;
};

PlyCounts ReadPlyCounts(std::string_view header) {
  PlyCounts counts;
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
    if (kind == "face") counts.faces = count;
    if (kind == "vertex") counts.vertices = count;
  }
  return counts;
}

// Counts the data after the header cannot hold are malformed (a lie or a truncation), counts
// beyond the limits too large.
void CheckPlyHeader(std::string_view bytes, const MeshLimits& limits, const std::string& name) {
  GRASPD_CHECK_ARG(bytes.substr(0, 3) == "ply",
                   name + ": not a PLY file (it does not start with \"ply\")");
  const std::size_t end = bytes.find("end_header");
  GRASPD_CHECK_ARG(end != std::string_view::npos && end < 65536,
                   name + ": the PLY header has no end_header line in its first 64 KiB");
  const PlyCounts n = ReadPlyCounts(bytes.substr(0, end));
  const std::string claims = name + ": the PLY header claims " + std::to_string(n.vertices) +
                             " vertices and " + std::to_string(n.faces) + " faces";
  // The smallest of each element: a vertex is three coordinates, a face a count and three
  // indices, a byte each in binary (ASCII needs more).
  constexpr unsigned long long kMinVertexBytes = 3, kMinFaceBytes = 4;
  constexpr unsigned long long kMaxCount = 1ull << 40;  // keeps the sum below from overflowing
  const std::size_t data_bytes = bytes.size() - std::min(bytes.size(), end + 11);
  if (n.vertices > kMaxCount || n.faces > kMaxCount ||
      kMinVertexBytes * n.vertices + kMinFaceBytes * n.faces > data_bytes) {
    ThrowInvalidArgument(claims + ", which need more than the " + std::to_string(data_bytes) +
                         " bytes that follow the header (truncated, or a false header)");
  }
  if (n.faces > limits.max_triangles || n.vertices > 3ull * limits.max_triangles) {
    ThrowTooLarge(claims + ", more than max_triangles = " + std::to_string(limits.max_triangles) +
                  " faces or 3 max_triangles vertices");
  }
}

void CheckObjFaceCount(std::string_view bytes, const MeshLimits& limits, const std::string& name) {
  std::size_t faces = 0;
  bool line_start = true;
  for (std::size_t i = 0; i + 1 < bytes.size(); ++i) {
    if (line_start && bytes[i] == 'f' && (bytes[i + 1] == ' ' || bytes[i + 1] == '\t')) ++faces;
    line_start = bytes[i] == '\n';
  }
  if (faces > limits.max_triangles) {
    ThrowTooLarge(name + ": the OBJ data has " + std::to_string(faces) +
                  " face lines, more than max_triangles = " + std::to_string(limits.max_triangles));
  }
}

// The OBJ statements a file may start with (after comments and blank lines).
bool IsObjKeyword(std::string_view word) {
  static constexpr std::string_view kKeywords[] = {"v", "vt", "vn",     "vp",     "f", "o",
                                                   "g", "s",  "mtllib", "usemtl", "l", "p"};
  return std::find(std::begin(kKeywords), std::end(kKeywords), word) != std::end(kKeywords);
}

// True when the first statement of the text is an OBJ keyword followed by a blank.
bool LooksLikeObj(std::string_view bytes) {
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    line.remove_prefix(first);
    const std::size_t blank = line.find_first_of(" \t");
    return blank != std::string_view::npos && IsObjKeyword(line.substr(0, blank));
  }
  return false;
}

void ScaleToMetres(TriangleMesh& mesh, double scale_to_m, const std::string& name) {
  GRASPD_CHECK_ARG(
      std::isfinite(scale_to_m) && scale_to_m > 0.0,
      name + ": scale_to_m = " + std::to_string(scale_to_m) + " must be finite and > 0");
  if (scale_to_m == 1.0) return;
  for (Eigen::Vector3d& v : mesh.vertices)
    v *= scale_to_m;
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

MeshFormat GuessMeshFormat(std::string_view bytes, std::string_view source) {
  // Binary STL first: its free-form 80-byte header may itself start with "solid".
  if (IsBinaryStl(bytes)) return MeshFormat::kStl;
  if (StartsWithWord(bytes, "solid")) return MeshFormat::kStl;
  if (bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n") return MeshFormat::kPly;
  if (LooksLikeObj(bytes)) return MeshFormat::kObj;
  std::string why;
  if (bytes.size() >= 84) {
    const std::uint32_t claimed = StlClaimedTriangles(bytes);
    why = " (as a binary STL its header would count " + std::to_string(claimed) + " triangles, " +
          std::to_string(StlBytesFor(claimed)) + " bytes, not " + std::to_string(bytes.size()) +
          ")";
  }
  ThrowInvalidArgument(std::string(source) +
                       ": cannot tell the mesh format from the bytes: not a binary STL" + why +
                       ", an ASCII STL (\"solid\"), a PLY (\"ply\") or an OBJ (v/f lines); "
                       "name the format");
}

TriangleMesh ParseMeshBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                            std::string_view source) {
  limits.Check();
  const std::string name(source);
  GRASPD_CHECK_ARG(!bytes.empty(), name + ": the mesh data is empty (0 bytes)");
  if (bytes.size() > limits.max_input_bytes) {
    ThrowTooLarge(name + ": the mesh data has " + std::to_string(bytes.size()) +
                  " bytes, more than max_input_bytes = " + std::to_string(limits.max_input_bytes));
  }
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
  if (out.triangles.size() > limits.max_triangles) {
    ThrowTooLarge(name + ": the mesh has " + std::to_string(out.triangles.size()) +
                  " triangles, more than max_triangles = " + std::to_string(limits.max_triangles));
  }
  return out;
}

ValidatedMesh LoadMeshFromBytes(std::string_view bytes, MeshFormat format, const MeshLimits& limits,
                                std::string_view source, double scale_to_m) {
  TriangleMesh raw = ParseMeshBytes(bytes, format, limits, source);
  ScaleToMetres(raw, scale_to_m, std::string(source));
  return ValidateAndRepairMesh(raw, limits, source);
}

ValidatedMesh LoadMeshFromFile(const std::filesystem::path& path, const MeshLimits& limits,
                               std::optional<MeshFormat> format) {
  const std::string name = path.string();
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  GRASPD_CHECK_ARG(!error, name + ": cannot read the file: " + error.message());
  if (size > limits.max_input_bytes) {
    ThrowTooLarge(name + ": the file has " + std::to_string(size) +
                  " bytes, more than max_input_bytes = " + std::to_string(limits.max_input_bytes));
  }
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

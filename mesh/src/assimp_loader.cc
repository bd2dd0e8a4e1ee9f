#include "assimp_loader.h"

#include <algorithm>
#include <cctype>
#include <exception>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>
#include <string_view>

#include <assimp/Importer.hpp>
#include <assimp/commonMetaData.h>
#include <assimp/material.h>
#include <assimp/metadata.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "dsgx/core/error.h"
#include "dsgx/mesh/importer.h"

namespace dsgx::mesh::detail {
namespace {

constexpr unsigned kFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                            aiProcess_SortByPType | aiProcess_ValidateDataStructure;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::optional<std::string> metaString(const aiScene& scene, const char* key) {
  if (!scene.mMetaData) return std::nullopt;
  aiString value;
  if (scene.mMetaData->Get(key, value)) return std::string(value.C_Str());
  return std::nullopt;
}

// A numeric metadata entry of any numeric type.
std::optional<double> metaNumber(const aiScene& scene, const char* key) {
  const aiMetadata* md = scene.mMetaData;
  if (!md) return std::nullopt;
  for (unsigned i = 0; i < md->mNumProperties; ++i) {
    if (std::string(md->mKeys[i].C_Str()) != key) continue;
    const aiMetadataEntry& e = md->mValues[i];
    switch (e.mType) {
      case AI_INT32: return *static_cast<const int32_t*>(e.mData);
      case AI_UINT64: return static_cast<double>(*static_cast<const uint64_t*>(e.mData));
      case AI_FLOAT: return *static_cast<const float*>(e.mData);
      case AI_DOUBLE: return *static_cast<const double*>(e.mData);
      default: return std::nullopt;
    }
  }
  return std::nullopt;
}

struct Frame {
  std::string up;
  double unit_m;
  std::string note;
};

// Decides the source up axis and unit once (see the header), from what the format declares
// or, failing that, from the caller's frame.
Frame chooseFrame(const aiScene& scene, const std::string& extension, const MeshFrame& given) {
  const std::string format = lower(metaString(scene, AI_METADATA_SOURCE_FORMAT).value_or(""));
  const std::string ext = lower(extension);
  auto is = [&](const char* fmt, std::initializer_list<const char*> exts) {
    if (!format.empty()) return format.find(fmt) != std::string::npos;
    for (const char* e : exts)
      if (ext == e) return true;
    return false;
  };
  const bool overridden = given.up != "auto" || given.unit_m > 0.0;
  const std::string ignored = overridden ? "; config up/unit_m ignored" : "";
  if (is("collada", {"dae"}) || is("gltf", {"gltf", "glb"}) || is("ifc", {"ifc", "ifczip"}) ||
      is("x3d", {"x3d", "x3db"}))
    return {"y", 1.0, "declared by the format (assimp gives y-up metres)" + ignored};
  if (is("fbx", {"fbx"})) {
    const auto axis = metaNumber(scene, "UpAxis");
    const auto sign = metaNumber(scene, "UpAxisSign");
    const auto unit_cm = metaNumber(scene, "UnitScaleFactor");
    if (axis && *axis >= 0 && *axis <= 2) {
      static constexpr const char* kAxes[] = {"x", "y", "z"};
      std::string up = kAxes[static_cast<int>(*axis)];
      if (sign && *sign < 0) up = "-" + up;
      const double unit = unit_cm && *unit_cm > 0 ? *unit_cm * 0.01 : 0.01;
      return {up, unit, "declared in the FBX metadata" + ignored};
    }
  }
  const std::string up = given.up == "auto" ? "z" : given.up;
  const double unit = given.unit_m > 0.0 ? given.unit_m : 1.0;
  return {up, unit, "not declared by the format: up " + up + ", unit " + std::to_string(unit)};
}

Eigen::Matrix4f toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4f e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = m[r][c];
  return e;
}

std::string textureFile(std::string uri) {
  if (uri.rfind("file://", 0) == 0) uri = uri.substr(7);
  std::replace(uri.begin(), uri.end(), '\\', '/');
  return uri;
}

class SceneReader {
 public:
  SceneReader(const aiScene& scene, const Frame& frame, std::optional<std::filesystem::path> dir)
      : scene_(scene), dir_(std::move(dir)) {
    base_.setIdentity();
    base_.topLeftCorner<3, 3>() =
        upAxisRotation(frame.up) * static_cast<float>(frame.unit_m);
  }

  void read(LoadedMesh& out) {
    walk(*scene_.mRootNode, base_, out);
    out.missing_textures = missing_.size();
    if (!missing_.empty()) out.first_missing_texture = *missing_.begin();
  }

 private:
  void walk(const aiNode& node, const Eigen::Matrix4f& parent, LoadedMesh& out) {
    const Eigen::Matrix4f global = parent * toEigen(node.mTransformation);
    const std::size_t index = next_node_++;
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      const unsigned m = node.mMeshes[i];
      if (m < scene_.mNumMeshes && scene_.mMeshes[m]) addPart(node, index, *scene_.mMeshes[m], global, out);
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i)
      if (node.mChildren[i]) walk(*node.mChildren[i], global, out);
  }

  void addPart(const aiNode& node, std::size_t index, const aiMesh& mesh,
               const Eigen::Matrix4f& global, LoadedMesh& out) {
    MeshPart part;
    part.node_index = index;
    part.node_name = node.mName.C_Str();
    part.mesh_name = mesh.mName.C_Str();
    part.vertices.reserve(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      part.vertices.push_back((global * Eigen::Vector4f(p.x, p.y, p.z, 1.f)).head<3>());
    }
    const bool mirrored = global.topLeftCorner<3, 3>().determinant() < 0.f;
    part.triangles.reserve(mesh.mNumFaces);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++out.non_triangle_primitives;
        continue;
      }
      const auto i0 = static_cast<int>(face.mIndices[0]);
      auto i1 = static_cast<int>(face.mIndices[1]), i2 = static_cast<int>(face.mIndices[2]);
      if (mirrored) std::swap(i1, i2);
      part.triangles.emplace_back(i0, i1, i2);
    }
    if (mesh.mMaterialIndex < scene_.mNumMaterials) readMaterial(*scene_.mMaterials[mesh.mMaterialIndex], part);
    if (!part.triangles.empty()) out.parts.push_back(std::move(part));
  }

  void readMaterial(const aiMaterial& mat, MeshPart& part) {
    aiString name;
    if (mat.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) part.material_name = name.C_Str();
    aiColor4D c;
    if (mat.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS ||
        mat.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
      part.color = Eigen::Vector3f(c.r, c.g, c.b).cwiseMax(0.f).cwiseMin(1.f);
      part.has_color = true;
    }
    for (aiTextureType type : {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR})
      for (unsigned i = 0; i < mat.GetTextureCount(type); ++i) {
        aiString tex;
        if (mat.GetTexture(type, i, &tex) == AI_SUCCESS) checkTexture(tex.C_Str());
      }
  }

  void checkTexture(const std::string& uri) {
    if (!dir_ || uri.empty() || uri[0] == '*' || scene_.GetEmbeddedTexture(uri.c_str())) return;
    const std::filesystem::path p(textureFile(uri));
    std::error_code ec;
    if (std::filesystem::exists(p, ec) || std::filesystem::exists(*dir_ / p, ec)) return;
    missing_.insert(uri);
  }

  const aiScene& scene_;
  std::optional<std::filesystem::path> dir_;
  Eigen::Matrix4f base_;
  std::size_t next_node_ = 0;
  std::set<std::string> missing_;
};

LoadedMesh convert(const aiScene& scene, const std::string& extension, const MeshFrame& given,
                   std::optional<std::filesystem::path> dir) {
  LoadedMesh out;
  out.format = metaString(scene, AI_METADATA_SOURCE_FORMAT).value_or(extension);
  const Frame frame = chooseFrame(scene, extension, given);
  out.frame_note = frame.note;
  if (!scene.mRootNode) return out;
  SceneReader(scene, frame, std::move(dir)).read(out);
  return out;
}

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw InputError(source + ": cannot read the mesh: " +
                   (message.empty() ? std::string("unknown assimp error") : message));
}

// Assimp 5.2's PLY reader spins forever on a file whose header never ends, and reports an
// ASCII body cut short only as "no triangles": check both before handing PLY data over.
// `text` is the file's content (or its first bytes for the header check).
void checkPly(std::string_view text, const std::string& source) {
  if (text.substr(0, 3) != "ply") return;
  const std::size_t end = text.find("end_header");
  if (end == std::string_view::npos)
    throw InputError(source + ": truncated PLY header (no end_header line)");
  std::string_view header = text.substr(0, end);
  if (header.find("format ascii") == std::string_view::npos) return;
  // ASCII: one line per element row.
  std::size_t rows = 0;
  for (std::size_t pos = 0; (pos = header.find("element ", pos)) != std::string_view::npos;) {
    pos += 8;
    const std::size_t eol = header.find('\n', pos);
    const std::string line(header.substr(pos, eol - pos));
    const std::size_t space = line.find(' ');
    if (space == std::string::npos) continue;
    try {
      rows += static_cast<std::size_t>(std::stoull(line.substr(space + 1)));
    } catch (const std::exception&) {
      throw InputError(source + ": PLY header line 'element " + line + "' has no row count");
    }
  }
  std::size_t lines = 0;
  std::size_t pos = text.find('\n', end);
  while (pos != std::string_view::npos && pos + 1 < text.size()) {
    const std::size_t next = text.find('\n', pos + 1);
    const std::string_view line = text.substr(pos + 1, (next == std::string_view::npos ? text.size() : next) - pos - 1);
    if (line.find_first_not_of(" \t\r") != std::string_view::npos) ++lines;
    pos = next;
  }
  if (lines < rows)
    throw InputError(source + ": truncated PLY: the header declares " + std::to_string(rows) +
                     " element rows, the file has " + std::to_string(lines));
}

void checkPlyFile(const std::filesystem::path& path, const std::string& source) {
  std::ifstream in(path, std::ios::binary);
  char magic[3] = {};
  if (!in.read(magic, 3) || std::string_view(magic, 3) != "ply") return;
  in.seekg(0);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  checkPly(text, source);
}

}  // namespace

std::size_t LoadedMesh::triangleCount() const {
  std::size_t n = 0;
  for (const auto& p : parts) n += p.triangles.size();
  return n;
}

LoadedMesh loadMeshFile(const std::filesystem::path& path, const MeshFrame& frame) {
  const std::string source = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(source + ": file does not exist or is not a regular file");
  checkPlyFile(path, source);
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(source, kFlags);
  } catch (const std::exception& e) {
    fail(source, e.what());
  }
  if (!scene) fail(source, importer.GetErrorString());
  std::string ext = path.extension().string();
  if (!ext.empty()) ext = ext.substr(1);
  return convert(*scene, ext, frame, path.parent_path());
}

LoadedMesh loadMeshMemory(std::span<const std::byte> data, const std::string& format_hint,
                          const std::string& source_name, const MeshFrame& frame) {
  if (data.empty()) throw InputError(source_name + ": the mesh data is empty");
  checkPly(std::string_view(reinterpret_cast<const char*>(data.data()), data.size()), source_name);
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFileFromMemory(data.data(), data.size(), kFlags, format_hint.c_str());
  } catch (const std::exception& e) {
    fail(source_name, e.what());
  }
  if (!scene) fail(source_name, importer.GetErrorString());
  return convert(*scene, format_hint, frame, std::nullopt);
}

}  // namespace dsgx::mesh::detail

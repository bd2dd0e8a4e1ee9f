#include "dsgx/mesh/scene_io.h"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "dsgx/core/error.h"
#include "dsgx/core/io.h"
#include "dsgx/core/log.h"
#include "dsgx/mesh/ground_truth_builder.h"
#include "dsgx/version.h"

namespace dsgx::mesh {
namespace fs = std::filesystem;

namespace {

// glTF is y-up: (x, y, z)_zup -> (x, z, -y)_yup.
aiVector3D toYUp(const Eigen::Vector3f& v) { return {v.x(), v.z(), -v.y()}; }

aiMesh* makeMesh(const Instance& inst, unsigned material) {
  auto* m = new aiMesh;
  m->mName = aiString(taggedName(inst.class_id, inst.name));
  m->mMaterialIndex = material;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(inst.vertices.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) m->mVertices[i] = toYUp(inst.vertices[i]);
  m->mNumFaces = static_cast<unsigned>(inst.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    aiFace& face = m->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(inst.triangles[f][k]);
  }
  return m;
}

aiMaterial* makeMaterial(const Instance& inst) {
  auto* mat = new aiMaterial;
  aiString name(std::string(className(inst.class_id)) + "_" + std::to_string(inst.id.value));
  mat->AddProperty(&name, AI_MATKEY_NAME);
  aiColor4D c(inst.color.x(), inst.color.y(), inst.color.z(), 1.0f);
  mat->AddProperty(&c, 1, AI_MATKEY_COLOR_DIFFUSE);
  mat->AddProperty(&c, 1, AI_MATKEY_BASE_COLOR);
  return mat;
}

}  // namespace

void writeSceneGlb(const Scene& scene, const fs::path& path) {
  const auto& instances = scene.instances();
  if (instances.empty()) throw InputError(path.string() + ": refusing to write an empty scene");
  auto ai = std::make_unique<aiScene>();
  const unsigned n = static_cast<unsigned>(instances.size());
  ai->mRootNode = new aiNode(scene.name.empty() ? std::string("scene") : scene.name);
  ai->mNumMeshes = n;
  ai->mMeshes = new aiMesh*[n];
  ai->mNumMaterials = n;
  ai->mMaterials = new aiMaterial*[n];
  ai->mRootNode->mNumChildren = n;
  ai->mRootNode->mChildren = new aiNode*[n];
  for (unsigned i = 0; i < n; ++i) {
    ai->mMeshes[i] = makeMesh(instances[i], i);
    ai->mMaterials[i] = makeMaterial(instances[i]);
    auto* node = new aiNode(taggedName(instances[i].class_id, instances[i].name));
    node->mParent = ai->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{i};
    ai->mRootNode->mChildren[i] = node;
  }
  core::AtomicFile out(path);
  Assimp::Exporter exporter;
  if (exporter.Export(ai.get(), "glb2", out.tempPath().string()) != AI_SUCCESS)
    throw std::runtime_error(path.string() + ": glb export failed: " + exporter.GetErrorString());
  out.commit();
}

fs::path bundledScenesDir() { return fs::path(kSourceDir) / "scenes"; }

std::vector<BundledScene> bundledScenes(const fs::path& scenes_dir) {
  const fs::path dir = scenes_dir.empty() ? bundledScenesDir() : scenes_dir;
  const fs::path index = dir / "index.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::readFile(index));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(index.string() + ": invalid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("scenes") || !j["scenes"].is_array())
    throw InputError(index.string() + ": expected {\"default\": name, \"scenes\": [...]}");
  const std::string def = j.value("default", "");
  std::vector<BundledScene> out;
  for (const auto& s : j["scenes"]) {
    if (!s.is_object() || !s.contains("name") || !s["name"].is_string())
      throw InputError(index.string() + ": every scene needs a string 'name'");
    BundledScene b;
    b.name = s["name"].get<std::string>();
    b.glb = dir / (b.name + ".glb");
    b.ground_truth = dir / (b.name + ".gt.json");
    b.source = s.value("source", "");
    b.description = s.value("description", "");
    b.is_default = b.name == def;
    if (s.contains("budget_s")) {
      if (!s["budget_s"].is_number() || !(s["budget_s"].get<double>() > 0))
        throw InputError(index.string() + ": scene '" + b.name + "': 'budget_s' must be a positive number");
      b.budget_s = s["budget_s"].get<double>();
    }
    out.push_back(std::move(b));
  }
  return out;
}

std::optional<BundledScene> findBundledScene(const std::string& name, const fs::path& scenes_dir) {
  const fs::path dir = scenes_dir.empty() ? bundledScenesDir() : scenes_dir;
  if (!fs::exists(dir / "index.json")) return std::nullopt;
  for (auto& s : bundledScenes(dir))
    if (s.name == name) return s;
  return std::nullopt;
}

Scene loadScene(const std::string& name_or_path, const ImportConfig& config) {
  std::string path = name_or_path;
  fs::path gt_path;
  if (auto bundled = findBundledScene(name_or_path)) {
    path = bundled->glb.string();
    gt_path = bundled->ground_truth;
  } else if (path.find("!/") == std::string::npos) {
    fs::path p(path);
    fs::path sibling = p.parent_path() / (p.stem().string() + ".gt.json");
    if (fs::exists(sibling)) gt_path = sibling;
  }
  Scene scene = importScene(path, config);
  if (auto bundled = findBundledScene(name_or_path)) scene.name = bundled->name;
  if (!gt_path.empty() && fs::exists(gt_path)) {
    scene.ground_truth = readGroundTruth(gt_path);
    // The sidecar's robot (and its footprint) wins; say so when the user set import keys
    // (values other than their defaults) that differ from it.
    const auto& robot = scene.ground_truth.robot;
    const ImportConfig defaults;
    const bool set = config.robot_radius_m != defaults.robot_radius_m ||
                     config.robot_height_m != defaults.robot_height_m;
    if (set && (config.robot_radius_m != robot.radius_m || config.robot_height_m != robot.height_m))
      DSGX_WARN("{}: import.robot_radius_m / robot_height_m ({} / {} m) are not used: the "
                "ground truth's robot ({} / {} m) and footprint are (delete or regenerate the "
                ".gt.json to use other values)", gt_path.string(), config.robot_radius_m,
                config.robot_height_m, robot.radius_m, robot.height_m);
  } else if (scene.ground_truth.footprint.empty()) {
    GroundTruthConfig gc;
    gc.robot_radius_m = config.robot_radius_m;
    gc.robot_height_m = config.robot_height_m;
    gc.footprint_resolution_m = config.footprint_resolution_m;
    completeGroundTruth(scene, gc);
  }
  return scene;
}

}  // namespace dsgx::mesh

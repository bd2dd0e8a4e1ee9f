#pragma once
// Reading triangle meshes from PLY files (ascii or binary little/big endian): vertex x, y, z
// (float or double), an optional per-vertex class (`class_id` as places/mesh_io.h writes it,
// or `label`), and faces as `vertex_indices` / `vertex_index` lists (polygons are fanned into
// triangles). Other elements and properties are skipped.
#include <filesystem>
#include <string>
#include <string_view>

#include "dsgx/eval/observed_floor.h"

namespace dsgx::eval {

// Throws InputError naming the file (unreadable, not PLY, truncated, index out of range).
ObservedMesh readPlyMesh(const std::filesystem::path& path);
ObservedMesh parsePlyMesh(std::string_view bytes, const std::string& source);

}  // namespace dsgx::eval

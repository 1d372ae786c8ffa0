#pragma once
// load_mesh in its two steps, for a caller that loads one file at several scales (the fuzz
// targets' remembered loads, tests/fuzz/remembered_files.hpp): reading the file costs assimp's
// parse, scaling and checking it does not. load_mesh(path, options) is
// scale_mesh(read_unscaled_mesh(path, options), options.scale), with the scale checked first.

#include <Eigen/Core>
#include <filesystem>

#include "collision/mesh.hpp"

namespace nsq::collision {

/// The file's triangles as load_mesh reads them, before scaling and the checks that depend on
/// the scale: the file checks, assimp, points and lines dropped, the triangle limit
/// (options.scale is not used). Throws MeshError as load_mesh does.
TriangleMesh read_unscaled_mesh(const std::filesystem::path& path, const MeshLoadOptions& options);

/// `mesh` scaled per axis, then checked as load_mesh checks it: a finite scale > 0, finite
/// vertices, vertices at the same position joined, zero-area triangles dropped (counted), not
/// every triangle degenerate, not flat.
/// Throws MeshError naming mesh.source.
TriangleMesh scale_mesh(TriangleMesh mesh, const Eigen::Vector3d& scale);

}  // namespace nsq::collision

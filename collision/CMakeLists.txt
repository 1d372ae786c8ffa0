# Bullet's HACD (libbullet-extras-dev: headers under bullet/HACD, no CMake config) and
# meshoptimizer (libmeshoptimizer-dev), found by hand like Bullet in the top-level file.
find_library(NSQ_HACD_LIBRARY HACD REQUIRED)
find_library(NSQ_MESHOPTIMIZER_LIBRARY meshoptimizer REQUIRED)
find_path(NSQ_MESHOPTIMIZER_INCLUDE_DIR meshoptimizer.h REQUIRED)

add_library(nsq_collision
  mesh.cpp
  convex_hull.cpp
  convex_decomposition.cpp
  geometry.cpp
  scene.cpp
  capsule_fit.cpp
  surface_distance.cpp
  concavity_bound.cpp
  mesh_simplification.cpp
  hacd_decomposition.cpp
  mesh_preparation.cpp
  cache_file.cpp
)
add_library(nsq::collision ALIAS nsq_collision)
target_include_directories(nsq_collision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nsq_collision
  PUBLIC nsq::core Eigen3::Eigen
  PRIVATE fcl assimp::assimp ${NSQ_HACD_LIBRARY} ${NSQ_MESHOPTIMIZER_LIBRARY})
target_include_directories(nsq_collision SYSTEM PRIVATE ${NSQ_BULLET_INCLUDE_DIR})
target_compile_options(nsq_collision PRIVATE ${NSQ_WARNINGS})

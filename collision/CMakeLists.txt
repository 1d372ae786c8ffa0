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
  PRIVATE fcl ${NSQ_HACD_LIBRARY} ${NSQ_MESHOPTIMIZER_LIBRARY} ${CMAKE_DL_LIBS})

# assimp in a module of its own, opened on the first mesh file no disk cache holds
# (collision/assimp_reader.hpp): a run whose meshes all come from the caches never loads it.
add_library(nsq_assimp_reader MODULE assimp_reader.cpp)
target_include_directories(nsq_assimp_reader PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(nsq_assimp_reader PRIVATE assimp::assimp Eigen3::Eigen)
target_compile_options(nsq_assimp_reader PRIVATE ${NSQ_WARNINGS})
add_dependencies(nsq_collision nsq_assimp_reader)
if(NOT DEFINED assimp_VERSION)
  set(assimp_VERSION unknown)
endif()
# The reader's place in the build tree (installed copies are looked for first, beside the
# program or library), and assimp's version for the keys of the disk cache of read meshes.
target_compile_definitions(nsq_collision PRIVATE
  NSQ_ASSIMP_READER_BUILD_PATH="$<TARGET_FILE:nsq_assimp_reader>"
  NSQ_ASSIMP_VERSION="${assimp_VERSION}")
target_include_directories(nsq_collision SYSTEM PRIVATE ${NSQ_BULLET_INCLUDE_DIR})
target_compile_options(nsq_collision PRIVATE ${NSQ_WARNINGS})

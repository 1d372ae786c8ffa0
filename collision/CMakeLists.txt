add_library(nsq_collision
  mesh.cpp
  convex_hull.cpp
  convex_decomposition.cpp
  geometry.cpp
  scene.cpp
  capsule_fit.cpp
)
add_library(nsq::collision ALIAS nsq_collision)
target_include_directories(nsq_collision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nsq_collision
  PUBLIC nsq::core Eigen3::Eigen
  PRIVATE fcl assimp::assimp)
target_compile_options(nsq_collision PRIVATE ${NSQ_WARNINGS})

nsq_add_unit_test(collision_mesh_test SOURCES mesh_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_convex_test SOURCES convex_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_geometry_test SOURCES geometry_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_scene_test SOURCES scene_test.cpp LIBS nsq::collision nsq::core)
# Its own executable: it counts every allocation of the executable (not under the sanitizers,
# which own the allocator the counter wraps).
if(NOT NSQ_SANITIZE)
  nsq_add_unit_test(collision_scene_allocation_test SOURCES scene_allocation_test.cpp
    LIBS nsq::collision nsq::core nsq_allocation_counter)
endif()
nsq_add_unit_test(collision_bullet_crosscheck_test SOURCES bullet_crosscheck_test.cpp
  LIBS nsq::collision nsq_bullet)
nsq_add_unit_test(collision_scene_culling_test SOURCES scene_culling_test.cpp
  LIBS nsq::collision nsq::core)
nsq_add_unit_test(collision_capsule_fit_test SOURCES capsule_fit_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_preparation_test SOURCES preparation_test.cpp LIBS nsq::collision)

# Large generated meshes, made at test time (not committed): the dented sphere with 2 000 and
# 200 000 triangles as binary STL, and the Fig. 5 scenario with the large one as its obstacle.
add_executable(make_dented_sphere make_dented_sphere.cpp)
target_link_libraries(make_dented_sphere PRIVATE nsq::collision)
set(NSQ_DENTED_DIR ${CMAKE_BINARY_DIR}/dented)
configure_file(fig5_dented_200k.yaml.in ${NSQ_DENTED_DIR}/fig5_dented_200k.yaml @ONLY)
foreach(size 2k 200k)
  if(size STREQUAL 2k)
    set(grid 50 21)
  else()
    set(grid 500 201)
  endif()
  add_test(NAME collision.make_dented_${size}
    COMMAND make_dented_sphere ${grid} ${NSQ_DENTED_DIR}/dented_${size}.stl)
  set_tests_properties(collision.make_dented_${size} PROPERTIES FIXTURES_SETUP dented
    LABELS scenario)
endforeach()
add_test(NAME scenario.fig5_dented_200k
  COMMAND nsq run ${NSQ_DENTED_DIR}/fig5_dented_200k.yaml --mode projected
          --out ${NSQ_DENTED_DIR}/out)
set_tests_properties(scenario.fig5_dented_200k PROPERTIES FIXTURES_REQUIRED dented
  LABELS scenario ENVIRONMENT NSQ_CACHE_DIR=${NSQ_DENTED_DIR}/cache)

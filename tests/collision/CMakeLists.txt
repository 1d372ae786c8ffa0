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

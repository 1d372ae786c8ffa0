nsq_add_unit_test(collision_mesh_test SOURCES mesh_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_convex_test SOURCES convex_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_geometry_test SOURCES geometry_test.cpp LIBS nsq::collision)
nsq_add_unit_test(collision_scene_test SOURCES scene_test.cpp LIBS nsq::collision nsq::core)
# Its own executable: it replaces the global operator new to count allocations (not under
# the sanitizers, which replace it themselves).
if(NOT NSQ_SANITIZE)
  nsq_add_unit_test(collision_scene_allocation_test SOURCES scene_allocation_test.cpp
    LIBS nsq::collision nsq::core)
endif()
nsq_add_unit_test(collision_bullet_crosscheck_test SOURCES bullet_crosscheck_test.cpp
  LIBS nsq::collision nsq_bullet)

nsq_add_unit_test(app_world_test SOURCES world_test.cpp LIBS nsq::app nsq_allocation_counter)
nsq_add_unit_test(app_world_capsule_test SOURCES world_capsule_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_inspect_test SOURCES inspect_test.cpp LIBS nsq::app nlohmann_json::nlohmann_json)
add_dependencies(app_inspect_test nsq)
nsq_add_unit_test(app_scenario_test SOURCES scenario_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_scenario_overrides_test SOURCES scenario_overrides_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_inspect_point_test SOURCES inspect_point_test.cpp LIBS nsq::app nlohmann_json::nlohmann_json)
add_dependencies(app_inspect_point_test nsq)
nsq_add_unit_test(app_quality_map_test SOURCES quality_map_test.cpp LIBS nsq::app)
add_dependencies(app_quality_map_test nsq)

# Whole runs: label `scenario`.
add_executable(app_run_test run_test.cpp)
target_link_libraries(app_run_test PRIVATE nsq::app nsq_test_support GTest::gtest_main)
target_compile_options(app_run_test PRIVATE ${NSQ_WARNINGS})
gtest_discover_tests(app_run_test PROPERTIES LABELS scenario DISCOVERY_TIMEOUT 60)

nsq_add_unit_test(app_cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_cli_test nsq)
nsq_add_unit_test(app_inspect_distances_test SOURCES inspect_distances_test.cpp
  LIBS nsq::app nlohmann_json::nlohmann_json)
add_dependencies(app_inspect_distances_test nsq)
# Wraps malloc to count every allocation of a closed-loop tick: keep it alone in its binary.
# Not under the sanitizers, which own the allocator the counter wraps.
if(NOT NSQ_SANITIZE)
  nsq_add_unit_test(app_tick_allocation_test SOURCES tick_allocation_test.cpp
    LIBS nsq::app nsq_allocation_counter)
endif()

# Batches, sweeps and expectations.
nsq_add_unit_test(app_summary_table_test SOURCES summary_table_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_expect_test SOURCES expect_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_sweep_test SOURCES sweep_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_sweep_stats_test SOURCES sweep_stats_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_batch_test SOURCES batch_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_batch_cli_test SOURCES batch_cli_test.cpp LIBS nsq::app)  # parse_csv
nsq_add_unit_test(app_escape_search_test SOURCES escape_search_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_escape_supervisor_test SOURCES escape_supervisor_test.cpp LIBS nsq::app)
nsq_add_unit_test(app_slurm_script_test SOURCES slurm_script_test.cpp LIBS nsq::app)
add_dependencies(app_slurm_script_test nsq)
add_dependencies(app_batch_cli_test nsq)

# Scripted approaches: one test per file in scenarios/approaches/ (label `scenario`), which runs
# the file in the modes its expect blocks name and checks them (`nsq check`).
file(GLOB NSQ_APPROACH_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/approaches/*.yaml)
foreach(scenario ${NSQ_APPROACH_SCENARIOS})
  get_filename_component(stem ${scenario} NAME_WE)
  add_test(NAME scenario.approaches.${stem} COMMAND nsq check ${scenario} --jobs 1)
  set_tests_properties(scenario.approaches.${stem} PROPERTIES LABELS scenario)
endforeach()

# The paper's tracking scenarios (Fig. 3, Fig. 4) and nsq plot: label `scenario`.
add_executable(app_paper_test paper_test.cpp)
target_link_libraries(app_paper_test PRIVATE nsq::app nsq_test_support GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_compile_options(app_paper_test PRIVATE ${NSQ_WARNINGS})
add_dependencies(app_paper_test nsq)
gtest_discover_tests(app_paper_test PROPERTIES LABELS scenario DISCOVERY_TIMEOUT 60)

# Malformed scenario, URDF and mesh files through the real binary (tests/data/*/bad/).
nsq_add_unit_test(app_hostile_input_test SOURCES hostile_input_test.cpp)
add_dependencies(app_hostile_input_test nsq)
# SIGINT and SIGTERM sent to running nsq processes.
nsq_add_unit_test(app_interrupt_test SOURCES interrupt_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_interrupt_test nsq)

# Issue 15: the Panda with its hand in the styles users have it, at the command's level.
nsq_add_unit_test(app_robot_descriptions_test SOURCES robot_descriptions_test.cpp
  LIBS nsq::app nlohmann_json::nlohmann_json)
# Fig. 5 with the Panda carrying its hand (fingers locked): both modes complete, no contact.
add_test(NAME scenario.fig5_panda_hand
         COMMAND nsq check ${PROJECT_SOURCE_DIR}/tests/data/scenarios/fig5_panda_hand.yaml --jobs 1)
set_tests_properties(scenario.fig5_panda_hand PROPERTIES LABELS scenario)
nsq_add_unit_test(app_held_task_run_test SOURCES held_task_run_test.cpp LIBS nsq::app)

# Issue 20: the null-space posture task on whole runs (the fly-bys): label `scenario`.
add_executable(app_posture_run_test posture_run_test.cpp)
target_link_libraries(app_posture_run_test PRIVATE nsq::app nsq_test_support GTest::gtest_main)
target_compile_options(app_posture_run_test PRIVATE ${NSQ_WARNINGS})
gtest_discover_tests(app_posture_run_test PROPERTIES LABELS scenario DISCOVERY_TIMEOUT 60)

# nsq view and the replay log (the page itself: tests/viewer, label `viewer`).
nsq_add_unit_test(app_view_test SOURCES view_test.cpp LIBS nsq::app nlohmann_json::nlohmann_json)
add_dependencies(app_view_test nsq)
nsq_add_unit_test(app_far_obstacles_test SOURCES far_obstacles_test.cpp LIBS nsq::app)

# The replay page's template (optional: needs node and npm).
add_subdirectory(viewer)

# One library, nsq::app, its sources by role (README "How the code is laid out"), and the nsq
# executable (the command line) on top of it. The roles share one library: a run reads its
# scenario, and a scenario's expectations speak of run summaries.
add_library(nsq_app
  # sim/: the Bullet plant, the closed loop, a run and its replay log, batches of runs, stopping
  # on a signal
  sim/world.cpp
  sim/closed_loop.cpp
  sim/limit_monitor.cpp
  sim/posture_recovery.cpp
  sim/run.cpp
  sim/batch.cpp
  sim/interrupt.cpp
  sim/replay_log.cpp
  sim/escape_search.cpp
  sim/escape_supervisor.cpp
  # files/: the files users write (strict YAML, scenarios, sweeps, expectations, K_q)
  files/yaml_reader.cpp
  files/scenario.cpp
  files/scenario_overrides.cpp
  files/limits_reader.cpp
  files/posture_reader.cpp
  files/sweep.cpp
  files/expect.cpp
  files/projector_stiffness.cpp
  # report/: tables, sweep statistics, figures, quality maps, the replay page
  report/comparison_table.cpp
  report/summary_table.cpp
  report/sweep_stats.cpp
  report/plot.cpp
  report/quality_map.cpp
  report/replay_page.cpp
  report/obstacle_preparation_json.cpp
  # cli/: `nsq inspect` and the Slurm job script (the other commands are in the executable below)
  cli/inspect.cpp
  cli/inspect_point.cpp
  cli/inspect_distances.cpp
  cli/slurm_script.cpp
)
add_library(nsq::app ALIAS nsq_app)
target_include_directories(nsq_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nsq_app
  PUBLIC nsq::core nsq::collision
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE nsq_bullet yaml-cpp)
find_package(Threads REQUIRED)
target_link_libraries(nsq_app PRIVATE Threads::Threads)
target_compile_options(nsq_app PRIVATE ${NSQ_WARNINGS})
target_compile_definitions(nsq_app PUBLIC NSQ_VERSION="${PROJECT_VERSION}"
  PRIVATE NSQ_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(nsq cli/main.cpp cli/batch_cli.cpp cli/quality_map_cli.cpp cli/view_cli.cpp
  cli/escape_cli.cpp)
target_link_libraries(nsq PRIVATE nsq::app CLI11::CLI11)
target_compile_options(nsq PRIVATE ${NSQ_WARNINGS})
if(NSQ_VIEWER_TEMPLATE)
  set_property(SOURCE report/replay_page.cpp APPEND PROPERTY COMPILE_DEFINITIONS
    NSQ_VIEWER_TEMPLATE="${NSQ_VIEWER_TEMPLATE}")
endif()

# The Python module `nsq` (optional: needs pybind11 and Python's headers).
if(NSQ_BUILD_PYTHON)
  add_subdirectory(python)
endif()

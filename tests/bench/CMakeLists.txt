# Google Benchmark suite: `make bench` builds nsq_bench and writes build/bench.json.
find_package(benchmark REQUIRED)

add_executable(nsq_bench scene_bench.cpp tick_bench.cpp)
target_link_libraries(nsq_bench PRIVATE nsq::app nsq::collision nsq::core
  benchmark::benchmark_main)
target_compile_definitions(nsq_bench PRIVATE NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(nsq_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/collision)
target_compile_options(nsq_bench PRIVATE ${NSQ_WARNINGS})

# The MuJoCo peer of the closed loop (BM_MuJoCoPeerTick, issue 18): Debian's libmujoco-dev,
# which `make bench` installs. A benchmark dependency only; -DNSQ_BENCH_MUJOCO=OFF leaves it out.
option(NSQ_BENCH_MUJOCO "Add the MuJoCo peer (BM_MuJoCoPeerTick) to nsq_bench" ON)
if(NSQ_BENCH_MUJOCO)
  find_package(mujoco CONFIG)
  if(NOT mujoco_FOUND)
    message(FATAL_ERROR "NSQ_BENCH_MUJOCO: MuJoCo not found (Debian: apt-get install "
                        "libmujoco-dev; `make bench` does), or configure with -DNSQ_BENCH_MUJOCO=OFF")
  endif()
  add_library(nsq_mujoco_peer STATIC mujoco_peer.cpp)
  target_link_libraries(nsq_mujoco_peer PUBLIC nsq::app nsq::collision nsq::core mujoco::mujoco)
  target_compile_options(nsq_mujoco_peer PRIVATE ${NSQ_WARNINGS})
  target_sources(nsq_bench PRIVATE mujoco_peer_bench.cpp)
  target_link_libraries(nsq_bench PRIVATE nsq_mujoco_peer)
  # The peer does the same work: its model, distances and torques against ours.
  nsq_add_unit_test(mujoco_peer_test SOURCES mujoco_peer_test.cpp
    LIBS nsq_mujoco_peer nsq::app nsq::collision nsq::core)
endif()
# The decomposition comparison (README, "Obstacle meshes"): prints a table, times nothing else.
add_executable(nsq_decomposition_compare decomposition_compare.cpp)
target_link_libraries(nsq_decomposition_compare PRIVATE nsq::collision)
target_include_directories(nsq_decomposition_compare PRIVATE ${PROJECT_SOURCE_DIR}/tests/collision)
target_compile_definitions(nsq_decomposition_compare PRIVATE NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(nsq_decomposition_compare PRIVATE ${NSQ_WARNINGS})

# Our convex hull against Qhull (libqhull-dev), README "Obstacle meshes".
find_library(NSQ_QHULL_R_LIBRARY qhull_r REQUIRED)
add_executable(nsq_hull_compare hull_compare.cpp)
target_link_libraries(nsq_hull_compare PRIVATE nsq::collision ${NSQ_QHULL_R_LIBRARY})
target_include_directories(nsq_hull_compare PRIVATE ${PROJECT_SOURCE_DIR}/tests/collision)

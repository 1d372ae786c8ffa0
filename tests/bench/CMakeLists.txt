# Google Benchmark suite: `make bench` builds nsq_bench and writes build/bench.json.
find_package(benchmark REQUIRED)

add_executable(nsq_bench scene_bench.cpp tick_bench.cpp)
target_link_libraries(nsq_bench PRIVATE nsq::app nsq::collision nsq::core
  benchmark::benchmark_main)
target_compile_definitions(nsq_bench PRIVATE NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(nsq_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/collision)
target_compile_options(nsq_bench PRIVATE ${NSQ_WARNINGS})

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

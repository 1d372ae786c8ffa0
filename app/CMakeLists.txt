add_library(nsq_app
  world.cpp
  inspect.cpp
  inspect_point.cpp
  inspect_distances.cpp
  obstacle_preparation_json.cpp
  scenario.cpp
  run.cpp
  closed_loop.cpp
  interrupt.cpp
  yaml_reader.cpp
  expect.cpp
  summary_table.cpp
  batch.cpp
  sweep.cpp
  sweep_stats.cpp
  plot.cpp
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

add_executable(nsq main.cpp batch_cli.cpp)
target_link_libraries(nsq PRIVATE nsq::app CLI11::CLI11)
target_compile_options(nsq PRIVATE ${NSQ_WARNINGS})

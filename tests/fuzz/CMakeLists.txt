# libFuzzer targets (clang; `make fuzz`): the scenario reader and the URDF loader. With NSQ_FUZZ
# the whole project is compiled with -fsanitize=address,fuzzer-no-link (coverage for the
# fuzzer); the targets link libFuzzer's main. fuzz_scenario compiles the reader's two sources
# itself rather than linking all of nsq::app (Bullet, the run loop), which it does not use.
foreach(target fuzz_scenario fuzz_urdf)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address ${NSQ_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address)
  target_compile_definitions(${target} PRIVATE NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_sources(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/app/files/scenario.cpp
                                     ${PROJECT_SOURCE_DIR}/app/files/yaml_reader.cpp)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fuzz_scenario PRIVATE NSQ_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(fuzz_scenario PRIVATE nsq::core nsq::collision yaml-cpp)
target_link_libraries(fuzz_urdf PRIVATE nsq::core)

# libFuzzer targets (clang; `make fuzz`): the scenario reader and the URDF loader. The whole
# project is then built with -fsanitize=address,fuzzer-no-link (coverage for the fuzzer); the
# targets link libFuzzer's main.
foreach(target fuzz_scenario fuzz_urdf)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address ${NSQ_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address)
  target_compile_definitions(${target} PRIVATE NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(fuzz_scenario PRIVATE nsq::app)
target_link_libraries(fuzz_urdf PRIVATE nsq::core)

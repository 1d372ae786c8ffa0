# libFuzzer targets (clang; `make fuzz`): the scenario reader on text, the sweep reader and its
# variants, obstacle meshes, the URDF loader. With NSQ_FUZZ the whole project is compiled with
# -fsanitize=address,fuzzer-no-link (coverage for the fuzzer); the targets link libFuzzer's
# main. The two readers open files through RememberedFiles, which loads each file once.
foreach(target fuzz_scenario_text fuzz_sweep fuzz_mesh fuzz_urdf)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address ${NSQ_WARNINGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address)
  target_compile_definitions(${target} PRIVATE NSQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
foreach(target fuzz_scenario_text fuzz_sweep)
  target_sources(${target} PRIVATE remembered_files.cpp)
  target_link_libraries(${target} PRIVATE nsq::app)
endforeach()
target_link_libraries(fuzz_mesh PRIVATE nsq::collision)
target_link_libraries(fuzz_urdf PRIVATE nsq::core)

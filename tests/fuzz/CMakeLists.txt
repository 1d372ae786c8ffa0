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

# fuzz_mesh_fast: fuzz_mesh without AddressSanitizer, the mesh code compiled into it. assimp
# 5.2's OBJ reader allocates and fills a 16 MiB buffer for every file; under ASan each such
# allocation is fresh memory (about 0.4 s an OBJ input on this machine, against 10 ms without),
# which would leave fuzz_mesh at a few inputs a second. `make fuzz` fuzzes with this one, then
# runs the inputs it found, reduced to those adding coverage, through fuzz_mesh (ASan) once each
# (tests/fuzz/run.sh).
# The sources of nsq_collision and nsq_core as those targets list them, so that a file added
# there is compiled here too.
get_target_property(NSQ_COLLISION_SOURCES nsq_collision SOURCES)
get_target_property(NSQ_CORE_SOURCES nsq_core SOURCES)
list(TRANSFORM NSQ_COLLISION_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/collision/)
list(TRANSFORM NSQ_CORE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/core/)
add_executable(fuzz_mesh_fast fuzz_mesh.cpp ${NSQ_COLLISION_SOURCES} ${NSQ_CORE_SOURCES}
                              ${PROJECT_SOURCE_DIR}/collision/assimp_reader.cpp)
# The assimp reader linked in and called directly (an ASan-built module could not be opened
# here), assimp's version as nsq_collision has it.
target_compile_definitions(fuzz_mesh_fast PRIVATE NSQ_ASSIMP_READER_LINKED
                                                  NSQ_ASSIMP_VERSION="${assimp_VERSION}")
target_compile_options(fuzz_mesh_fast PRIVATE -fno-sanitize=address -fsanitize=fuzzer)
target_link_options(fuzz_mesh_fast PRIVATE -fno-sanitize=address -fsanitize=fuzzer)
target_include_directories(fuzz_mesh_fast PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(fuzz_mesh_fast SYSTEM PRIVATE ${NSQ_BULLET_INCLUDE_DIR}
                                                        ${NSQ_MESHOPTIMIZER_INCLUDE_DIR})
target_link_libraries(fuzz_mesh_fast PRIVATE Eigen3::Eigen fcl assimp::assimp ${NSQ_HACD_LIBRARY}
                                             ${NSQ_MESHOPTIMIZER_LIBRARY} urdfdom::urdfdom_model
                                             console_bridge::console_bridge)

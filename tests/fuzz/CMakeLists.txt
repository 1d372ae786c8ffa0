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
set(NSQ_MESH_SOURCES mesh.cpp convex_hull.cpp convex_decomposition.cpp geometry.cpp)
list(TRANSFORM NSQ_MESH_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/collision/)
add_executable(fuzz_mesh_fast fuzz_mesh.cpp ${NSQ_MESH_SOURCES} ${PROJECT_SOURCE_DIR}/core/notes.cpp)
target_compile_options(fuzz_mesh_fast PRIVATE -fno-sanitize=address -fsanitize=fuzzer)
target_link_options(fuzz_mesh_fast PRIVATE -fno-sanitize=address -fsanitize=fuzzer)
target_include_directories(fuzz_mesh_fast PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_mesh_fast PRIVATE Eigen3::Eigen fcl assimp::assimp)

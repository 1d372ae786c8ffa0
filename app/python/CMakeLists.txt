# The Python module `nsq` (pybind11, Debian's pybind11-dev) for Debian's own interpreter,
# /usr/bin/python3 (another python3 may come first on PATH), built into build/app/python/.
# Without pybind11 or Python's headers the rest builds and the module is left out (said once).
set(Python_EXECUTABLE ${NSQ_PYTHON_EXECUTABLE})
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "nsq Python module: not built (needs ${NSQ_PYTHON_EXECUTABLE} with its headers, "
                 "Debian python3-dev, and pybind11, Debian pybind11-dev)")
  return()
endif()

pybind11_add_module(nsq_python
  module.cpp
  numpy_io.cpp
  bind_model.cpp
  bind_quality.cpp
  bind_distances.cpp
  bind_runs.cpp
)
set_target_properties(nsq_python PROPERTIES OUTPUT_NAME nsq)
target_link_libraries(nsq_python PRIVATE nsq::app)
target_compile_options(nsq_python PRIVATE ${NSQ_WARNINGS})
# The type stub beside the module, so that editors and help() see it from the build tree.
configure_file(nsq.pyi ${CMAKE_CURRENT_BINARY_DIR}/nsq.pyi COPYONLY)

# `cmake --install build --component python` (make python-install): the module and its stub
# into the interpreter's site-packages (Debian: /usr/local/lib/python3.11/dist-packages).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE NSQ_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(NSQ_PYTHON_INSTALL_DIR ${NSQ_PYTHON_SITE} CACHE PATH "Where `make python-install` puts nsq")
install(TARGETS nsq_python LIBRARY DESTINATION ${NSQ_PYTHON_INSTALL_DIR} COMPONENT python)
# The mesh reader module beside the module, where collision/mesh.cpp looks for it first.
install(TARGETS nsq_assimp_reader LIBRARY DESTINATION ${NSQ_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES nsq.pyi DESTINATION ${NSQ_PYTHON_INSTALL_DIR} COMPONENT python)

# The Python module's tests (pytest, Debian python3-pytest), label `python`, run with Debian's
# interpreter (NSQ_SYSTEM_PYTHON, /usr/bin/python3) and the module built in this tree. One ctest
# test per file, so that `ctest -j` runs them side by side.
if(NOT TARGET nsq_python)
  return()
endif()

set(NSQ_PYTHON_TEST_ENV
  "PYTHONPATH=$<TARGET_FILE_DIR:nsq_python>"
  "NSQ_BINARY=$<TARGET_FILE:nsq>"
  "NSQ_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "PYTHONDONTWRITEBYTECODE=1")

foreach(name model quality distances runs errors example)
  add_test(NAME python.${name}
           COMMAND ${NSQ_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "${NSQ_PYTHON_TEST_ENV}")
endforeach()

# The threads figure (threads_benchmark.py): prints it; fails only when the threads' results
# differ from the sequential runs.
add_test(NAME python.threads_benchmark
         COMMAND ${NSQ_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/threads_benchmark.py 1)
set_tests_properties(python.threads_benchmark PROPERTIES LABELS python TIMEOUT 120
                     ENVIRONMENT "${NSQ_PYTHON_TEST_ENV}")

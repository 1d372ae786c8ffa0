# The replay page of `nsq view`: src/main.js and three.js bundled by esbuild (build.mjs) into
# one HTML template. Every npm package comes from package-lock.json (`npm ci`, into the build
# folder). Optional: without node and npm, nsq and its other tests build and run, and
# `nsq view` says what is missing.
option(NSQ_BUILD_VIEWER "Build the browser replay page (needs node and npm)" ON)
find_program(NSQ_NODE node)
find_program(NSQ_NPM npm)
if(NOT NSQ_BUILD_VIEWER OR NOT NSQ_NODE OR NOT NSQ_NPM)
  message(STATUS "nsq: the replay page (nsq view) is not built: NSQ_BUILD_VIEWER=${NSQ_BUILD_VIEWER}, "
                 "node: ${NSQ_NODE}, npm: ${NSQ_NPM}")
  return()
endif()

set(modules ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(installed ${modules}/npm-ci.stamp)
file(MAKE_DIRECTORY ${modules})
add_custom_command(
  OUTPUT ${installed}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${modules}
  COMMAND ${NSQ_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${installed}
  WORKING_DIRECTORY ${modules}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: three, esbuild, puppeteer-core, pngjs from app/viewer/package-lock.json"
  VERBATIM)

set(template ${CMAKE_CURRENT_BINARY_DIR}/replay_template.html)
add_custom_command(
  OUTPUT ${template}
  COMMAND ${NSQ_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${modules} ${template}
  DEPENDS ${installed} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs
          ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js ${CMAKE_CURRENT_SOURCE_DIR}/src/page.html
  COMMENT "esbuild: the replay page template"
  VERBATIM)
add_custom_target(nsq_viewer ALL DEPENDS ${template})

set(NSQ_VIEWER_TEMPLATE ${template} PARENT_SCOPE)
set(NSQ_VIEWER_MODULES ${modules} CACHE INTERNAL "node_modules of the replay page and its test")

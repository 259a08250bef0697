# ctest fixture of mcap_validate_official: copies validate.mjs and the npm manifests to
# NODE_DIR and runs `npm ci` there when package-lock.json changed since the last install.
# cmake -DSOURCE_DIR=test/mcap -DNODE_DIR=<build>/test/mcap/node -DNPM=npm -P npm_install.cmake
file(MAKE_DIRECTORY ${NODE_DIR})
foreach(f package.json package-lock.json validate.mjs)
  configure_file(${SOURCE_DIR}/${f} ${NODE_DIR}/${f} COPYONLY)
endforeach()
file(SHA256 ${SOURCE_DIR}/package-lock.json lock_hash)
set(stamp ${NODE_DIR}/node_modules/.humanav-installed-lock)
set(installed "")
if(EXISTS ${stamp})
  file(READ ${stamp} installed)
endif()
if(installed STREQUAL lock_hash)
  message(STATUS "npm dependencies up to date in ${NODE_DIR}")
  return()
endif()
execute_process(COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${NODE_DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "npm ci failed (${rc}) in ${NODE_DIR}: the npm registry must be reachable once to install "
                      "@mcap/core, @mcap/support, @mcap/nodejs and @foxglove/omgidl-* from package-lock.json")
endif()
file(WRITE ${stamp} ${lock_hash})

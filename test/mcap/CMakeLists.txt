# MCAP tests (label mcap):
#   test_mcap_library       the writer and reader on their own, damaged files included
#   test_mcap_tool_parts    topic selection, player plan and clock, progress lines (no DDS)
#   test_mcap_record_play   humanav_record / humanav_play end to end: bytes, timing, damage, options
#   test_mcap_zero_loss     300 reliable 640x480 images at 30 Hz: the file holds every one
#   mcap_validate_official  the recordings above through @mcap/core and Foxglove's CDR decoder
set(MCAP_TEST_OUT ${CMAKE_CURRENT_BINARY_DIR}/recordings)
find_package(ZLIB REQUIRED)

humanav_test(test_mcap_library SOURCES test_mcap_library.cpp DEPS humanav_mcap LABELS "mcap;unit" TIMEOUT 120)
humanav_test(test_mcap_tool_parts SOURCES test_tool_parts.cpp DEPS humanav_recorder humanav_player
  LABELS "mcap;unit" TIMEOUT 60)

humanav_test(test_mcap_record_play SOURCES test_record_play.cpp
  DEPS humanav_recorder humanav_player humanav_contract humanav_test_pattern ZLIB::ZLIB LABELS mcap TIMEOUT 180)
humanav_test(test_mcap_zero_loss SOURCES test_zero_loss.cpp
  DEPS humanav_recorder humanav_contract humanav_test_pattern ZLIB::ZLIB LABELS mcap TIMEOUT 120)
# The publisher uses the topic's production profile: a reliable keep-all writer, so the count
# must be exact even while other tests load the machine (docs/recording.md).
add_dependencies(test_mcap_record_play humanav_record humanav_play)
add_dependencies(test_mcap_zero_loss humanav_record)
foreach(t test_mcap_record_play test_mcap_zero_loss)
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "HUMANAV_MCAP_TEST_OUT=${MCAP_TEST_OUT}")
  set_property(TEST ${t} APPEND PROPERTY FIXTURES_SETUP mcap_recordings)
endforeach()

# The official TypeScript reader: npm deps installed into the build tree (not the sources) from
# the committed package-lock.json; re-installed only when the lock changes.
find_program(HUMANAV_NODE node)
find_program(HUMANAV_NPM npm)
if(NOT HUMANAV_NODE OR NOT HUMANAV_NPM)
  message(WARNING "node/npm not found (package nodejs): mcap_validate_official will fail")
endif()
set(MCAP_NODE_DIR ${CMAKE_CURRENT_BINARY_DIR}/node)
add_test(NAME mcap_npm_install
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DNODE_DIR=${MCAP_NODE_DIR} -DNPM=${HUMANAV_NPM}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/npm_install.cmake)
set_tests_properties(mcap_npm_install PROPERTIES FIXTURES_SETUP mcap_npm LABELS mcap TIMEOUT 300)
add_test(NAME mcap_validate_official
  COMMAND ${HUMANAV_NODE} ${MCAP_NODE_DIR}/validate.mjs --self-test --dir ${MCAP_TEST_OUT})
set_tests_properties(mcap_validate_official PROPERTIES
  FIXTURES_REQUIRED "mcap_npm;mcap_recordings" LABELS mcap TIMEOUT 180)

# Tests of the topic tool (label topic): the CDR decoder on bytes Cyclone serialized, its printer,
# the parts of humanav_topic that need no bus, and humanav_topic end to end.
add_library(humanav_test_cyclone_cdr STATIC cyclone_cdr.cpp)
target_link_libraries(humanav_test_cyclone_cdr PUBLIC humanav_dds)

humanav_test(test_topic_cdr
  SOURCES test_cdr_schema.cpp test_cdr_decoder.cpp test_cdr_printer.cpp
  DEPS humanav_cdr humanav_test_cyclone_cdr humanav_contract LABELS topic)
humanav_test(test_topic_parts SOURCES test_topic_parts.cpp DEPS humanav_topic_tool LABELS topic)
humanav_test(test_topic_cli SOURCES test_topic_cli.cpp DEPS humanav_contract LABELS topic TIMEOUT 180)
add_dependencies(test_topic_cli humanav_topic humanav_test_pattern_node)

# GCC 12 reports "literal" + std::string as overlapping memcpy (false positive, GCC bug 105329).
foreach(t test_topic_cdr test_topic_parts test_topic_cli humanav_test_cyclone_cdr)
  target_compile_options(${t} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endforeach()

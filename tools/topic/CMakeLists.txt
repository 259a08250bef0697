# humanav_topic list|echo|hz: inspect the live topics of a deployment.
add_subdirectory(cdr)

# The commands as a library, so tests can call their parts (list printing, rate statistics).
humanav_library(humanav_topic_tool
  SOURCES src/options.cpp src/topic_list.cpp src/rate_statistics.cpp src/subscription.cpp
          src/list.cpp src/echo.cpp src/hz.cpp
  DEPS humanav_cdr humanav_dds humanav_runtime)
# GCC 12 reports "literal" + std::string as overlapping memcpy (false positive, GCC bug 105329).
target_compile_options(humanav_topic_tool PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

humanav_executable(humanav_topic SOURCES main.cpp DEPS humanav_topic_tool CLI11::CLI11)

# humanav_cdr: decodes serialized samples of any IDL type from its schema text (TypeInfo::schema).
# It depends on nothing but the standard library, so tests and tools can use it without DDS.
humanav_library(humanav_cdr SOURCES src/schema.cpp src/value.cpp src/decoder.cpp src/printer.cpp)
# GCC 12 reports "literal" + std::string as overlapping memcpy (false positive, GCC bug 105329).
target_compile_options(humanav_cdr PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

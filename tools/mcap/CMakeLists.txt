# humanav_mcap: our own MCAP writer and reader (Debian 12 has no MCAP package).
# Chunk compression with libzstd and liblz4, CRC-32 from zlib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

humanav_library(humanav_mcap
  SOURCES src/record_codec.cpp src/codec.cpp src/writer.cpp src/reader.cpp src/linear_scan.cpp
  PRIVATE_DEPS PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)

# Small pieces the humanav_record and humanav_play executables share (lists, units, progress).
add_subdirectory(cli)

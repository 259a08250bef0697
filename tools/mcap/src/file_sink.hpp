#pragma once
// The output file of the writer: counts the offset and keeps the running CRCs of the data
// and summary sections (internal to humanav_mcap).

#include "codec.hpp"

#include <humanav/mcap/records.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>

#include <unistd.h>

namespace humanav::mcap::detail {

class FileSink {
 public:
  explicit FileSink(const std::filesystem::path& path) : path_(path.string()) {
    file_ = std::fopen(path_.c_str(), "wb");
    if (!file_) fail("cannot create");
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  }
  ~FileSink() {
    if (file_) std::fclose(file_);
  }
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  void write(std::span<const uint8_t> bytes) {
    if (bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("cannot write");
    if (in_data_section_) data_crc_ = crc32(data_crc_, bytes);
    if (in_summary_section_) summary_crc_ = crc32(summary_crc_, bytes);
    offset_ += bytes.size();
  }
  /// Pushes buffered bytes to the OS, so a killed recorder leaves them in the file.
  void flush() {
    if (std::fflush(file_) != 0) fail("cannot write");
  }
  /// Flushes, syncs to disk and closes.
  void close() {
    flush();
    if (::fsync(fileno(file_)) != 0 && errno != EINVAL) fail("cannot sync");
    int rc = std::fclose(file_);
    file_ = nullptr;
    if (rc != 0) fail("cannot close");
  }

  uint64_t offset() const { return offset_; }
  uint32_t data_crc() const { return data_crc_; }
  uint32_t summary_crc() const { return summary_crc_; }
  void end_data_section() { in_data_section_ = false; }
  void begin_summary_section() {
    in_summary_section_ = true;
    summary_crc_ = 0;
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw McapError(std::string(what) + " " + path_ + ": " + std::strerror(errno));
  }

  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  uint32_t summary_crc_ = 0;
  bool in_data_section_ = true;
  bool in_summary_section_ = false;
};

}  // namespace humanav::mcap::detail

#pragma once
// Chunk compression (zstd, LZ4 frame) and CRC-32 (internal to humanav_mcap).

#include <humanav/mcap/records.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::mcap::detail {

/// CRC-32/IEEE (zlib's), continued from `crc` (start with 0).
uint32_t crc32(uint32_t crc, std::span<const uint8_t> bytes);

/// Compresses whole chunks; keeps the codec context between chunks.
class Compressor {
 public:
  /// `level` 0 picks a fast default suitable for live recording.
  Compressor(Compression compression, int level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  /// Compresses `in` into `out` (replaced). Throws McapError when the codec fails.
  void compress(std::span<const uint8_t> in, std::vector<uint8_t>& out);
  Compression compression() const { return compression_; }

 private:
  Compression compression_;
  int level_;
  void* zstd_context_ = nullptr;
};

/// Decompresses a chunk's records named `compression` ("", "zstd", "lz4") into exactly
/// `uncompressed_size` bytes. Returns an empty string on success, otherwise what went wrong.
std::string decompress(std::string_view compression, std::span<const uint8_t> in, uint64_t uncompressed_size,
                       std::vector<uint8_t>& out);

/// Decompresses as much as possible of a cut-off compressed stream (a truncated file): `out`
/// receives the bytes that could be decoded, at most `max_size`.
void decompress_prefix(std::string_view compression, std::span<const uint8_t> in, uint64_t max_size,
                       std::vector<uint8_t>& out);

/// True for the compression names this implementation reads.
bool known_compression(std::string_view compression);

}  // namespace humanav::mcap::detail

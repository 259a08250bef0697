#include "codec.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <optional>

namespace humanav::mcap::detail {

uint32_t crc32(uint32_t crc, std::span<const uint8_t> bytes) {
  return static_cast<uint32_t>(::crc32_z(crc, bytes.data(), bytes.size()));
}

bool known_compression(std::string_view compression) {
  return compression.empty() || compression == "zstd" || compression == "lz4";
}

Compressor::Compressor(Compression compression, int level) : compression_(compression), level_(level) {
  if (compression_ == Compression::zstd) {
    zstd_context_ = ZSTD_createCCtx();
    if (!zstd_context_) throw McapError("zstd: cannot create a compression context");
    // Level 1 keeps up with several 30 Hz camera streams on one core; higher levels save
    // little on images and cost a lot of CPU on the robot.
    if (level_ == 0) level_ = 1;
  }
}

Compressor::~Compressor() {
  if (zstd_context_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_context_));
}

void Compressor::compress(std::span<const uint8_t> in, std::vector<uint8_t>& out) {
  switch (compression_) {
    case Compression::none:
      out.assign(in.begin(), in.end());
      return;
    case Compression::zstd: {
      out.resize(ZSTD_compressBound(in.size()));
      size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_context_), out.data(), out.size(), in.data(), in.size(),
                                   level_);
      if (ZSTD_isError(n)) throw McapError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return;
    }
    case Compression::lz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof prefs);
      // 64 KiB blocks (the LZ4 default) let a reader recover most of a chunk cut off by a crash.
      prefs.frameInfo.blockSizeID = LZ4F_max64KB;
      prefs.frameInfo.contentSize = in.size();
      prefs.compressionLevel = level_;
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) throw McapError(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return;
    }
  }
}

namespace {

// The output buffer of a streaming decode grows on demand up to `max_size`, so a damaged
// size field in a cut-off chunk cannot make us allocate gigabytes up front.
bool grow(std::vector<uint8_t>& out, size_t used, uint64_t max_size) {
  if (used < out.size()) return true;
  if (out.size() >= max_size) return false;
  out.resize(static_cast<size_t>(std::min<uint64_t>(max_size, std::max<size_t>(2 * out.size(), 1 << 20))));
  return true;
}

// Streams an LZ4 frame into `out` until the input or `max_size` output is used up.
// Returns the codec error, empty if none; `complete` tells whether the frame ended.
std::string lz4_stream(std::span<const uint8_t> in, uint64_t max_size, std::vector<uint8_t>& out, bool& complete) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return "lz4: cannot create a context";
  out.clear();
  size_t in_pos = 0, out_pos = 0;
  std::string error;
  complete = false;
  while (in_pos < in.size() && grow(out, out_pos, max_size)) {
    size_t in_len = in.size() - in_pos, out_len = out.size() - out_pos;
    size_t hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_len, in.data() + in_pos, &in_len, nullptr);
    if (LZ4F_isError(hint)) {
      error = std::string("lz4: ") + LZ4F_getErrorName(hint);
      break;
    }
    in_pos += in_len;
    out_pos += out_len;
    if (hint == 0) {
      complete = true;
      break;
    }
  }
  LZ4F_freeDecompressionContext(ctx);
  out.resize(out_pos);
  return error;
}

std::string zstd_stream(std::span<const uint8_t> in, uint64_t max_size, std::vector<uint8_t>& out) {
  ZSTD_DStream* ctx = ZSTD_createDStream();
  if (!ctx) return "zstd: cannot create a context";
  out.clear();
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  size_t out_pos = 0;
  std::string error;
  while (input.pos < input.size && grow(out, out_pos, max_size)) {
    ZSTD_outBuffer output{out.data(), out.size(), out_pos};
    size_t rc = ZSTD_decompressStream(ctx, &output, &input);
    out_pos = output.pos;
    if (ZSTD_isError(rc)) {
      error = std::string("zstd: ") + ZSTD_getErrorName(rc);
      break;
    }
    if (rc == 0) break;  // frame complete
  }
  ZSTD_freeDStream(ctx);
  out.resize(out_pos);
  return error;
}

// The content size an LZ4 frame header declares (writers may leave it out).
std::optional<uint64_t> lz4_content_size(std::span<const uint8_t> in) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return std::nullopt;
  LZ4F_frameInfo_t info;
  std::memset(&info, 0, sizeof info);
  size_t consumed = in.size();
  size_t rc = LZ4F_getFrameInfo(ctx, &info, in.data(), &consumed);
  LZ4F_freeDecompressionContext(ctx);
  if (LZ4F_isError(rc) || info.contentSize == 0) return std::nullopt;
  return info.contentSize;
}

}  // namespace

std::string decompress(std::string_view compression, std::span<const uint8_t> in, uint64_t uncompressed_size,
                       std::vector<uint8_t>& out) {
  if (compression.empty()) {
    if (in.size() != uncompressed_size)
      return "uncompressed records are " + std::to_string(in.size()) + " bytes, the chunk says " +
             std::to_string(uncompressed_size);
    out.assign(in.begin(), in.end());
    return {};
  }
  if (compression == "zstd") {
    // A damaged size field must not make us allocate gigabytes: the frame knows its size.
    unsigned long long frame_size = ZSTD_getFrameContentSize(in.data(), in.size());
    if (frame_size == ZSTD_CONTENTSIZE_ERROR) return "zstd: not a zstd frame";
    if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size)
      return "zstd frame holds " + std::to_string(frame_size) + " bytes, the chunk says " +
             std::to_string(uncompressed_size);
    out.resize(uncompressed_size);
    size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) return std::string("zstd decompression failed: ") + ZSTD_getErrorName(n);
    if (n != uncompressed_size)
      return "zstd decompressed " + std::to_string(n) + " bytes, the chunk says " + std::to_string(uncompressed_size);
    return {};
  }
  if (compression == "lz4") {
    if (auto frame_size = lz4_content_size(in); frame_size && *frame_size != uncompressed_size)
      return "lz4 frame holds " + std::to_string(*frame_size) + " bytes, the chunk says " +
             std::to_string(uncompressed_size);
    bool complete = false;
    std::string error = lz4_stream(in, uncompressed_size, out, complete);
    if (!error.empty()) return error;
    if (!complete || out.size() != uncompressed_size)
      return "lz4 decompressed " + std::to_string(out.size()) + " bytes, the chunk says " +
             std::to_string(uncompressed_size);
    return {};
  }
  return "unsupported compression '" + std::string(compression) + "'";
}

void decompress_prefix(std::string_view compression, std::span<const uint8_t> in, uint64_t max_size,
                       std::vector<uint8_t>& out) {
  if (compression.empty()) {
    auto n = std::min<uint64_t>(in.size(), max_size);
    out.assign(in.begin(), in.begin() + static_cast<ptrdiff_t>(n));
  } else if (compression == "zstd") {
    zstd_stream(in, max_size, out);
  } else if (compression == "lz4") {
    bool complete = false;
    lz4_stream(in, max_size, out, complete);
  } else {
    out.clear();
  }
}

}  // namespace humanav::mcap::detail

#pragma once
// LzfStream: the bytes a PCD's binary_compressed block holds, decompressed as they are read.
// PCL's lzfDecompress needs the whole block and its whole output at once; this keeps only
// the last 8 KiB it produced (the farthest an LZF back-reference reaches) and a buffer of
// input, so a cloud's x, y and z (each field's values lie together in that block) can each
// be read by a stream of its own, a chunk at a time. Throws EngineError(InvalidFormat)
// naming the file for data that is not LZF, or that ends before the bytes asked for.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace drift {

class LzfStream {
 public:
  // The block of `compressed` bytes at `offset` in the file, `decompressed` bytes once
  // decompressed (the sizes PCL writes in front of it).
  LzfStream(const std::string& path, std::uint64_t offset, std::uint64_t compressed, std::uint64_t decompressed);

  void read(std::uint8_t* out, std::size_t n);  // the next n bytes
  void skip(std::uint64_t n);                   // passes over the next n bytes

 private:
  void decode();  // one more literal run or back-reference into window_
  void refill();  // the next block of compressed bytes into in_
  std::uint8_t next_in();
  [[noreturn]] void corrupt(const std::string& why) const;

  std::string path_;
  std::ifstream file_;
  std::uint64_t in_left_ = 0;  // compressed bytes not yet read from the file
  std::vector<std::uint8_t> in_;
  std::size_t in_at_ = 0;
  std::uint64_t out_left_ = 0;   // decompressed bytes not yet produced
  std::vector<std::uint8_t> window_;  // produced; window_[taken_..] not yet given out
  std::size_t taken_ = 0;
};

}  // namespace drift

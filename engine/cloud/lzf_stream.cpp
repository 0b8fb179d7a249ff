#include "engine/cloud/lzf_stream.hpp"

#include <algorithm>
#include <cstring>

#include "engine/cloud/cloud_file_checks.hpp"

namespace drift {

namespace {

constexpr std::size_t kReach = 8192;         // an LZF back-reference's farthest distance
constexpr std::size_t kInBlock = 1u << 16;   // compressed bytes read at a time
constexpr std::size_t kKeep = 1u << 16;      // produced bytes kept before the window is moved down

}  // namespace

LzfStream::LzfStream(const std::string& path, std::uint64_t offset, std::uint64_t compressed, std::uint64_t decompressed)
    : path_(path), file_(path, std::ios::binary), in_left_(compressed), out_left_(decompressed) {
  if (!file_) corrupt("cannot be opened");
  file_.seekg(static_cast<std::streamoff>(offset));
}

void LzfStream::corrupt(const std::string& why) const { bad_cloud_file(path_, "its compressed data " + why); }

void LzfStream::refill() {
  if (in_left_ == 0) corrupt("ends in the middle of a run");
  in_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(kInBlock, in_left_)));
  file_.read(reinterpret_cast<char*>(in_.data()), static_cast<std::streamsize>(in_.size()));
  if (file_.gcount() != static_cast<std::streamsize>(in_.size())) corrupt("is shorter than its header says");
  in_left_ -= in_.size();
  in_at_ = 0;
}

std::uint8_t LzfStream::next_in() {
  if (in_at_ == in_.size()) refill();
  return in_[in_at_++];
}

void LzfStream::decode() {
  if (out_left_ == 0 || (in_at_ == in_.size() && in_left_ == 0)) corrupt("ends before the points its header counts");
  // The window keeps kReach bytes before those not yet given out, for back-references.
  if (taken_ > kKeep + kReach) {
    window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(taken_ - kReach));
    taken_ = kReach;
  }
  const unsigned ctrl = next_in();
  std::size_t length;
  if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
    length = ctrl + 1;
    if (length > out_left_) corrupt("holds more than its header says");
    std::size_t at = window_.size();
    window_.resize(at + length);
    for (std::size_t left = length; left > 0;) {
      if (in_at_ == in_.size()) refill();
      const std::size_t k = std::min(left, in_.size() - in_at_);
      std::memcpy(window_.data() + at, in_.data() + in_at_, k);
      in_at_ += k, at += k, left -= k;
    }
  } else {  // a back-reference: length and distance in the control byte and after it
    length = ctrl >> 5;
    if (length == 7) length += next_in();
    length += 2;
    const std::size_t distance = ((static_cast<std::size_t>(ctrl & 0x1f) << 8) | next_in()) + 1;
    if (distance > window_.size()) corrupt("refers back before its start");
    if (length > out_left_) corrupt("holds more than its header says");
    // Byte by byte: a reference may overlap the bytes it writes.
    const std::size_t at = window_.size();
    window_.resize(at + length);
    for (std::size_t k = at; k < at + length; ++k) window_[k] = window_[k - distance];
  }
  out_left_ -= length;
}

void LzfStream::read(std::uint8_t* out, std::size_t n) {
  while (n > 0) {
    if (taken_ == window_.size()) decode();
    const std::size_t k = std::min(n, window_.size() - taken_);
    std::memcpy(out, window_.data() + taken_, k);
    taken_ += k;
    out += k;
    n -= k;
  }
}

void LzfStream::skip(std::uint64_t n) {
  while (n > 0) {
    if (taken_ == window_.size()) decode();
    const auto k = static_cast<std::size_t>(std::min<std::uint64_t>(n, window_.size() - taken_));
    taken_ += k;
    n -= k;
  }
}

}  // namespace drift

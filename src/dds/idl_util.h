#pragma once
// Helpers for filling and reading idlc's C types: sequences allocated with dds_alloc (freed by
// dds_sample_free through OwnedSample), strings that are never null (ROS 2 and Cyclone expect ""
// rather than a null pointer), and read-only views of received sequences.

#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <dds/dds.h>

namespace dtmpc::dds {

/// A heap copy of `s` for a string field (freed with the sample).
inline char* dup(std::string_view s) {
  char* p = static_cast<char*>(dds_alloc(s.size() + 1));
  std::memcpy(p, s.data(), s.size());
  p[s.size()] = '\0';
  return p;
}

/// A received string field ("" for a null pointer).
inline std::string str(const char* s) { return s == nullptr ? std::string() : std::string(s); }

template <class Seq>
using SeqElement = std::remove_pointer_t<decltype(Seq::_buffer)>;

/// Gives `seq` n zero-initialised elements (its previous buffer must be empty) and returns them.
template <class Seq>
std::span<SeqElement<Seq>> resize(Seq& seq, size_t n) {
  using E = SeqElement<Seq>;
  seq._maximum = static_cast<uint32_t>(n);
  seq._length = static_cast<uint32_t>(n);
  seq._release = true;
  seq._buffer = nullptr;
  if (n > 0) {
    seq._buffer = static_cast<E*>(dds_alloc(n * sizeof(E)));
    std::memset(static_cast<void*>(seq._buffer), 0, n * sizeof(E));
  }
  return {seq._buffer, n};
}

/// The elements of a received sequence.
template <class Seq>
std::span<const SeqElement<Seq>> view(const Seq& seq) {
  if (seq._buffer == nullptr) return {};
  return {seq._buffer, seq._length};
}

/// Copies `values` into a numeric sequence.
template <class Seq, class T>
void assign(Seq& seq, const std::vector<T>& values) {
  auto out = resize(seq, values.size());
  for (size_t i = 0; i < values.size(); ++i) out[i] = static_cast<SeqElement<Seq>>(values[i]);
}

/// A received numeric sequence as a vector of double.
template <class Seq>
std::vector<double> doubles(const Seq& seq) {
  const auto v = view(seq);
  return std::vector<double>(v.begin(), v.end());
}

}  // namespace dtmpc::dds

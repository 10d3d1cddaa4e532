#pragma once
// Raw little helpers for the engine's state file: trivially copyable values and vectors of them,
// written byte for byte (the state is only promised to reload on the same binary and instruction set).
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "Error.h"

namespace sgf::binary {

template <class T>
void put(std::ostream& out, const T& value) {
  static_assert(std::is_standard_layout_v<T>);  // plain values and Eigen's fixed-size types
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
void get(std::istream& in, T& value) {
  static_assert(std::is_standard_layout_v<T>);  // plain values and Eigen's fixed-size types
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw Error(ErrorKind::Runtime, "engine state truncated");
}

template <class T>
void putVector(std::ostream& out, const std::vector<T>& v) {
  put(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

template <class T>
void getVector(std::istream& in, std::vector<T>& v, std::uint64_t maxSize = 1ull << 34) {
  std::uint64_t n = 0;
  get(in, n);
  if (n > maxSize / sizeof(T)) throw Error(ErrorKind::Runtime, "engine state corrupt (array of " + std::to_string(n) + ")");
  v.resize(n);
  if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw Error(ErrorKind::Runtime, "engine state truncated");
}

inline void putString(std::ostream& out, const std::string& s) { putVector(out, std::vector<char>(s.begin(), s.end())); }

inline std::string getString(std::istream& in) {
  std::vector<char> v;
  getVector(in, v, 1u << 24);
  return {v.begin(), v.end()};
}

}  // namespace sgf::binary

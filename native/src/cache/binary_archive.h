#pragma once
// A small little-endian binary archive for the prepared-shape cache: scalars, strings, vectors and
// Eigen matrices, written into a byte buffer and read back with every length checked against the
// bytes left. A reader never allocates more than the buffer could hold and never reads past its
// end, so a truncated or corrupted file gives an ArchiveError, not a crash or a huge allocation.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace symcorr::cache_detail {

struct ArchiveError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// 64-bit FNV-1a over `size` bytes, continuing from `h` (deterministic, platform independent).
inline std::uint64_t fnv1a(const void* data, size_t size, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

class ArchiveWriter {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "pod() needs a trivially copyable type");
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void boolean(bool v) { pod<std::uint8_t>(v ? 1 : 0); }
  void size(size_t n) { pod<std::uint64_t>(n); }
  void string(const std::string& s) {
    size(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    size(v.size());
    if (!v.empty()) raw(v.data(), v.size() * sizeof(T));
  }
  void bools(const std::vector<bool>& v) {
    size(v.size());
    for (bool b : v) boolean(b);
  }
  template <class T>
  void nested(const std::vector<std::vector<T>>& v) {
    size(v.size());
    for (const auto& x : v) vec(x);
  }
  template <class Derived>
  void matrix(const Eigen::PlainObjectBase<Derived>& m) {
    size(static_cast<size_t>(m.rows()));
    size(static_cast<size_t>(m.cols()));
    if (m.size() > 0) raw(m.data(), static_cast<size_t>(m.size()) * sizeof(typename Derived::Scalar));
  }
  void raw(const void* data, size_t n) {
    const auto* p = static_cast<const char*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class ArchiveReader {
 public:
  ArchiveReader(const char* data, size_t size) : p_(data), end_(data + size) {}

  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable<T>::value, "pod() needs a trivially copyable type");
    need(sizeof(T));
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  bool boolean() {
    const auto b = pod<std::uint8_t>();
    if (b > 1) throw ArchiveError("bad boolean");
    return b == 1;
  }
  /// A count of elements of `element_bytes` each that must fit in the bytes left.
  size_t size(size_t element_bytes = 1) {
    const auto n = pod<std::uint64_t>();
    if (element_bytes > 0 && n > left() / element_bytes) throw ArchiveError("length beyond the end of the data");
    return static_cast<size_t>(n);
  }
  std::string string() {
    const size_t n = size(1);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  template <class T>
  std::vector<T> vec() {
    const size_t n = size(sizeof(T));
    std::vector<T> v(n);
    if (n) {
      std::memcpy(v.data(), p_, n * sizeof(T));
      p_ += n * sizeof(T);
    }
    return v;
  }
  std::vector<bool> bools() {
    const size_t n = size(1);
    std::vector<bool> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = boolean();
    return v;
  }
  template <class T>
  std::vector<std::vector<T>> nested() {
    const size_t n = size(8);
    std::vector<std::vector<T>> v(n);
    for (auto& x : v) x = vec<T>();
    return v;
  }
  template <class M>
  void matrix(M& m) {
    using Scalar = typename M::Scalar;
    const auto rows = pod<std::uint64_t>(), cols = pod<std::uint64_t>();
    if (M::ColsAtCompileTime != Eigen::Dynamic && cols != static_cast<std::uint64_t>(M::ColsAtCompileTime))
      throw ArchiveError("matrix with the wrong number of columns");
    if (cols != 0 && rows > left() / sizeof(Scalar) / cols) throw ArchiveError("matrix beyond the end of the data");
    m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    const size_t n = static_cast<size_t>(rows * cols) * sizeof(Scalar);
    if (n) std::memcpy(m.data(), p_, n);
    p_ += n;
  }
  size_t left() const { return static_cast<size_t>(end_ - p_); }

 private:
  void need(size_t n) const {
    if (left() < n) throw ArchiveError("unexpected end of the data");
  }
  const char* p_;
  const char* end_;
};

}  // namespace symcorr::cache_detail

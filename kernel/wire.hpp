#pragma once
// Results as bytes, to pass them between the ranks of a job (kernel/ranks.hpp). Numbers travel as their bytes,
// so a double arrives exactly as it was computed: a mean or a cost computed from received results is bitwise the
// one the computing rank would have got. A struct travels as the fields its wire_fields() overload names (found
// by argument-dependent lookup, next to the struct); numbers, strings, Vec3 and vectors of them need none.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "kernel/vec3.hpp"

namespace aerobpm {

namespace wire_detail {
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
inline constexpr bool is_plain = std::is_arithmetic_v<T> || std::is_enum_v<T>;
}  // namespace wire_detail

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    using namespace wire_detail;
    if constexpr (is_plain<T>) {
      raw(&v, sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(std::uint64_t(v.size()));
      raw(v.data(), v.size());
    } else if constexpr (std::is_same_v<T, Vec3>) {
      put(v.x()), put(v.y()), put(v.z());
    } else if constexpr (is_vector<T>::value) {
      static_assert(!std::is_same_v<typename T::value_type, bool>, "std::vector<bool> has no bytes to send");
      put(std::uint64_t(v.size()));
      if constexpr (is_plain<typename T::value_type>)
        raw(v.data(), v.size() * sizeof(typename T::value_type));
      else
        for (const auto& e : v) put(e);
    } else {
      // wire_fields takes a mutable reference so that one listing serves both directions; it is only read here.
      std::apply([this](const auto&... f) { (put(f), ...); }, wire_fields(const_cast<T&>(v)));
    }
  }
  std::string take() { return std::move(bytes_); }

 private:
  void raw(const void* p, std::size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  void get(T& v) {
    using namespace wire_detail;
    if constexpr (is_plain<T>) {
      raw(&v, sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      v.resize(count(1));
      raw(v.data(), v.size());
    } else if constexpr (std::is_same_v<T, Vec3>) {
      get(v.x()), get(v.y()), get(v.z());
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      v.resize(count(is_plain<E> ? sizeof(E) : 1));
      if constexpr (is_plain<E>)
        raw(v.data(), v.size() * sizeof(E));
      else
        for (auto& e : v) get(e);
    } else {
      std::apply([this](auto&... f) { (get(f), ...); }, wire_fields(v));
    }
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  // An element count, checked against the bytes left (each element takes at least `least` bytes), so that a
  // damaged message fails here rather than allocating without bound.
  std::size_t count(std::size_t least) {
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - at_) / least) throw std::runtime_error("a message between ranks is cut short");
    return std::size_t(n);
  }
  void raw(void* p, std::size_t n) {
    if (n > bytes_.size() - at_) throw std::runtime_error("a message between ranks is cut short");
    if (n) std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

template <class T>
std::string to_bytes(const T& v) {
  ByteWriter w;
  w.put(v);
  return w.take();
}

template <class T>
T from_bytes(std::string_view bytes) {
  ByteReader r(bytes);
  T v{};
  r.get(v);
  if (!r.done()) throw std::runtime_error("a message between ranks is longer than what it holds");
  return v;
}

}  // namespace aerobpm

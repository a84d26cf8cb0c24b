// Binary checkpoint streams. A state's fields are listed once, in one visitor function called
// with either a Writer or a Reader (see Simulation::checkpoint_fields), so the written and the
// read field lists cannot drift apart. Every field is stored with its name and size, and the
// reader checks both: a checkpoint of another version or a truncated file is an error naming
// the field, never a silently wrong state.
//
// Views are copied to the host (create_mirror_view_and_copy: no copy on host backends) and
// stored in row-major order whatever their layout, so a checkpoint written on one backend
// reads on any other. Numbers are stored in the machine's byte order; the header records it.
#pragma once
#include <Kokkos_Core.hpp>

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace rolldem::checkpoint {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

namespace detail {

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

// The same View type on the host, row-major: the stored form of any View.
template <class V>
using HostRowMajor =
    Kokkos::View<typename V::non_const_data_type, Kokkos::LayoutRight, Kokkos::HostSpace>;

// A layout with the given extents (static extents included; the View ignores them).
template <class Layout>
Layout layout_of(const std::uint64_t (&e)[8]) {
  return Layout(e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]);
}

} // namespace detail

class Writer {
public:
  explicit Writer(std::ostream& out) : out_(out) {}

  // One named field: a trivially copyable value, a std::string, a std::vector of either, or a
  // Kokkos View of trivially copyable elements.
  template <class T>
  void operator()(const char* name, const T& value) {
    put_string(name);
    if constexpr (Kokkos::is_view<T>::value) {
      write_view(value);
    } else if constexpr (std::is_same_v<T, std::string>) {
      put_string(value);
    } else if constexpr (detail::is_vector<T>::value) {
      using E = typename T::value_type;
      put<std::uint64_t>(value.size());
      if constexpr (std::is_same_v<E, std::string>) {
        for (const auto& s : value)
          put_string(s);
      } else {
        static_assert(std::is_trivially_copyable_v<E>, "vector elements must be plain data");
        put<std::uint64_t>(sizeof(E));
        bytes(value.data(), value.size() * sizeof(E));
      }
    } else {
      static_assert(std::is_trivially_copyable_v<T>, "checkpoint fields must be plain data");
      put<std::uint64_t>(sizeof(T));
      bytes(&value, sizeof(T));
    }
    if (!out_)
      throw Error(std::string("checkpoint: error writing field \"") + name + "\"");
  }

  void bytes(const void* p, std::size_t n) {
    out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
  }
  template <class T>
  void put(const T& v) {
    bytes(&v, sizeof v);
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes(s.data(), s.size());
  }

private:
  template <class V>
  void write_view(const V& v) {
    static_assert(std::is_trivially_copyable_v<typename V::non_const_value_type>,
                  "View elements must be plain data");
    put<std::uint64_t>(sizeof(typename V::non_const_value_type));
    constexpr unsigned rank = V::rank;
    put<std::uint32_t>(rank);
    std::uint64_t e[8];
    for (unsigned r = 0; r < 8; ++r)
      e[r] = v.extent(r);
    for (unsigned r = 0; r < rank; ++r)
      put<std::uint64_t>(e[r]);
    if (v.size() == 0)
      return;
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    if constexpr (std::is_same_v<typename V::array_layout, Kokkos::LayoutRight>) {
      if (host.span_is_contiguous()) {
        bytes(host.data(), host.size() * sizeof(typename V::non_const_value_type));
        return;
      }
    }
    detail::HostRowMajor<V> rm(
        Kokkos::view_alloc(std::string("checkpoint"), Kokkos::WithoutInitializing),
        detail::layout_of<Kokkos::LayoutRight>(e));
    Kokkos::deep_copy(rm, host);
    bytes(rm.data(), rm.size() * sizeof(typename V::non_const_value_type));
  }

  std::ostream& out_;
};

class Reader {
public:
  // On a seekable stream (a file, a string) lengths are also checked against the bytes left in
  // it, so a corrupt length is an error at once, never an allocation of what is not there.
  explicit Reader(std::istream& in) : in_(in) {
    const auto here = in.tellg();
    if (here < 0)
      return;
    in.seekg(0, std::ios::end);
    const auto end = in.tellg();
    in.seekg(here);
    if (end >= here && in)
      left_ = static_cast<std::uint64_t>(end - here);
    else
      in.clear();
  }

  template <class T>
  void operator()(const char* name, T& value) {
    const std::string found = get_string();
    if (found != name)
      fail(name, "found field \"" + found + "\" instead (a checkpoint of another version?)");
    if constexpr (Kokkos::is_view<T>::value) {
      read_view(name, value);
    } else if constexpr (std::is_same_v<T, std::string>) {
      value = get_string();
    } else if constexpr (detail::is_vector<T>::value) {
      using E = typename T::value_type;
      const auto n = get<std::uint64_t>();
      if constexpr (std::is_same_v<E, std::string>) {
        check_size(name, n);
        check_size(name, n * sizeof(std::uint64_t)); // each string's length at least
        value.resize(n);
        for (auto& s : value)
          s = get_string();
      } else {
        expect_size(name, sizeof(E));
        check_size(name, n);
        check_size(name, n * sizeof(E));
        value.resize(n);
        bytes(value.data(), n * sizeof(E));
      }
    } else {
      expect_size(name, sizeof(T));
      bytes(&value, sizeof(T));
    }
    if (!in_)
      fail(name, "the file ends inside it (truncated?)");
  }

  void bytes(void* p, std::size_t n) {
    if (n > left_)
      throw Error("checkpoint: the file ends early (truncated?)");
    in_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (!in_ || static_cast<std::size_t>(in_.gcount()) != n)
      throw Error("checkpoint: the file ends early (truncated?)");
    left_ -= n;
  }
  template <class T>
  T get() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    check_size("string", n);
    std::string s(n, '\0');
    bytes(s.data(), n);
    return s;
  }

private:
  [[noreturn]] static void fail(const std::string& field, const std::string& why) {
    throw Error("checkpoint: field \"" + field + "\": " + why);
  }
  void expect_size(const char* name, std::uint64_t size) {
    const auto stored = get<std::uint64_t>();
    if (stored != size)
      fail(name,
           "element size " + std::to_string(stored) + " bytes, expected " + std::to_string(size));
  }
  // A corrupt length must not become a huge allocation: nothing stored exceeds 1 TiB, or the
  // bytes left in the stream (a count of strings: each takes at least its 8-byte length).
  void check_size(const char* name, std::uint64_t bytes) const {
    if (bytes > (std::uint64_t(1) << 40) || bytes > left_)
      fail(name, "implausible length (corrupt file?)");
  }

  template <class V>
  void read_view(const char* name, V& v) {
    using E = typename V::non_const_value_type;
    expect_size(name, sizeof(E));
    constexpr unsigned rank = V::rank, rank_dynamic = V::rank_dynamic;
    const auto stored_rank = get<std::uint32_t>();
    if (stored_rank != rank)
      fail(name, "rank " + std::to_string(stored_rank) + ", expected " + std::to_string(rank));
    std::uint64_t e[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    std::uint64_t count = 1;
    for (unsigned r = 0; r < rank; ++r) {
      e[r] = get<std::uint64_t>();
      if (r >= rank_dynamic && e[r] != V::static_extent(r))
        fail(name, "extent " + std::to_string(r) + " is " + std::to_string(e[r]) + ", expected " +
                       std::to_string(V::static_extent(r)));
      check_size(name, e[r]);
      if (e[r] != 0 && count > (std::uint64_t(1) << 40) / e[r])
        fail(name, "implausible extents (corrupt file?)");
      count *= e[r];
      check_size(name, count * sizeof(E));
    }
    const std::string label = v.label().empty() ? std::string(name) : v.label();
    V next(Kokkos::view_alloc(label, Kokkos::WithoutInitializing),
           detail::layout_of<typename V::array_layout>(e));
    if (count > 0) {
      detail::HostRowMajor<V> rm(
          Kokkos::view_alloc(std::string("checkpoint"), Kokkos::WithoutInitializing),
          detail::layout_of<Kokkos::LayoutRight>(e));
      bytes(rm.data(), count * sizeof(E));
      auto host = Kokkos::create_mirror_view(next);
      Kokkos::deep_copy(host, rm);
      Kokkos::deep_copy(next, host);
    }
    v = next;
  }

  std::istream& in_;
  std::uint64_t left_ = ~std::uint64_t(0); // bytes left in the stream, if known
};

} // namespace rolldem::checkpoint

// An in-process Kokkos Tools client for the benchmarks: while installed it counts kernel launches
// by name and deep copies (with bytes), and times profiling regions (pushRegion/popRegion), so a
// benchmark can show what a step launches and copies. It goes through the same callback
// interface external tools use (KOKKOS_PROFILE_LIBRARY), and forwards every event to a tool
// that was loaded before it, so both see the run.
#pragma once
#include <Kokkos_Core.hpp>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rolldem::bench {

struct KokkosCounts {
  std::map<std::string, long> kernels; // launches by kernel name (for, reduce, scan)
  long deep_copies = 0;
  std::uint64_t deep_copy_bytes = 0;
  std::map<std::string, double> region_seconds; // wall time inside each region (nested: inclusive)
  std::map<std::string, long> region_calls;
  long launches() const {
    long n = 0;
    for (const auto& [name, k] : kernels)
      n += k;
    return n;
  }
  // Adds another interval's launches and copies (summing the counts of many timed steps).
  void add_launches_and_copies(const KokkosCounts& o) {
    for (const auto& [name, k] : o.kernels)
      kernels[name] += k;
    deep_copies += o.deep_copies;
    deep_copy_bytes += o.deep_copy_bytes;
  }
};

class KokkosCounters {
public:
  using EventSet = Kokkos::Tools::Experimental::EventSet;
  KokkosCounters() {
    previous_ = Kokkos::Tools::Experimental::get_callbacks();
    EventSet mine = previous_;
    mine.begin_parallel_for = &begin_kernel<0>;
    mine.begin_parallel_reduce = &begin_kernel<1>;
    mine.begin_parallel_scan = &begin_kernel<2>;
    mine.push_region = &push_region;
    mine.pop_region = &pop_region;
    mine.begin_deep_copy = &begin_deep_copy;
    if (!mine.end_parallel_for)
      mine.end_parallel_for = &end_kernel;
    if (!mine.end_parallel_reduce)
      mine.end_parallel_reduce = &end_kernel;
    if (!mine.end_parallel_scan)
      mine.end_parallel_scan = &end_kernel;
    if (!mine.end_deep_copy)
      mine.end_deep_copy = &end_deep_copy;
    state() = State{};
    state().previous = previous_;
    Kokkos::Tools::Experimental::set_callbacks(mine);
  }
  ~KokkosCounters() { Kokkos::Tools::Experimental::set_callbacks(previous_); }
  KokkosCounters(const KokkosCounters&) = delete;
  KokkosCounters& operator=(const KokkosCounters&) = delete;

  // Counts since construction or the last reset.
  const KokkosCounts& counts() const { return state().counts; }
  void reset() { state().counts = KokkosCounts{}; }

private:
  struct State {
    KokkosCounts counts;
    std::vector<std::pair<std::string, std::chrono::steady_clock::time_point>> open; // region stack
    EventSet previous{};
  };
  static State& state() {
    static State s;
    return s;
  }
  template <int Kind>
  static void begin_kernel(const char* name, const uint32_t dev, uint64_t* id) {
    ++state().counts.kernels[name];
    const auto& p = state().previous;
    auto f = Kind == 0   ? p.begin_parallel_for
             : Kind == 1 ? p.begin_parallel_reduce
                         : p.begin_parallel_scan;
    if (f)
      f(name, dev, id);
  }
  static void end_kernel(uint64_t) {}
  static void push_region(const char* name) {
    state().open.emplace_back(name, std::chrono::steady_clock::now());
    if (state().previous.push_region)
      state().previous.push_region(name);
  }
  static void pop_region() {
    auto& s = state();
    if (!s.open.empty()) {
      s.counts.region_seconds[s.open.back().first] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - s.open.back().second)
              .count();
      ++s.counts.region_calls[s.open.back().first];
      s.open.pop_back();
    }
    if (s.previous.pop_region)
      s.previous.pop_region();
  }
  static void begin_deep_copy(Kokkos::Tools::SpaceHandle dst, const char* dst_name,
                              const void* dst_ptr, Kokkos::Tools::SpaceHandle src,
                              const char* src_name, const void* src_ptr, uint64_t bytes) {
    ++state().counts.deep_copies;
    state().counts.deep_copy_bytes += bytes;
    if (state().previous.begin_deep_copy)
      state().previous.begin_deep_copy(dst, dst_name, dst_ptr, src, src_name, src_ptr, bytes);
  }
  static void end_deep_copy() {}

  EventSet previous_{};
};

} // namespace rolldem::bench

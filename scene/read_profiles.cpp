//! The [profiles] table (read_profiles.hpp).
#include "scene/read_profiles.hpp"

namespace rolldem::scene {

using namespace reader;

namespace {
// More bins than any profile needs (each costs a pass over the particles and slots per row).
constexpr int kMaxBins = 100000;
} // namespace

void read_profiles(const Reporter& rep, const Fields& top, const Simulation& sim,
                   ProfilesSection& out) {
  const auto section = top.maybe("profiles");
  if (!section)
    return;
  const Fields f(rep, table_of(*section), "profiles",
                 {"axis", "bins", "lo", "hi", "cross_section"});
  out.enabled = true;
  const std::string axis = f.req("axis", Choice{{"x", "y", "z"}});
  out.axis = axis[0] - 'x';
  out.bins = f.req("bins", Integer{1, kMaxBins});
  const int a = out.axis;
  const bool box = sim.domain_min.has_value() && sim.domain_max.has_value();
  const auto lo = f.maybe("lo"), hi = f.maybe("hi");
  if (lo)
    out.lo = Number{}(*lo);
  if (hi)
    out.hi = Number{}(*hi);
  if (box) {
    const double b0 = (*sim.domain_min)[a], b1 = (*sim.domain_max)[a];
    if (sim.periodic[a]) { // the bins wrap with the box: they may not reach past it
      if (lo && *out.lo < b0)
        lo->fail("is below simulation.domain_min along the periodic axis " + axis + " (" + fmt(b0) +
                 " m): the bins lie within the box that wraps");
      if (hi && *out.hi > b1)
        hi->fail("is above simulation.domain_max along the periodic axis " + axis + " (" + fmt(b1) +
                 " m): the bins lie within the box that wraps");
    }
    if (!out.lo)
      out.lo = b0;
    if (!out.hi)
      out.hi = b1;
  }
  if (out.lo && out.hi && !(*out.hi > *out.lo)) {
    const Val& at = hi ? *hi : *lo;
    at.fail("profiles.hi (" + fmt(*out.hi) + " m) must be > profiles.lo (" + fmt(*out.lo) + " m)");
  }
  if (const auto c = f.maybe("cross_section")) {
    out.cross_section = Number{kPositive}(*c);
  } else if (box) {
    const int p = (a + 1) % 3, q = (a + 2) % 3;
    out.cross_section = ((*sim.domain_max)[p] - (*sim.domain_min)[p]) *
                        ((*sim.domain_max)[q] - (*sim.domain_min)[q]);
  } else {
    section->fail("the bins' volume needs the cross-section across the axis: set "
                  "simulation.domain_min and domain_max, or profiles.cross_section [m^2]");
  }
}

} // namespace rolldem::scene

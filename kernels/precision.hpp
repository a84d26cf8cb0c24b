//! The floating-point precision of a simulation, one enum for the whole code (scene files, the
//! run driver, the kernels), and the policy types the kernels are instantiated with. Depends on
//! nothing but the standard library, so the scene library includes it too.
//!
//! - double: everything in double (the default);
//! - mixed:  positions, velocities and the particle constants in double (the drift x += dt v
//!           needs its 16 digits: dt v is ~1e-8 of x); forces, torques, overlaps, the contact
//!           law's arithmetic and the contact histories in float;
//! - float:  everything in float.
//! What each costs in accuracy and buys in run time: `rolldem bench error-vs-time`.
#pragma once
#include <string>

namespace rolldem {

enum class Precision : int { Double = 0, Mixed = 1, Float = 2 };

inline const char* precision_name(Precision p) {
  return p == Precision::Float ? "float" : p == Precision::Mixed ? "mixed" : "double";
}

//! The precision of a name precision_name gives ("double" for anything else).
inline Precision precision_of(const char* name) {
  const auto is = [&](const char* w) {
    const char *a = name, *b = w;
    while (*a && *a == *b)
      ++a, ++b;
    return *a == *b;
  };
  return is("float") ? Precision::Float : is("mixed") ? Precision::Mixed : Precision::Double;
}
inline Precision precision_of(const std::string& name) { return precision_of(name.c_str()); }

//! A kernel instantiation's scalar types: `state` for positions, velocities and the particle
//! constants, `force` for forces, torques, the contact law and its histories.
template <class State, class Force, Precision Tag>
struct PrecisionPolicy {
  using state = State;
  using force = Force;
  static constexpr Precision tag = Tag;
};
using DoublePrecision = PrecisionPolicy<double, double, Precision::Double>;
using MixedPrecision = PrecisionPolicy<double, float, Precision::Mixed>;
using FloatPrecision = PrecisionPolicy<float, float, Precision::Float>;

//! Whether this build instantiated the precision (CMake's ROLLDEM_PRECISIONS; double always).
constexpr bool precision_built(Precision p) {
#if !defined(ROLLDEM_WITH_MIXED)
  if (p == Precision::Mixed)
    return false;
#endif
#if !defined(ROLLDEM_WITH_FLOAT)
  if (p == Precision::Float)
    return false;
#endif
  return p == Precision::Double || p == Precision::Mixed || p == Precision::Float;
}

//! fn(Policy{}) for the run-time choice: the one place a precision becomes a type. Precisions
//! this build left out are not instantiated (the caller checks precision_built first).
template <class Fn>
decltype(auto) with_precision(Precision p, Fn&& fn) {
#if defined(ROLLDEM_WITH_MIXED)
  if (p == Precision::Mixed)
    return fn(MixedPrecision{});
#endif
#if defined(ROLLDEM_WITH_FLOAT)
  if (p == Precision::Float)
    return fn(FloatPrecision{});
#endif
  (void)p;
  return fn(DoublePrecision{});
}

} // namespace rolldem

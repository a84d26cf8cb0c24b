//! The normal/tangential contact law a scene uses (`[simulation] contact_law`), one enum for the
//! whole code (scene files, the pair table, the kernel choice). Depends on nothing, so the scene
//! library includes it too.
#pragma once

namespace rolldem {

//! Hertz: Hertz-Mindlin with restitution-calibrated damping (the default). Hooke: the linear
//! spring-dashpot with history of LAMMPS `gran/hooke/history` (docs/design.md, "Contact law").
// One byte: SceneFeatures (bools and this) is checkpointed as its bytes, so it must have no
// padding (an int here left three uninitialised bytes: the ranks' checkpoints differed).
enum class ContactLawKind : unsigned char { Hertz = 0, Hooke = 1 };

inline const char* contact_law_name(ContactLawKind law) {
  return law == ContactLawKind::Hooke ? "hooke" : "hertz";
}

} // namespace rolldem

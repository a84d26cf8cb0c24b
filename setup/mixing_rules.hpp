//! The pair-parameter table of a scene's materials (host only).
#pragma once
#include "kernels/contact_table.hpp"
#include "scene/scene.hpp"

namespace rolldem {

//! Mixing rules (docs/scene-file.md): E*, G* from both materials' elastic constants
//! (Hertz-Mindlin); restitution, tan(phi), tan(psi), eta_r are the arithmetic means of the two
//! materials' values; the rolling model must agree unless one side has psi = 0;
//! [[interactions]] override any of them. Throws scene::SceneError for conflicting models.
ContactTable build_contact_table(const scene::Scene& scene);

} // namespace rolldem

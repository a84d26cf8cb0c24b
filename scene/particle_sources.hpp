//! The steps after the section readers (read_sections.hpp) that need every particle: the cloud
//! of [generate] and the particles of the [pack] file are appended to the scene, then the checks
//! that look at all particles run. Messages point at the nodes recorded in SourceLocations and
//! are worded as if the parser had found them ("<source>:<line>:<col>: <key path>: <why>").
#pragma once
#include "scene/scene.hpp"
#include "scene/source_locations.hpp"

namespace rolldem::scene {

//! Appends [generate]'s cloud (if scene.generate.enabled), then the pack file's particles (if
//! scene.pack_file is set: materials must be the scene's, values finite, names unique), to
//! scene.particles; then requires a particle, checks that they fit in memory and resolves the
//! probes' particle names left for after the pack (where.probe_particles). Records the pack
//! particles' rows in where.pack_rows, for the messages of check_geometry.
void add_particle_sources(Scene& scene, SourceLocations& where);

//! "scene has no particles" unless scene.particles holds one.
void require_particles(const Scene& scene, const SourceLocations& where);

//! The geometry checks of validate_geometry.hpp on the complete scene: every centre inside the
//! watchdog domain (when set), no particle in a wall, no overlapping pair. Particles are named
//! by where they came from: [[particles]], [generate] or [pack] (with the pack file's line and
//! column).
void check_geometry(const Scene& scene, const SourceLocations& where);

} // namespace rolldem::scene

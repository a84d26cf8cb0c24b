//! The [parallel] table's reader (docs/scene-file.md, docs/mpi.md), kept apart from
//! read_sections.cpp, which calls it.
#pragma once
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

namespace rolldem::scene {

//! Reads [parallel] from the top-level table into `out` (absent: defaults). ranks_grid is three
//! integers >= 1; whether they fit the rank count and the box is the decomposition's check at
//! run time (parallel/decomposition.hpp), which names the key by out.ranks_grid_where.
void read_parallel(const reader::Reporter& rep, const std::string& source,
                   const reader::Fields& top, ParallelSection& out);

} // namespace rolldem::scene

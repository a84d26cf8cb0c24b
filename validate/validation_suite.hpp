// `rolldem validate`: every exact-answer case (validate/cases.hpp) at the scene defaults, as
// records against their references with the tolerances stated in docs/validation.md.
#pragma once
#include "numerics.hpp"
#include "validation_record.hpp"

#include <cstdio>
#include <vector>

namespace rolldem::validation {

struct ValidationOptions {
  Numerics numerics;             //!< the defaults unless a caller studies them
  std::FILE* progress = nullptr; //!< one line per case group, or nothing
};

//! Runs every case on Space (explicitly instantiated for the enabled host backends).
template <class Space>
std::vector<Record> run_validation(const ValidationOptions& options = {});

} // namespace rolldem::validation

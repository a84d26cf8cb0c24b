// `rolldem validate [--out DIR] [--backend B] [--threads N]`: runs the exact-answer cases
// (validate/validation_suite.hpp), prints their table and writes DIR/validate.json.
#pragma once
#include <string>

namespace rolldem {

struct ValidateCommand {
  std::string out = "out/validate";
  std::string backend = "serial";
  int threads = 1;
  double dt_fraction = 0; //!< 0: the scene default; else a step to study (same tolerances)
};

//! Exit status: 0 every record passed, 1 one failed (or the run could not be done).
int run_validate_command(const ValidateCommand& command);

} // namespace rolldem

#include "wait_policy.hpp"

#include <cstdlib>
#include <unistd.h>

namespace rolldem {

void default_to_passive_waits(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr)
    return;
  if (setenv("OMP_WAIT_POLICY", "passive", 0) != 0)
    return;
  execv("/proc/self/exe", argv); // returns only on failure: carry on with spinning waits
}

} // namespace rolldem

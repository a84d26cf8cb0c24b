// The line `rolldem run` prints about the accuracy preset: the settings it chose and the errors
// they showed in `rolldem bench error-vs-time` (scene/accuracy_presets.hpp), or which of the
// file's own keys override it (then those errors do not apply).
#pragma once
#include "scene/scene.hpp"

#include <string>

namespace rolldem {

std::string accuracy_line(const scene::Simulation& simulation);
void print_accuracy(const scene::Simulation& simulation); // to stderr, as the run's other lines

} // namespace rolldem

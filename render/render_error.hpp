// The one exception type of the renderer: a context that cannot be created, a bad setting,
// a shader that does not compile, a PNG that cannot be written or read.
#pragma once
#include <stdexcept>

namespace rolldem::render {

class RenderError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace rolldem::render

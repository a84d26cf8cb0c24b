// `rolldem render PACK ...`: one PNG of a saved state, without running anything.
#pragma once
#include <optional>
#include <string>

namespace rolldem {

struct RenderCommand {
  std::string pack;      // state to draw
  std::string scene;     // optional: its [render] settings, walls and material names
  std::string reference; // optional: pack whose positions are the displacement reference
  std::string field, colormap, out;
  int width = 0, height = -1;
};

// Returns the process exit status (0, or 2 for bad input).
int run_render_command(const RenderCommand& cmd);

} // namespace rolldem

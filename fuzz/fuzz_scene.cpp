// libFuzzer target for the scene parser: any bytes either parse into a Scene or are refused with
// a SceneError. Anything else (another exception, a crash, a sanitizer report, a hang) is a bug.
// Each input is parsed as given and with the [quick] overlay. Relative [pack] files resolve in
// tests/scenes/bad, so the corpus's ../packs/*.csv references reach real (good and broken) packs.
#include "scene/scene.hpp"
#include "scene/toml_characters.hpp"

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace {

// [generate] clouds above this many particles are skipped: generating them is correct but slow,
// and would spend the fuzzing time in the generator instead of the parser.
constexpr std::int64_t kMaxGenerated = 20000;

bool too_big(const std::string& text) {
  try {
    // toml++ 3.3 must not see what check_toml_characters refuses (see scene/toml_characters.hpp).
    rolldem::scene::check_toml_characters(text, "fuzz");
    const toml::table root = toml::parse(text);
    for (const toml::table* t : {&root, root["quick"].as_table()}) {
      if (!t)
        continue;
      if (const auto count = (*t)["generate"]["count"].value<std::int64_t>();
          count && *count > kMaxGenerated)
        return true;
    }
  } catch (const toml::parse_error&) {
  } catch (const rolldem::scene::SceneError&) {
  }
  return false;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (too_big(text))
    return 0;
  for (bool quick : {false, true}) {
    try {
      const rolldem::scene::Scene s =
          rolldem::scene::parse_scene_string(text, ROLLDEM_FUZZ_SCENE_DIR "/fuzz.toml", quick);
      // A parsed scene has what every later stage relies on.
      if (s.particles.empty() || s.materials.empty())
        __builtin_trap();
    } catch (const rolldem::scene::SceneError&) {
    }
  }
  return 0;
}

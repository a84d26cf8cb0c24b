// Character check run on a scene file's bytes before toml++ sees them.
//
// Why: Debian 12's toml++ 3.3.0 classifies a non-ASCII code point as whitespace with a lookup
// that reaches TOML_UNREACHABLE (undefined behaviour, a crash or a wrong parse in a release
// build) for most code points of U+00A0-U+0499, U+1462-U+185B, U+1C96-U+208F, U+2C8E-U+3087 and
// U+FC26-U+FEFE (marzer/tomlplusplus issues #190 and #295, fixed upstream after 3.3.0). It asks
// that question only where TOML allows nothing but ASCII anyway (between keys and values) and
// after a line-ending backslash in a multi-line basic string. So this check refuses exactly
// those positions, plus malformed UTF-8, with the file, line and column; non-ASCII text inside
// strings and comments (e.g. "30°" in a comment) stays legal.
#pragma once

#include <string>
#include <string_view>

namespace rolldem::scene {

// Throws SceneError("<source>:<line>:<column>: ...") at the first offending character.
void check_toml_characters(std::string_view text, const std::string& source_name);

} // namespace rolldem::scene

// Force-included into every translation unit of the fuzz target (before toml++): toml++'s
// internal assertions stay on, so the fuzzer sees them, except one known upstream bug:
// parse_table_header() calls parse_key() on a non-key character ("[(", "[[[1]]]";
// marzer/tomlplusplus PR #301, after Debian 12's 3.3.0). Past that precondition parse_key()
// reports the proper syntax error, as the release library also does
// (tests/scenes/bad/syntax_table_header_*.toml pin that).
#pragma once
#include <cstdio>
#include <cstdlib>
#include <cstring>

// A second one: parse_value() assumes (TOML_ASSERT_ASSUME) that it never starts at a value
// terminator, which parse_array() breaks for "[}" (tests/scenes/bad/syntax_array_close_brace.toml).
// Debian's library is built with GCC, where TOML_ASSUME is a no-op, and the parse goes on to
// "could not determine value type" at the right line and column; that file pins it.
inline void rolldem_toml_assert(bool ok, const char* expr, const char* file, int line) {
  if (ok || std::strcmp(expr, "is_bare_key_character(*cp) || is_string_delimiter(*cp)") == 0 ||
      std::strcmp(expr, "!is_value_terminator(*cp)") == 0)
    return;
  std::fprintf(stderr, "toml++ assertion failed: %s (%s:%d)\n", expr, file, line);
  std::abort();
}
#define TOML_ASSERT(expr) rolldem_toml_assert(static_cast<bool>(expr), #expr, __FILE__, __LINE__)

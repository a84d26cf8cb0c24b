// Whole-file writes that never leave a half-written file: write a temporary, then rename.
#pragma once
#include <string>

namespace rolldem {

void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace rolldem

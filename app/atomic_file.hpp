// Whole-file writes that never leave a half-written file: write a temporary next to the file,
// flush it to disk, then rename it over the file (rename is atomic on POSIX file systems, so a
// reader, or a run killed at any moment, sees either the old or the new contents).
#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace rolldem {

void write_file_atomic(const std::string& path, const std::string& contents);
// Streams the contents (e.g. a checkpoint) straight into the temporary file. `before_rename`, if
// given, runs once the temporary file is complete and on disk, just before the rename (checkpoints
// keep the previous file there; tests kill the process there).
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write,
                       const std::function<void()>& before_rename = {});

} // namespace rolldem

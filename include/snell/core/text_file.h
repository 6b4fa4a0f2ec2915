#pragma once
// Whole text files: read one, or replace one atomically (a temporary beside it, then a
// rename, so a reader sees the old file or the new one, never half of it).
#include <string>

namespace snell {

// UserError naming `path` when it cannot be read.
std::string readTextFile(const std::string& path);
// UserError naming `path` when it cannot be written; no temporary is left behind.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace snell

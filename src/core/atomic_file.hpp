// Files replaced whole: written to a temporary file beside them, then renamed
// over them, so that a reader never sees half a file.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace rt {

// Closes `f` (written as `tmp`) and renames it to `path` when `ok` (every
// write succeeded); else, or when closing or renaming fails, removes `tmp`,
// sets `error` and returns false.
inline bool finish_atomic_write(std::FILE* f, bool ok, const std::string& tmp, const std::string& path, std::string& error) {
  ok = (std::fclose(f) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = path + ": " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace rt

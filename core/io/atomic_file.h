#pragma once
// Replacing a file all at once, so that a failed or interrupted write never leaves a half-written
// output behind.

#include <functional>
#include <string>

namespace pips {

/// Calls write(temp_path) for a fresh, empty temporary file "<path>.tmp.<pid>.<counter>" in the
/// directory of path, then flushes it to disk and renames it over path. If write throws, the
/// temporary file is removed and the exception propagates unchanged; path is then untouched. Fails
/// with pips::Error("cannot write 'PATH': <strerror>") when the temporary file cannot be created
/// (e.g. the directory does not exist) or the rename fails. rename(2) replaces path itself, so a
/// symbolic link at path is replaced by a regular file.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& temp_path)>& write);

} // namespace pips

#pragma once

#include <string>

namespace dtmpc {

/// Writes `content` to `path` atomically: into a new temporary file in the
/// same directory, fsync, rename over `path`, fsync the directory. Readers
/// see the old file or the complete new one, never a partial file; on any
/// failure the temporary file is removed and std::system_error (a
/// std::runtime_error) names the path and the reason.
void write_file_atomically(const std::string& path, const std::string& content);

/// Like write_file_atomically(), but never replaces an existing file: the
/// complete temporary file is hard-linked to `path`, which fails atomically
/// when `path` exists (also when another writer created it a moment ago).
/// Returns false, writing nothing, if `path` exists; throws like
/// write_file_atomically() on any other failure.
bool write_new_file_atomically(const std::string& path, const std::string& content);

}  // namespace dtmpc

// Atomic file output: the destination holds either its old content or the
// complete new content, never a half-written file, even if the process is
// killed mid-write. Data go to a temporary file in the same folder
// ("<name>.tmp-<host>-<pid>"), are flushed to disk, and then renamed over the target.
#pragma once

#include <functional>
#include <string>

namespace beeview {

// Writes `content` to `path` atomically. Throws std::runtime_error with the
// path and the system error on failure (and removes the temporary file).
void write_file_atomic(const std::string& path, const std::string& content);

// For writers that need a file name (image libraries): calls
// write(temporary_path), then renames it to `path`. If `write` throws, the
// temporary file is removed and the exception propagates.
void write_via_temporary(const std::string& path,
                         const std::function<void(const std::string& tmp_path)>& write);

// The temporary name used for `path` by this process.
std::string temporary_path_for(const std::string& path);
// This host's name as used in temporary names (no '-' or '/').
std::string temporary_host_tag();

}  // namespace beeview

// Atomic file output: the destination holds either its old content or the
// complete new content, never a half-written file, even if the process is
// killed mid-write. Data go to a temporary file in the same folder
// ("<name>.tmp-<host>-<pid>", <host> = host name and PID namespace), are flushed to disk, and then renamed over the target.
// A process killed while writing (SIGKILL, power loss) leaves its temporary
// behind; the first atomic write of a later process into the same folder
// removes such leftovers (remove_stale_temporaries), so a killed command
// followed by a rerun leaves the new file and no temporary.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace beeview {

// Writes `content` to `path` atomically. Throws std::runtime_error with the
// path and the system error on failure (and removes the temporary file).
void write_file_atomic(const std::string& path, const std::string& content);

// For writers that need a file name (image libraries): calls
// write(temporary_path), then renames it to `path`. If `write` throws, the
// temporary file is removed and the exception propagates.
void write_via_temporary(const std::string& path,
                         const std::function<void(const std::string& tmp_path)>& write);

// A set of outputs that appear together: write_files_atomic writes every
// temporary first (content, or a copy of `source` if that is not empty) and
// renames them into place only when all are written; if any write fails, the
// temporaries are removed and nothing is replaced. (The renames themselves
// are separate system calls: a crash between two of them can leave the set
// half-updated, never a half-written file.) Throws std::runtime_error /
// std::filesystem::filesystem_error naming the path.
struct OutputFile {
  std::string path;
  std::string content;
  std::string source;  // an existing file to copy instead of content
};
void write_files_atomic(const std::vector<OutputFile>& files);

// Removes the temporaries ("<name>.tmp-<host>-<pid>.<n>", files or folders) in
// folder `dir` that processes of this host and PID namespace left behind:
// those whose process no longer runs. Other hosts' and containers'
// temporaries are left alone (they may be writing them over a shared file
// system). Returns how many were removed;
// never throws (a folder that cannot be read is skipped).
std::size_t remove_stale_temporaries(const std::string& dir);

// A new temporary name for `path`: "<path>.tmp-<host>-<pid>.<n>", n counting
// up per process (so threads never share one).
std::string temporary_path_for(const std::string& path);
// This host's name and PID namespace as used in temporary names (no '-' or
// '/'), e.g. "node1_ns4026531836".
std::string temporary_host_tag();

}  // namespace beeview

#include "beeview/core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <atomic>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>

namespace beeview {

std::string temporary_host_tag() {
  char host[256] = {};
  std::string tag = ::gethostname(host, sizeof host - 1) == 0 && host[0] ? std::string(host) : std::string("host");
  for (char& c : tag)
    if (c == '-' || c == '/' || c == '.') c = '_';
  // The PID namespace too: containers sharing a host name (docker --network
  // host) number their processes apart, so a pid is only "dead" within its
  // own namespace, and another namespace's temporaries are never touched.
  struct stat ns {};
  if (::stat("/proc/self/ns/pid", &ns) == 0) tag += "_ns" + std::to_string(static_cast<unsigned long long>(ns.st_ino));
  return tag;
}

std::string temporary_path_for(const std::string& path) {
  static const std::string tag = temporary_host_tag();
  // A per-process sequence number keeps the threads of one process (e.g.
  // Python threads writing the same file) from sharing a temporary.
  static std::atomic<unsigned long> sequence{0};
  return path + ".tmp-" + tag + "-" + std::to_string(static_cast<long>(::getpid())) + "." +
         std::to_string(sequence.fetch_add(1));
}

std::size_t remove_stale_temporaries(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string mine = ".tmp-" + temporary_host_tag() + "-";
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(mine);
    if (at == std::string::npos) continue;
    const char* digits = name.c_str() + at + mine.size();
    char* stop = nullptr;
    const long pid = std::strtol(digits, &stop, 10);
    // "<pid>.<sequence>" (or a bare "<pid>" from older versions).
    if (stop != digits && *stop == '.') {
      const char* seq = stop + 1;
      char* seq_end = nullptr;
      std::strtoul(seq, &seq_end, 10);
      if (seq_end == seq || *seq_end != '\0' || *seq == '-' || *seq == '+') continue;
      stop = seq_end;
    }
    if (stop == digits || *stop != '\0' || pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to probe)
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

namespace {
// Each folder is swept once per process, before the first write into it.
void sweep_folder_once(const std::string& path) {
  static std::mutex m;
  static std::set<std::string> swept;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  {
    std::lock_guard<std::mutex> lock(m);
    if (!swept.insert(dir).second) return;
  }
  remove_stale_temporaries(dir);
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}
}  // namespace

void write_file_atomic(const std::string& path, const std::string& content) {
  write_via_temporary(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail("cannot create file", tmp, errno);
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        fail("write failed", tmp, err);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
      const int err = errno;
      ::close(fd);
      fail("fsync failed", tmp, err);
    }
    if (::close(fd) != 0) fail("close failed", tmp, errno);
  });
}

void write_via_temporary(const std::string& path,
                         const std::function<void(const std::string& tmp_path)>& write) {
  sweep_folder_once(path);
  const std::string tmp = temporary_path_for(path);
  try {
    write(tmp);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    fail("cannot rename temporary file into place", path, err);
  }
}

void write_files_atomic(const std::vector<OutputFile>& files) {
  namespace fs = std::filesystem;
  std::vector<std::string> temps;
  for (const OutputFile& f : files) sweep_folder_once(f.path);
  try {
    for (const OutputFile& f : files) {
      temps.push_back(temporary_path_for(f.path));
      if (f.source.empty()) {
        write_file_atomic(temps.back(), f.content);  // complete and flushed; renamed below with the others
      } else {
        fs::copy_file(f.source, temps.back(), fs::copy_options::overwrite_existing);
      }
    }
    for (std::size_t i = 0; i < files.size(); ++i) fs::rename(temps[i], files[i].path);
  } catch (...) {
    std::error_code ec;
    for (const auto& t : temps) fs::remove(t, ec);
    throw;
  }
}

}  // namespace beeview

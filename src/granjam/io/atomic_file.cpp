#include "granjam/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <streambuf>

#include <fmt/format.h>

namespace granjam::io {
namespace {

std::string error_text(int err) { return std::strerror(err); }

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw std::runtime_error(fmt::format("cannot write '{}': {}: {}", path, what, error_text(err)));
}

/// Output buffer over a POSIX file descriptor. A failed write(2) is remembered (errno) and makes
/// every later output fail, so the stream goes bad and stays bad.
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  FdStreamBuf(const FdStreamBuf&) = delete;
  FdStreamBuf& operator=(const FdStreamBuf&) = delete;

  /// errno of the first failed write, 0 if none.
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    if (error_ != 0) return false;
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      if (n == 0) {  // no progress on a regular file: treat as an I/O error rather than spin
        error_ = EIO;
        return false;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return true;
  }

  int fd_;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

/// Owns the temporary file until it has been renamed: closes and unlinks it otherwise.
class TemporaryFile {
 public:
  TemporaryFile(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  TemporaryFile(TemporaryFile&& o) noexcept : fd_(o.fd_), name_(std::move(o.name_)), committed_(o.committed_) {
    o.fd_ = -1;
    o.committed_ = true;  // the moved-from object owns nothing
  }
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(name_.c_str());
  }

  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  /// Closes the descriptor; returns errno of a failed close, 0 on success.
  int close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0 ? 0 : errno;
  }
  void commit() { committed_ = true; }
  /// Takes over another descriptor of the same file (after close()).
  void adopt(int fd) { fd_ = fd; }

 private:
  int fd_;
  std::string name_;
  bool committed_ = false;
};

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

/// fsync of the directory that holds the new name. Best effort: some file systems refuse to
/// fsync a directory (EINVAL), and the file content itself is already on disk.
void sync_directory(const std::string& path) {
  const int dfd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  (void)::fsync(dfd);
  ::close(dfd);
}

std::atomic<unsigned long long> temp_counter{0};

}  // namespace

namespace {

/// The temporary file of `path`, created exclusively (a name taken by a stale temporary is skipped).
TemporaryFile create_temporary(const std::string& path) {
  if (path.empty()) throw std::runtime_error("cannot write '': empty file name");
  if (path.back() == '/') fail(path, "not a file name", EISDIR);
  int fd = -1;
  std::string temp;
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp = fmt::format("{}.tmp.{}.{}", path, static_cast<long>(::getpid()), temp_counter.fetch_add(1));
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) break;
  }
  if (fd < 0) fail(path, fmt::format("cannot create temporary file '{}'", temp), errno);
  return TemporaryFile(fd, temp);
}

/// Removes "<path>.tmp.<pid>.<counter>" files left by killed writers of the same path: those whose
/// process no longer runs on this machine and that have not changed for kStaleTemporarySeconds
/// (a writer on another host of a shared file system, whose pid means nothing here, keeps its
/// file changing while it writes). Best effort: an entry that cannot be examined is left alone.
void remove_stale_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target(path);
  const std::string prefix = target.filename().string() + ".tmp.";
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // "<pid>.<counter>"
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size() ||
        rest.find_first_not_of("0123456789.") != std::string::npos || rest.find('.', dot + 1) != std::string::npos)
      continue;
    const long pid = std::strtol(rest.substr(0, dot).c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code tec;
    const auto changed = fs::last_write_time(it->path(), tec);
    if (tec || now - changed < std::chrono::seconds(kStaleTemporarySeconds)) continue;
    fs::remove(it->path(), tec);
  }
}

/// fsync, close, rename onto `path`, then make the rename durable.
void commit_temporary(TemporaryFile& file, const std::string& path) {
  while (::fsync(file.fd()) != 0) {
    if (errno != EINTR) fail(path, fmt::format("fsync of '{}'", file.name()), errno);
  }
  if (const int err = file.close(); err != 0) fail(path, fmt::format("closing '{}'", file.name()), err);
  if (std::rename(file.name().c_str(), path.c_str()) != 0)
    fail(path, fmt::format("renaming '{}' onto it", file.name()), errno);
  file.commit();
  sync_directory(path);
  remove_stale_temporaries(path);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  TemporaryFile file = create_temporary(path);
  {
    FdStreamBuf buffer(file.fd());
    std::ostream out(&buffer);
    writer(out);  // an exception leaves through here; ~TemporaryFile removes the file
    out.flush();
    if (buffer.error() != 0) fail(path, fmt::format("writing '{}'", file.name()), buffer.error());
    if (!out) fail(path, fmt::format("writing '{}'", file.name()), EIO);
  }
  commit_temporary(file, path);
}

void write_named_file_atomically(const std::string& path, const std::function<void(const std::string&)>& create) {
  TemporaryFile file = create_temporary(path);
  create(file.name());  // the library opens the (empty) temporary by name and fills it
  // Reopen for the fsync: the library wrote through its own descriptor.
  const int fd = ::open(file.name().c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, fmt::format("reopening '{}'", file.name()), errno);
  if (const int err = file.close(); err != 0) {
    ::close(fd);
    fail(path, fmt::format("closing '{}'", file.name()), err);
  }
  file.adopt(fd);
  commit_temporary(file, path);
}

}  // namespace granjam::io

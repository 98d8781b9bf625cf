#include "aerobif/rundir/output_stream.hpp"

#include <cerrno>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <fcntl.h>
#include <unistd.h>

namespace aerobif {
namespace fs = std::filesystem;

namespace {
using FdBuf = __gnu_cxx::stdio_filebuf<char>;
constexpr std::size_t kBufferBytes = 1 << 16;

std::string reason_of(int err) { return err ? std::strerror(err) : "the write failed"; }

/// Writes all of `text` to `fd`, retrying short writes and interrupted calls; 0 or the errno.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t k = ::write(fd, text.data() + done, text.size() - done);
    if (k < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (k == 0) return ENOSPC;
    done += static_cast<std::size_t>(k);
  }
  return 0;
}
}  // namespace

int create_exclusively(const fs::path& path) {
  // unlink() removes a link itself, never its target; O_EXCL | O_NOFOLLOW then refuses anything
  // planted between the two calls instead of writing through it.
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    throw OutputError(path, std::string("cannot replace the old file: ") + std::strerror(errno));
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path, std::strerror(errno));
  return fd;
}

OutputFile::OutputFile(fs::path path) : path_(std::move(path)) {
  fd_ = create_exclusively(path_);
  buf_ = std::make_unique<FdBuf>(fd_, std::ios::out, kBufferBytes);
  os_ = std::make_unique<std::ostream>(buf_.get());
}

OutputFile::~OutputFile() {
  if (fd_ < 0) return;
  // A destructor cannot report: close() is where failures are seen; this only lets go.
  os_->flush();
  buf_.reset();  // the stdio_filebuf closes the descriptor
  fd_ = -1;
}

OutputFile::OutputFile(OutputFile&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), buf_(std::move(o.buf_)), os_(std::move(o.os_)) {
  o.fd_ = -1;
}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
  if (this != &o) {
    this->~OutputFile();
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    buf_ = std::move(o.buf_);
    os_ = std::move(o.os_);
    o.fd_ = -1;
  }
  return *this;
}

void OutputFile::fail(int err) {
  const int e = err ? err : ENOSPC;
  os_->setstate(std::ios::badbit);
  throw OutputError(path_, reason_of(e));
}

void OutputFile::flush() {
  if (fd_ < 0) return;
  errno = 0;
  os_->flush();
  if (!os_->good()) fail(errno);
}

void OutputFile::close() {
  if (fd_ < 0) return;
  flush();
  auto* fb = static_cast<FdBuf*>(buf_.get());
  errno = 0;
  const bool closed = fb->close() != nullptr;
  const int err = errno;
  fd_ = -1;
  os_.reset();
  buf_.reset();
  if (!closed) throw OutputError(path_, reason_of(err));
}

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = create_exclusively(tmp);
  int err = write_all(fd, text);
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw OutputError(path, reason_of(err));
  }
}

}  // namespace aerobif

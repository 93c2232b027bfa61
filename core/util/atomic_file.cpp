#include "core/util/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rotorlab {

namespace {
constexpr size_t kBufferBytes = 1 << 16;
constexpr size_t kMaxNameBytes = 255;  // NAME_MAX of Linux's file systems

// The temporary beside the target: NAME.tmp.PID, with NAME cut short where the whole would
// pass the file system's name limit (a legal 250-byte name has no room for the suffix).
std::string temporary_for(const std::string& path) {
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  const size_t slash = path.find_last_of('/');
  const size_t name = slash == std::string::npos ? 0 : slash + 1;
  const size_t room = kMaxNameBytes - suffix.size();
  return path.size() - name <= room ? path + suffix : path.substr(0, name + room) + suffix;
}
}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::string& path)
    : path_(path), tmp_(temporary_for(path)), buffer_(kBufferBytes) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + tmp_ + ": " + std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::fail(const std::string& what) {
  const std::string why = std::strerror(errno);
  ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw std::runtime_error(what + ": " + why);
}

void AtomicFileWriter::flush() {
  size_t written = 0;
  while (written < buffered_) {
    const ssize_t n = ::write(fd_, buffer_.data() + written, buffered_ - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write " + tmp_);
    }
    written += static_cast<size_t>(n);
  }
  buffered_ = 0;
}

void AtomicFileWriter::write(const void* data, size_t bytes) {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter: write after commit or failure");
  const char* p = static_cast<const char*>(data);
  if (buffered_ + bytes <= buffer_.size()) {
    std::memcpy(buffer_.data() + buffered_, p, bytes);
    buffered_ += bytes;
    return;
  }
  flush();
  if (bytes <= buffer_.size()) {
    std::memcpy(buffer_.data(), p, bytes);
    buffered_ = bytes;
    return;
  }
  while (bytes > 0) {
    const ssize_t n = ::write(fd_, p, bytes);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write " + tmp_);
    }
    p += n;
    bytes -= static_cast<size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter: commit after commit or failure");
  flush();
  if (::fsync(fd_) != 0) fail("cannot replace " + path_);
  ::close(fd_);
  fd_ = -1;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw std::runtime_error("cannot replace " + path_ + ": " + why);
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFileWriter file(path);
  file.write(contents.data(), contents.size());
  file.commit();
}

}  // namespace rotorlab

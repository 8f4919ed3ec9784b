#pragma once
// Private to the capture library: the recording's file writer and the FNV-1a hash of recordings
// and scenes (recording.cpp).

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"

namespace sensei::app::capture {

// The process writing the recording `file` (holding its write lock), or 0 when none does (or
// the file cannot be opened).
inline pid_t recording_writer(const std::string& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return 0;
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  const bool asked = ::fcntl(fd, F_GETLK, &lock) == 0;
  ::close(fd);
  return asked && lock.l_type != F_UNLCK ? lock.l_pid : 0;
}

// The recording's file: records are buffered and written by flush(), every write checked. When a
// write fails (a full disk), the file is cut back to its last complete record, so that it holds
// an exact prefix of the recording, and the error says how many records it keeps.
//
// While it is written, the file holds a POSIX write lock (fcntl F_SETLK over the whole file):
// recording_writer() finds the process holding it, so that neither a second recorder (with
// --force) nor `demos repair` touches a recording still being made.
class RecordFile {
 public:
  RecordFile(const std::string& file, bool force) : file_(file) {
    engine::check_output_path(file);  // a link or a device is never written through
    if (force) {
      if (const pid_t pid = recording_writer(file); pid > 0) {
        throw engine::InputError(
            file, "", "is being recorded by process " + std::to_string(pid) + "; not replaced");
      }
      ::unlink(file.c_str());
    }
    fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error(file + ": cannot open for writing: " + std::strerror(errno));
    }
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;  // l_start 0, l_len 0: the whole file, however long it grows
    if (::fcntl(fd_, F_SETLK, &lock) != 0) {
      const int error = errno;
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error(file + ": cannot lock for writing: " + std::strerror(error));
    }
  }
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;
  ~RecordFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  void add(const std::string& line) {
    pending_ += line;
    ++pending_records_;
  }
  void flush() {
    for (std::size_t done = 0; done < pending_.size();) {
      const ssize_t n = ::write(fd_, pending_.data() + done, pending_.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail(n == 0 ? EIO : errno);
      done += static_cast<std::size_t>(n);
    }
    committed_ += static_cast<off_t>(pending_.size());
    records_ += pending_records_;
    pending_.clear();
    pending_records_ = 0;
  }
  // flush(), then the file and its folder to disk, and close.
  void finish() {
    flush();
    if (::fsync(fd_) != 0) fail(errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
      throw std::runtime_error(file_ + ": write failed: " + std::strerror(errno));
    }
    engine::sync_folder_of(file_);
  }

 private:
  [[noreturn]] void fail(int error) {
    if (::ftruncate(fd_, committed_) == 0) ::fsync(fd_);
    throw std::runtime_error(file_ + ": write failed (" + std::strerror(error) + ") after " +
                             std::to_string(records_) + " complete records (the header and " +
                             std::to_string(records_ > 0 ? records_ - 1 : 0) +
                             " steps); the file keeps them, and `sensei demos repair` ends it");
  }
  std::string file_;
  int fd_ = -1;
  std::string pending_;
  int pending_records_ = 0;
  off_t committed_ = 0;
  int records_ = 0;
};

// FNV-1a (64 bit) over bytes fed in pieces; hex() gives its 16 hex digits.
class Fnv1a {
 public:
  void add(const std::string& bytes) {
    for (unsigned char c : bytes) {
      hash_ ^= c;
      hash_ *= 1099511628211ull;
    }
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace sensei::app::capture

// SPDX-License-Identifier: MIT
#include "formats/file_io/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

namespace sketchmo::file_io {
namespace {

std::string Errno(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

// What a non-regular file is, in words.
const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISREG(mode)) return "a regular file";
  return "an unknown kind of file";
}

Status CheckMode(const std::string& path, mode_t mode) {
  if (S_ISREG(mode)) return Status::Ok();
  return Status::Fail(path + ": is " + KindOf(mode) + ", not a regular file");
}

// Closes a descriptor on every path out of a function.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

bool WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

Status CheckRegularFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Status::Fail(Errno(path, "cannot open"));
  return CheckMode(path, st.st_mode);
}

Result<std::string> ReadRegularFile(const std::string& path, std::uint64_t max_bytes) {
  using R = Result<std::string>;
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) return R::Fail(Errno(path, "cannot open"));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return R::Fail(Errno(path, "cannot stat"));
  if (Status s = CheckMode(path, st.st_mode); !s.ok()) return R::Fail(s.error);
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    return R::Fail(path + ": " + std::to_string(st.st_size) + " bytes, over the limit of " +
                   std::to_string(max_bytes));
  }
  std::string out;
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::read(f.fd, out.data() + got, out.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      return R::Fail(Errno(path, "cannot read"));
    }
    if (n == 0) break;  // shrank while reading: keep what is there
    got += static_cast<std::size_t>(n);
  }
  out.resize(got);
  return R::Ok(std::move(out));
}

Status WriteFileAtomically(const std::string& path, std::string_view bytes, unsigned mode) {
  if (path.empty()) return Status::Fail("output path is empty");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    // Renaming over a symlink would replace the link, not write through it; over a directory
    // or a device it is surely a mistake. Refuse all of them and leave them alone.
    return Status::Fail(path + ": is " + KindOf(st.st_mode) + ", not a regular file");
  }
  // mkstemp opens with O_CREAT | O_EXCL, so nothing planted at the temporary name, symlink or
  // not, is ever followed or reused; the mode is set exactly right after.
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> tmp(pattern.begin(), pattern.end());
  tmp.push_back('\0');
  Fd f{::mkostemp(tmp.data(), O_CLOEXEC)};
  if (f.fd < 0) return Status::Fail(Errno(path, "cannot create a temporary file"));
  const std::string tmp_path(tmp.data());
  auto fail = [&](const char* what) {
    const std::string message = Errno(path, what);
    ::unlink(tmp_path.c_str());
    return Status::Fail(message);
  };
  // mkstemp gave 0600; the umask does not apply to fchmod.
  if (::fchmod(f.fd, static_cast<mode_t>(mode)) != 0) return fail("cannot set the mode");
  if (!WriteAll(f.fd, bytes)) return fail("cannot write");
  if (::fsync(f.fd) != 0) return fail("cannot flush");
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) return fail("cannot close");
  if (::rename(tmp_path.c_str(), path.c_str()) != 0) return fail("cannot rename into place");
  return Status::Ok();
}

Status EnsureDirectory(const std::string& path) {
  if (path.empty()) return Status::Fail("folder path is empty");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return Status::Ok();
    return Status::Fail(path + ": is " + KindOf(st.st_mode) + ", not a folder");
  }
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) return Status::Fail(path + ": cannot create the folder: " + ec.message());
  std::filesystem::permissions(path, std::filesystem::perms(0750), ec);
  return Status::Ok();
}

}  // namespace sketchmo::file_io

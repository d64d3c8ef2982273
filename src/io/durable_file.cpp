#include "io/durable_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "io/safe_output.hpp"

namespace stinr {

namespace {
constexpr const char* kPart = ".part-";  // PATH.part-PID: write_file_durably's temporary
}  // namespace

uint32_t crc32_of(const void* data, size_t n, uint32_t prev) {
  uLong c = prev;  // crc32(0L, Z_NULL, 0) is 0: the CRC of no bytes
  const auto* p = static_cast<const Bytef*>(data);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt k = uInt(std::min<size_t>(n, size_t(1) << 30));
    c = crc32(c, p, k);
    p += k, n -= k;
  }
  return uint32_t(c);
}

std::string crc32_hex(uint32_t crc) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", unsigned(crc));
  return b;
}

std::string temporary_name(const std::string& path) { return path + kPart + std::to_string(getpid()); }

void check_temporary_free(const std::string& path, const std::string& what) {
  const std::string tmp = temporary_name(path);
  struct stat st {};
  if (::lstat(tmp.c_str(), &st) == 0)
    bad_input(what + ": " + tmp + ", the name of its temporary, is already there (a file or a link stinr did not make; it "
              "is left as it is: move it away and run again)");
}

int create_temporary(const std::string& path, std::string& tmp) {
  tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd >= 0) return fd;
  const int err = errno;
  if (err == EEXIST)
    write_failed(path + ": cannot write it: " + tmp + ", the name of its temporary, is already there (a file or a link " +
                 "stinr did not make; it is left as it is: move it away and run again)");
  write_failed(path + ": cannot create it (" + std::string(std::strerror(err)) + ")");
}

FILE* open_temporary(const std::string& path, std::string& tmp) {
  const int fd = create_temporary(path, tmp);
  FILE* f = ::fdopen(fd, "wb");
  if (f) return f;
  const int err = errno;
  ::close(fd);
  ::unlink(tmp.c_str());
  write_failed(path + ": cannot create it (" + std::string(std::strerror(err)) + ")");
}

void write_file_durably(const std::string& path, const std::string& bytes) {
  check_replaceable_file(path);
  std::string tmp;
  const int fd = create_temporary(path, tmp);
  size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      err = w < 0 ? errno : ENOSPC;
      break;
    }
    done += size_t(w);
  }
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    write_failed(path + ": writing failed (" + std::string(std::strerror(err)) + ")");
  }
  const std::string dir = std::filesystem::absolute(path).parent_path().string();
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);  // the rename itself on the disk
    ::close(dfd);
  }
}

bool process_alive(long pid) { return pid > 0 && (::kill(pid_t(pid), 0) == 0 || errno == EPERM); }

bool dead_temporary(const std::string& name, const std::string& stem) {
  const size_t at = stem.empty() ? name.rfind(kPart) : stem.size();
  return at != std::string::npos && left_by_dead_process(name, (stem.empty() ? name.substr(0, at) : stem) + kPart);
}

bool left_by_dead_process(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string pid = name.substr(prefix.size());
  return pid.size() <= 18 && pid.find_first_not_of("0123456789") == std::string::npos && !process_alive(std::stol(pid));
}

}  // namespace stinr

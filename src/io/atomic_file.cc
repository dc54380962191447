#include "io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace jcsweep::io {
namespace {

std::string SystemReason() { return std::strerror(errno); }

void WriteBytes(const std::filesystem::path& path, const char* data, std::size_t size) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temp = path;
  temp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);

  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw OutputError("cannot write " + path.string() + ": " + SystemReason());
  }
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = SystemReason();
      ::close(fd);
      ::unlink(temp.c_str());
      throw OutputError("cannot write " + path.string() + ": " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = SystemReason();
    ::unlink(temp.c_str());
    throw OutputError("cannot write " + path.string() + ": " + reason);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = SystemReason();
    ::unlink(temp.c_str());
    throw OutputError("cannot move " + temp.string() + " to " + path.string() + ": " + reason);
  }
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  WriteBytes(path, content.data(), content.size());
}

void WriteFileAtomically(const std::filesystem::path& path,
                         std::span<const unsigned char> content) {
  WriteBytes(path, reinterpret_cast<const char*>(content.data()), content.size());
}

void EnsureDirectory(const std::filesystem::path& dir) {
  std::error_code error;
  if (std::filesystem::exists(dir, error)) {
    if (!std::filesystem::is_directory(dir, error)) {
      throw OutputError("output path " + dir.string() + " exists and is not a directory");
    }
    return;
  }
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw OutputError("cannot create directory " + dir.string() + ": " + error.message());
  }
}

}  // namespace jcsweep::io

#pragma once
// A CSV (or any text) written to stdout or atomically to a file: the rule every `--out FILE`
// of ridelab follows (road iso8608, response).
#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/report/output_folder.hpp"

namespace ridelab::cli {

// Where the rows go: stdout, or a temporary file beside `path` renamed into place by commit()
// and removed when the object dies uncommitted (error, Ctrl-C). An existing `path` is the
// user's: refused unless `force`, and even then only a regular file is replaced, never one of
// the command's `inputs` (the scenario and every file it reads).
class RowSink {
 public:
  RowSink(const std::string& path, bool force, const std::vector<std::string>& inputs = {})
      : path_(path), force_(force) {
    if (path.empty()) {
      file_ = stdout;
      return;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    for (const auto& in : inputs)
      if (fs::equivalent(in, path, ec) || fs::weakly_canonical(fs::absolute(in), ec) ==
                                              fs::weakly_canonical(fs::absolute(path), ec))
        throw std::runtime_error(path + ": is the input " + in +
                                 "; ridelab never replaces an input, with --force or not");
    if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory");
    const auto st = fs::symlink_status(path, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
      throw std::runtime_error(path +
                               ": exists and is not a regular file; ridelab does not "
                               "replace it");
    if (fs::exists(st) && !force)
      throw std::runtime_error(path +
                               ": exists; ridelab does not replace a file it may not "
                               "have written (pass --force to replace it)");
    // a new file (O_EXCL): one of that name that is already there (a killed run's, or the
    // user's) is not written into; the next name is tried instead
    const std::string stem =
        (fs::path(path).parent_path() / ("." + fs::path(path).filename().string().substr(0, 200) +
                                         ".part-" + std::to_string(::getpid())))
            .string();
    int fd = -1;
    for (int n = 0; fd < 0 && n < 100; ++n) {
      tmp_ = stem + (n ? "-" + std::to_string(n) : std::string());
      fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      if (fd < 0 && errno != EEXIST) break;
    }
    if (fd >= 0) file_ = ::fdopen(fd, "wb");
    if (!file_) {
      const std::string why = std::strerror(errno);
      if (fd >= 0) {
        ::close(fd);
        std::remove(tmp_.c_str());
      }
      tmp_.clear();
      throw std::runtime_error(path + ": cannot write: " + why);
    }
  }
  RowSink(const RowSink&) = delete;
  RowSink& operator=(const RowSink&) = delete;
  ~RowSink() {
    if (!tmp_.empty() && file_) {
      std::fclose(file_);
      std::remove(tmp_.c_str());
    }
  }
  // A write that fails (a full disk, >/dev/full) is the output's error (exit 2), not ridelab's.
  void write(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) failed(errno);
  }
  void commit() {
    if (std::fflush(file_) != 0) failed(errno);
    if (tmp_.empty()) return;
    const int closed = std::fclose(file_);
    file_ = nullptr;
    // without --force, a file that appeared meanwhile is not replaced either
    const unsigned flags = force_ ? 0 : RENAME_NOREPLACE;
    if (closed != 0 || renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, path_.c_str(), flags) != 0) {
      const std::string why = std::strerror(errno);
      std::remove(tmp_.c_str());
      throw report::OutputError(path_ + ": cannot write: " + why);
    }
  }

 private:
  [[noreturn]] void failed(int error) const {
    const std::string why = std::strerror(error);
    if (path_.empty()) throw report::OutputError("cannot write the output to stdout (" + why + ")");
    throw report::OutputError(path_ + ": cannot write: " + why);
  }
  std::string path_, tmp_;
  bool force_ = false;
  std::FILE* file_ = nullptr;
};

}  // namespace ridelab::cli

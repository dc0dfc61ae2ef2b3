#include "ridelab/report/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "ridelab/interrupt.hpp"
#include "ridelab/version.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;
namespace {

// The file in a temporary folder that names the process building it, so that a later run can
// remove what a killed one left behind.
constexpr const char* kOwnerFile = ".ridelab-building";

// DIR as the file system resolves it: absolute, every component but the last resolved through
// symbolic links (so that "link/../x" means what the kernel makes of it), the last kept as
// named (so that a symbolic link there is seen as one), no trailing separator.
fs::path resolved(const std::string& dir) {
  fs::path a = fs::absolute(dir);
  while (!a.has_filename() && a.has_parent_path() && a != a.root_path())
    a = a.parent_path();
  const std::string last = a.filename().string();
  if (last == "." || last == ".." || a == a.root_path()) {
    // "new/." of a folder not made yet is "new/" to weakly_canonical: the folder is "new"
    fs::path r = fs::weakly_canonical(a);
    while (!r.has_filename() && r.has_parent_path() && r != r.root_path())
      r = r.parent_path();
    return r;
  }
  return fs::weakly_canonical(a.parent_path()) / a.filename();
}

// The command the marker of `dir` names (`ridelab COMMAND`), or "" when it names none.
std::string marker_command(const fs::path& dir) {
  std::ifstream in(dir / kOutputMarker);
  std::string line;
  if (!std::getline(in, line)) return "";
  const std::string open = "written by `ridelab ";
  const auto a = line.find(open);
  if (a == std::string::npos) return "";
  const auto b = line.find('`', a + open.size());
  return b == std::string::npos ? "" : line.substr(a + open.size(), b - a - open.size());
}

// Whether a folder `written` by one command may be replaced by a run of `command`: by the same
// command, and simulate and reproduce by each other (both write a study of a scenario).
bool same_kind(const std::string& written, const std::string& command) {
  const auto study = [](const std::string& c) { return c == "simulate" || c == "reproduce"; };
  return written == command || (study(written) && study(command));
}

// True when `inner` is `outer` or lies inside it.
bool inside(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

std::string in_quotes(const fs::path& p) {
  return "'" + p.string() + "'";
}

bool is_link(const fs::path& p) {
  std::error_code ec;
  return fs::is_symlink(fs::symlink_status(p, ec));
}

// The files listed in DIR's marker; false when there is no genuine marker (a regular file,
// not a link, starting with ridelab's header).
bool read_manifest(const fs::path& dir, std::set<std::string>& files) {
  const fs::path m = dir / kOutputMarker;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(m, ec))) return false;
  std::ifstream in(m);
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line) || line.rfind("# ridelab output folder", 0) != 0) return false;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') files.insert(line);
  return true;
}

// Every entry under `dir`, relative, in a stable order; symbolic links are not followed.
std::vector<fs::path> entries(const fs::path& dir) {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it)
    out.push_back(it->path().lexically_relative(dir));
  std::sort(out.begin(), out.end());
  return out;
}

// The first entry of a ridelab folder that ridelab did not put there: anything but the marker,
// the listed regular files and the folders that hold them. nullptr when there is none.
const fs::path* foreign_entry(const fs::path& dir, const std::vector<fs::path>& all,
                              const std::set<std::string>& manifest) {
  std::set<std::string> folders;
  for (const auto& f : manifest)
    for (fs::path p = fs::path(f).parent_path(); !p.empty(); p = p.parent_path())
      folders.insert(p.generic_string());
  for (const auto& e : all) {
    const std::string name = e.generic_string();
    std::error_code ec;
    const auto st = fs::symlink_status(dir / e, ec);
    if (name == kOutputMarker && fs::is_regular_file(st)) continue;
    if (fs::is_regular_file(st) && manifest.count(name)) continue;
    if (fs::is_directory(st) && folders.count(name)) continue;
    return &e;
  }
  return nullptr;
}

bool alive(pid_t pid) {
  return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM);
}

// Temporary folders (".NAME.tmp-N") beside `target` that a killed run left behind: removed
// when the process that built them is gone.
void remove_stale_siblings(const fs::path& target) {
  const std::string prefix = "." + target.filename().string().substr(0, 200) + ".tmp-";
  std::error_code ec;
  for (auto it = fs::directory_iterator(target.parent_path(), ec);
       !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0 || is_link(it->path())) continue;
    std::ifstream owner(it->path() / kOwnerFile);
    long pid = 0;
    if (!(owner >> pid) || alive(static_cast<pid_t>(pid))) continue;
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

// The marker's text: its header, then one file a line.
std::string marker_text(const std::string& command, const std::vector<std::string>& files) {
  std::ostringstream m;
  m << "# ridelab output folder, written by `ridelab " << command << "` (ridelab " << kVersion
    << ").\n# ridelab replaces this folder only while it holds nothing but the files listed "
       "below.\n";
  for (const auto& f : files)
    m << f << "\n";
  return m.str();
}

// Writes `text` to `path` through a temporary file of a name no other file has (created with
// O_EXCL), renamed over `path`: an existing file is never written into, only replaced whole.
void replace_file(const fs::path& path, const std::string& text) {
  std::string tmpl =
      (path.parent_path() / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw OutputError("cannot write " + path.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const bool ok = done == text.size() && ::close(fd) == 0;
  if (!ok || ::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmpl.c_str());
    throw OutputError("cannot write " + path.string() + ": " + why);
  }
}

}  // namespace

void add_to_output(const std::string& dir, const std::vector<std::string>& paths) {
  const fs::path d = resolved(dir);
  std::set<std::string> listed;
  if (!read_manifest(d, listed))
    throw OutputError("cannot list the files written into '" + dir + "': it has no " +
                      kOutputMarker + " of ridelab's");
  std::ifstream in(d / kOutputMarker);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  const auto add = [&](const fs::path& rel) {
    const std::string name = rel.generic_string();
    if (name.find_first_of("\n\r") != std::string::npos)
      throw OutputError("cannot list '" + name + "' in " + dir + ": its name holds a line break");
    if (listed.insert(name).second) lines.push_back(name);
  };
  for (const auto& p : paths) {
    std::error_code ec;
    const fs::path rel = fs::path(p).lexically_normal();
    const auto st = fs::symlink_status(d / rel, ec);
    if (fs::is_regular_file(st)) {
      add(rel);
    } else if (fs::is_directory(st)) {
      for (const auto& e : entries(d / rel))
        if (fs::is_regular_file(fs::symlink_status(d / rel / e, ec))) add(rel / e);
    }
  }
  std::string text;
  for (const auto& l : lines)
    text += l + "\n";
  replace_file(d / kOutputMarker, text);
}

std::string output_refusal(const std::string& dir, const std::vector<std::string>& inputs,
                           bool force, const std::string& command, const Spelling& spelling) {
  const std::string out = spell(spelling, "out", "output folder");
  const std::string pass_force = spell(spelling, "force", "force");
  if (dir.empty()) return "the output path is empty";
  std::error_code ec;
  const fs::path p = resolved(dir);
  if (p == p.root_path()) return "it is the root of the file system";
  struct stat st;
  if (lstat(p.c_str(), &st) != 0) return "";  // nothing there yet (writability: see below)
  if (S_ISLNK(st.st_mode))
    return "it is a symbolic link; ridelab writes results only into a folder it made itself "
           "(choose another " +
           out + ")";
  if (!S_ISDIR(st.st_mode))
    return "it exists and is not a folder; ridelab never replaces a file (choose another " + out +
           ")";
  const fs::path real = fs::canonical(p, ec);
  if (ec) return ec.message();
  const fs::path cwd = fs::canonical(fs::current_path(ec), ec);
  if (!ec && inside(cwd, real))
    return std::string("it is the current folder") + (cwd == real ? "" : " or holds it") +
           "; ridelab will not replace it (choose another " + out + ")";
  for (const auto& in : inputs) {
    if (in.empty()) continue;
    // the input as named (a link in the folder is the user's too) and as resolved
    const fs::path named = resolved(in);
    const fs::path target = fs::weakly_canonical(fs::absolute(in), ec);
    for (const fs::path& f : {named, target})
      if (inside(f, real) || inside(f, p))
        return "it holds the input " + in_quotes(in) +
               "; ridelab never replaces a folder that holds its inputs (choose another " + out +
               ")";
  }
  std::vector<fs::path> all;
  try {
    all = entries(real);
  } catch (const fs::filesystem_error& e) {
    return "it cannot be read (" + e.path1().string() + ": " + e.code().message() + ")";
  }
  if (all.empty()) return "";
  std::set<std::string> manifest;
  if (read_manifest(real, manifest)) {
    const fs::path* foreign = foreign_entry(real, all, manifest);
    if (force) return "";
    if (const std::string written = marker_command(real);
        !command.empty() && !written.empty() && !same_kind(written, command))
      return "it holds the results of `ridelab " + written + "`, and a run of `ridelab " + command +
             "` replaces only its own; choose another " + out + ", or pass " + pass_force +
             " to replace them";
    if (!foreign) return "";
    return "it was written by ridelab but now also holds " + in_quotes(*foreign) +
           ", which ridelab did not write; move it away, or pass " + pass_force +
           " to replace the folder with everything in it";
  }
  if (force) return "";
  return std::string("it is a folder that ridelab did not write (it has no ") + kOutputMarker +
         " marker and holds " + std::to_string(all.size()) + " entr" +
         (all.size() == 1 ? "y" : "ies") + ", e.g. " + in_quotes(all.front()) +
         "); choose a new folder, or pass " + pass_force + " to replace it";
}

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> inputs, bool force,
                           std::string command, Spelling spelling)
    : dir_(std::move(dir)),
      command_(std::move(command)),
      spelling_(std::move(spelling)),
      inputs_(std::move(inputs)),
      force_(force) {
  if (const std::string why = output_refusal(dir_, inputs_, force_, command_, spelling_);
      !why.empty())
    throw OutputError("cannot write the results to '" + dir_ + "': " + why);
  const fs::path target = resolved(dir_);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec)
    throw OutputError("cannot write the results to '" + dir_ + "': cannot create " +
                      in_quotes(target.parent_path()) + ": " + ec.message());
  remove_stale_siblings(target);
  std::mt19937_64 rng(
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) ^
      (static_cast<std::uint64_t>(getpid()) << 32));
  // short enough for any file system's 255-byte names, whatever the length of DIR's name
  const std::string stem = "." + target.filename().string().substr(0, 200) + ".tmp-";
  for (int attempt = 0;; ++attempt) {
    const fs::path tmp = target.parent_path() / (stem + std::to_string(rng() % 1000000007));
    if (fs::create_directory(tmp, ec)) {
      tmp_ = tmp.string();
      break;
    }
    if (ec || attempt > 100)
      throw OutputError("cannot write the results to '" + dir_ + "': cannot create a folder in " +
                        in_quotes(target.parent_path()) + ": " +
                        (ec ? ec.message() : std::string("name clash")));
  }
  std::ofstream owner(fs::path(tmp_) / kOwnerFile);
  owner << getpid() << "\n";
  if (!owner.flush())
    throw OutputError("cannot write the results to '" + dir_ + "': cannot write in " +
                      in_quotes(tmp_));
}

std::string OutputFolder::staged(const std::string& file) const {
  if (file.empty() || tmp_.empty()) return "";
  const fs::path target = resolved(dir_), f = resolved(file);
  if (f == target || !inside(f, target)) return "";
  return (fs::path(tmp_) / f.lexically_relative(target)).string();
}

OutputFolder::~OutputFolder() {
  if (committed_ || tmp_.empty()) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

std::string OutputFolder::commit() {
  const fs::path tmp(tmp_);
  std::error_code ec;
  fs::remove(tmp / kOwnerFile, ec);
  {
    std::vector<std::string> files;
    for (const auto& e : entries(tmp)) {
      const std::string name = e.generic_string();
      if (name.find_first_of("\n\r") != std::string::npos)
        throw OutputError("cannot write the results to '" + dir_ +
                          "': a file name holds a line "
                          "break: " +
                          in_quotes(e));
      if (fs::is_regular_file(fs::symlink_status(tmp / e)) && e != kOutputMarker)
        files.push_back(name);
    }
    std::ofstream f(tmp / kOutputMarker, std::ios::binary);
    f << marker_text(command_, files);
    if (!f.flush()) throw OutputError("cannot write " + (tmp / kOutputMarker).string());
  }
  const auto keep = [&](const std::string& why) {
    committed_ = true;  // keep the finished result where it is
    throw OutputError("cannot write the results to '" + dir_ + "': " + why +
                      "; the finished result is in '" + tmp_ + "'");
  };
  const fs::path target = resolved(dir_);
  for (int attempt = 0; attempt < 20; ++attempt) {
    if (const std::string why = output_refusal(dir_, inputs_, force_, command_, spelling_);
        !why.empty())
      keep(why);
    struct stat st;
    if (lstat(target.c_str(), &st) != 0) {
      // nothing there: a plain rename, which fails if another run got there first
      if (::rename(tmp.c_str(), target.c_str()) == 0) {
        committed_ = true;
        return "";
      }
    } else if (renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
      // swapped in one step: DIR is never missing, and the earlier result is now at tmp
      committed_ = true;
      fs::remove_all(tmp, ec);
      if (ec)
        return "the earlier result could not be removed completely from '" + tmp_ +
               "': " + ec.message();
      return "";
    } else if (errno == EINVAL || errno == ENOSYS) {
      // a file system without RENAME_EXCHANGE: move the old one aside, then the new one in
      const fs::path old = tmp.string() + ".old";
      if (::rename(target.c_str(), old.c_str()) == 0) {
        if (::rename(tmp.c_str(), target.c_str()) == 0) {
          committed_ = true;
          fs::remove_all(old, ec);
          return ec ? "the earlier result could not be removed completely from '" + old.string() +
                          "': " + ec.message()
                    : "";
        }
        ::rename(old.c_str(), target.c_str());  // put it back
      }
    }
    if (errno != ENOTEMPTY && errno != EEXIST && errno != ENOENT && errno != EINVAL &&
        errno != ENOSYS)
      keep(std::string("cannot move it into place: ") + std::strerror(errno));
    // another run of ridelab is writing the same folder: try again
  }
  keep("another process kept changing it");
  return "";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace ridelab::report

#include "ridelab/report/output_folder.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "ridelab/version.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;
namespace {

// DIR as an absolute, normalised path without a trailing separator.
fs::path normalised(const std::string& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  while (!p.has_filename() && p.has_parent_path() && p != p.root_path())
    p = p.parent_path();
  return p;
}

// True when `inner` is `outer` or lies inside it (both canonical).
bool inside(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

std::string in_quotes(const fs::path& p) {
  return "'" + p.string() + "'";
}

// The files listed in DIR's marker, or nothing when there is no readable marker.
bool read_manifest(const fs::path& dir, std::set<std::string>& files) {
  std::ifstream in(dir / kOutputMarker);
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

}  // namespace

std::string output_refusal(const std::string& dir, const std::vector<std::string>& inputs,
                           bool force) {
  if (dir.empty()) return "the output path is empty";
  const fs::path p = normalised(dir);
  if (p == p.root_path()) return "it is the root of the file system";
  struct stat st;
  if (lstat(p.c_str(), &st) != 0) return "";  // nothing there yet (writability: see below)
  if (S_ISLNK(st.st_mode))
    return "it is a symbolic link; ridelab writes results only into a folder it made itself "
           "(choose another --out)";
  if (!S_ISDIR(st.st_mode))
    return "it exists and is not a folder; ridelab never replaces a file (choose another "
           "--out)";
  std::error_code ec;
  const fs::path real = fs::canonical(p, ec);
  if (ec) return ec.message();
  const fs::path cwd = fs::canonical(fs::current_path(ec), ec);
  if (!ec && inside(cwd, real))
    return std::string("it is the current folder") + (cwd == real ? "" : " or holds it") +
           "; ridelab will not replace it (choose a new folder for --out)";
  for (const auto& in : inputs) {
    if (in.empty()) continue;
    const fs::path f = fs::weakly_canonical(fs::absolute(in), ec);
    if (!ec && inside(f, real))
      return "it holds the input " + in_quotes(in) +
             "; ridelab never replaces a folder that holds its inputs (choose another --out)";
  }
  std::vector<fs::path> all;
  try {
    all = entries(real);
  } catch (const fs::filesystem_error& e) {
    return "it cannot be read: " + e.code().message();
  }
  if (all.empty()) return "";
  std::set<std::string> manifest;
  const bool ours = read_manifest(real, manifest);
  if (ours) {
    const fs::path* foreign = nullptr;
    for (const auto& e : all) {
      const fs::path full = real / e;
      const auto status = fs::symlink_status(full, ec);
      if (e == kOutputMarker || (fs::is_directory(status) && !fs::is_symlink(status))) continue;
      if (!manifest.count(e.generic_string())) {
        foreign = &e;
        break;
      }
    }
    if (!foreign) return "";
    if (force) return "";
    return "it was written by ridelab but now also holds " + in_quotes(*foreign) +
           ", which ridelab did not write; move it away, or pass --force " +
           "to replace the folder with everything in it";
  }
  if (force) return "";
  return std::string("it is a folder that ridelab did not write (it has no ") + kOutputMarker +
         " marker and holds " + std::to_string(all.size()) + " entr" +
         (all.size() == 1 ? "y" : "ies") + ", e.g. " + in_quotes(all.front()) +
         "); choose a new folder, or pass --force to replace it";
}

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> inputs, bool force,
                           std::string command)
    : dir_(std::move(dir)),
      command_(std::move(command)),
      inputs_(std::move(inputs)),
      force_(force) {
  if (const std::string why = output_refusal(dir_, inputs_, force_); !why.empty())
    throw OutputError("cannot write the results to '" + dir_ + "': " + why);
  const fs::path target = normalised(dir_);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec)
    throw OutputError("cannot write the results to '" + dir_ + "': cannot create " +
                      in_quotes(target.parent_path()) + ": " + ec.message());
  std::mt19937_64 rng(
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count() ^
                                 (std::uint64_t(getpid()) << 32)));
  for (int attempt = 0;; ++attempt) {
    const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp-" +
                                                 std::to_string(rng() % 1000000007));
    if (fs::create_directory(tmp, ec)) {
      tmp_ = tmp.string();
      break;
    }
    if (ec || attempt > 100)
      throw OutputError("cannot write the results to '" + dir_ + "': cannot create a folder in " +
                        in_quotes(target.parent_path()) + ": " +
                        (ec ? ec.message() : std::string("name clash")));
  }
}

OutputFolder::~OutputFolder() {
  if (committed_ || tmp_.empty()) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void OutputFolder::commit() {
  const fs::path tmp(tmp_);
  {
    std::ostringstream m;
    m << "# ridelab output folder, written by `ridelab " << command_ << "` (ridelab " << kVersion
      << ").\n# ridelab replaces this folder only while it holds nothing but the files listed "
         "below.\n";
    for (const auto& e : entries(tmp))
      if (fs::is_regular_file(tmp / e) && e != kOutputMarker) m << e.generic_string() << "\n";
    std::ofstream f(tmp / kOutputMarker, std::ios::binary);
    f << m.str();
    if (!f.flush()) throw OutputError("cannot write " + (tmp / kOutputMarker).string());
  }
  if (const std::string why = output_refusal(dir_, inputs_, force_); !why.empty()) {
    committed_ = true;  // keep the finished result where it is
    throw OutputError("cannot write the results to '" + dir_ + "': " + why +
                      "; the finished result is in '" + tmp_ + "'");
  }
  const fs::path target = normalised(dir_);
  std::string suffix = tmp.filename().string();
  suffix = suffix.substr(suffix.rfind('-') + 1);
  const fs::path old = target.parent_path() / ("." + target.filename().string() + ".old-" + suffix);
  std::error_code ec;
  const bool had = fs::exists(fs::symlink_status(target, ec));
  if (had) fs::rename(target, old);
  fs::rename(tmp, target);
  committed_ = true;
  if (had) fs::remove_all(old, ec);
}

}  // namespace ridelab::report

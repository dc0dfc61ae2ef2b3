#pragma once
// The folders ridelab writes its results into, and the rule that keeps it from destroying a
// user's files: a result is built in a temporary folder beside DIR and renamed into place at
// the end, and an existing DIR is replaced only when ridelab itself wrote it.
//
// Every result folder carries a marker file, `.ridelab-output`, that lists the files ridelab
// wrote there. An existing DIR may be replaced when it
//   - is an empty folder, or
//   - carries the marker, holds nothing but the files it lists, and was written by the same
//     command (simulate and reproduce count as one).
// It is refused (OutputError, before any work) when it
//   - is a regular file, a symbolic link or anything else that is not a folder,
//   - is the current folder, a parent of it, or the root of a file system,
//   - holds one of the command's inputs (scenario, .fis, road profile), directly or deeper,
//   - is any other folder (one that ridelab did not write, or that holds other files too):
//     `--force` (force = true) allows replacing such a folder, and only such a folder.
// DIR is taken as the file system resolves it ("link/../x" is where the link leads, then x).
// The temporary folder is created at once, so a path that cannot be written is refused before
// the work starts too; temporary folders that a killed run left beside DIR are removed then.
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/spelling.hpp"

namespace ridelab::report {

/// An output path that must not be written, with the path and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The marker file in every folder ridelab writes.
inline constexpr const char* kOutputMarker = ".ridelab-output";

/// Writes `text` to the file `path` (one inside an OutputFolder's path(): the folder as a whole
/// is what is renamed into place); std::runtime_error "cannot write PATH" when it cannot.
void write_file(const std::string& path, const std::string& text);

/// Lists in the marker of `dir`, a folder ridelab committed, the files a command wrote into it
/// after commit() (sweep's summary.csv and figures/: the table is kept first, so that an
/// interrupt while summarising loses nothing): each of `paths`, relative to `dir`, a file or a
/// folder whose files are all listed. Without this the next run into `dir` would refuse it as a
/// folder that holds files ridelab did not write. OutputError when `dir` has no genuine marker.
void add_to_output(const std::string& dir, const std::vector<std::string>& paths);

/// Why `dir` must not be replaced ("it is ...", "it holds ..."), or "" when it may (see the
/// rules above). Given the `command` that would write it, a folder whose marker names another
/// command (but simulate and reproduce, which write the same kind of study) is refused too
/// without `force`: `fis plot data/paper.fis` never replaces `reproduce`'s out/paper.
/// The advice names the settings "out" and "force" as `spelling` spells them (the command line:
/// --out, --force; by default "another output folder", "force").
std::string output_refusal(const std::string& dir, const std::vector<std::string>& inputs,
                           bool force, const std::string& command = "",
                           const Spelling& spelling = {});

class OutputFolder {
 public:
  /// Checks `dir` against the rules (OutputError naming it and why) and creates the temporary
  /// folder beside it. `command` names the writer in the marker ("simulate", "sweep", ...).
  OutputFolder(std::string dir, std::vector<std::string> inputs, bool force, std::string command,
               Spelling spelling = {});
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  /// Removes the temporary folder unless the result was committed.
  ~OutputFolder();

  /// The temporary folder to write the result into.
  const std::string& path() const noexcept { return tmp_; }
  /// DIR as given.
  const std::string& target() const noexcept { return dir_; }
  /// Where `file` is to be written inside the temporary folder when it names a path inside DIR
  /// (`fit --out fo --write-best fo/best.toml`: written before the marker lists the folder, and
  /// moved into place with it), else "".
  std::string staged(const std::string& file) const;

  /// Writes the marker (every file under path()), checks DIR again, and swaps the result into
  /// place in one step (renameat2 RENAME_EXCHANGE; DIR is never missing, and of two runs on
  /// one DIR the last wins); an earlier result there is replaced only now. (It commits even
  /// after an interrupt, so that sweep and tune can keep what they finished: a command whose
  /// result is all or nothing calls throw_if_interrupted() first.) When DIR was changed meanwhile
  /// into something that may not be replaced, throws OutputError and keeps the finished result in
  /// the temporary folder, whose path the message gives. Returns a warning for the user (the
  /// earlier result could not be removed completely), or "".
  std::string commit();

 private:
  std::string dir_, tmp_, command_;
  Spelling spelling_;
  std::vector<std::string> inputs_;
  bool force_ = false, committed_ = false;
};

}  // namespace ridelab::report

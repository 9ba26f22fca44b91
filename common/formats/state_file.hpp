#pragma once
/// @file
/// A service's state file (θ̂ of the θ-learner, the planner's last plan): read once at start,
/// written atomically after every change. A file that cannot be used never stops the service:
/// it is moved aside for inspection and the service starts without it; a write that fails
/// (full disk, read-only directory) is reported and leaves the previous file as it was.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace phri {

class StateFile {
 public:
  /// `path` empty: no state file (load finds nothing, save does nothing).
  explicit StateFile(std::string path);

  const std::string& path() const { return path_; }
  bool enabled() const { return !path_.empty(); }

  /// Reads the file with `read(path)` (which throws on a malformed file). No file: nullopt.
  /// A file that `read` refuses (truncated, empty, wrong schema, a directory, unreadable) is
  /// renamed to `<path>.corrupt-<utime>` (utime: the wall clock in µs) and nullopt returned;
  /// problem() then says what was wrong and where the file went, as one line.
  template <class T>
  std::optional<T> load(const std::function<T(const std::string&)>& read) {
    std::optional<T> out;
    if (!present()) return out;
    try {
      out = read(path_);
    } catch (const std::exception& e) {
      setAside(e.what());
    }
    return out;
  }

  /// Moves the file aside as load does for a file that reads but cannot be used (e.g. θ̂ for
  /// other features); `why` becomes part of problem().
  void setAside(const std::string& why);

  /// The one line about an unusable file found by load or setAside; nullopt when there was none.
  const std::optional<std::string>& problem() const { return problem_; }
  /// Where the unusable file was moved (empty if it could not be moved).
  const std::string& setAsidePath() const { return set_aside_path_; }

  /// Writes `text` atomically (temporary file, fsync, rename). Never throws: on failure the
  /// previous file is untouched and the reason is returned (and kept in writeError()).
  /// `meanwhile` (if given) runs between the rename and the fsync (writeFileAtomically), also
  /// when the write fails: for a state that must be on file before a message about it goes out,
  /// without the fsync's time before it.
  std::optional<std::string> save(const std::string& text, const std::function<void()>& meanwhile = {});
  /// Why the last save failed; nullopt once a save succeeded again.
  const std::optional<std::string>& writeError() const { return write_error_; }

 private:
  bool present() const;

  std::string path_;
  std::optional<std::string> problem_;
  std::string set_aside_path_;
  std::optional<std::string> write_error_;
};

}  // namespace phri

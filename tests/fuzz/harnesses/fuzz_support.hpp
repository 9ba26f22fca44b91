#pragma once
// What every phri fuzz harness shares: the rule that bad input may only ever end in a
// phri::InputError (anything else escaping is a bug and aborts the run, so libFuzzer reports
// it), and a scratch directory laid out like deploy/ for the readers that take a path.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <phri/util/error.hpp>

namespace phri::fuzz {

/// Runs `read`; an InputError (the one way bad input may end) is swallowed, anything else
/// escapes to libFuzzer's std::terminate: a finding.
template <class F>
void expectOnlyInputError(F&& read) {
  try {
    read();
  } catch (const InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();  // errors are one line
  }
}

/// A private directory with robots/, scenes/, tasks/ and config/ linked to the repository's
/// deploy/ folders, fixtures/ to tests/fixtures and fuzz/ holding links to deploy/config's
/// files, so a fuzzed file written in fuzz/ finds whatever it names by the relative paths the
/// shipped files use (../robots/j2s7s300.urdf, inference.yaml).
class Scratch {
 public:
  Scratch() {
    char pattern[] = "/tmp/phri-fuzz-XXXXXX";
    if (!mkdtemp(pattern)) std::abort();
    root_ = pattern;
    namespace fs = std::filesystem;
    const fs::path source = PHRI_SOURCE_DIR;
    for (const char* folder : {"robots", "scenes", "tasks", "config"}) {
      fs::create_directory_symlink(source / "deploy" / folder, root_ / folder);
    }
    fs::create_directory_symlink(source / "tests" / "fixtures", root_ / "fixtures");
    fs::create_directory(root_ / "fuzz");
    // A fuzzed config finds the files its neighbours in deploy/config/ name (inference.yaml).
    for (const auto& entry : fs::directory_iterator(source / "deploy" / "config")) {
      fs::create_symlink(entry.path(), root_ / "fuzz" / entry.path().filename());
    }
  }
  ~Scratch() {
    std::error_code ignored;
    std::filesystem::remove_all(root_, ignored);
  }
  /// Writes `data` to fuzz/`name` and returns its path.
  std::string write(const std::string& name, const uint8_t* data, size_t size) const {
    const std::string path = (root_ / "fuzz" / name).string();
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                  static_cast<std::streamsize>(size));
    return path;
  }
  /// Removes the files of fuzz/ whose names start with `prefix` (what a reader set aside).
  void removeStartingWith(const std::string& prefix) const {
    for (const auto& entry : std::filesystem::directory_iterator(root_ / "fuzz")) {
      if (entry.path().filename().string().rfind(prefix, 0) == 0) std::filesystem::remove(entry.path());
    }
  }

 private:
  std::filesystem::path root_;
};

/// The process's scratch directory (removed at exit).
inline const Scratch& scratch() {
  static const Scratch instance;
  return instance;
}

}  // namespace phri::fuzz

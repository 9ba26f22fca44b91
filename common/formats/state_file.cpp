#include <phri/formats/state_file.hpp>

#include <chrono>
#include <filesystem>
#include <system_error>

#include <phri/formats/trajectory_file.hpp>

namespace phri {

StateFile::StateFile(std::string path) : path_(std::move(path)) {}

bool StateFile::present() const {
  std::error_code ec;
  // symlink_status: a dangling link is a file that is there but cannot be read.
  return enabled() && std::filesystem::symlink_status(path_, ec).type() != std::filesystem::file_type::not_found && !ec;
}

void StateFile::setAside(const std::string& why) {
  const int64_t utime =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string target = path_ + ".corrupt-" + std::to_string(utime);
  std::error_code ec;
  std::filesystem::rename(path_, target, ec);
  if (ec) {
    set_aside_path_.clear();
    problem_ = "state file unusable (" + why + ") and could not be moved aside (" + ec.message() + "); ignoring it";
  } else {
    set_aside_path_ = target;
    problem_ = "state file unusable (" + why + "); moved to " + target;
  }
}

std::optional<std::string> StateFile::save(const std::string& text, const std::function<void()>& meanwhile) {
  if (!enabled()) {
    if (meanwhile) meanwhile();
    return std::nullopt;
  }
  bool ran = false;
  const auto once = [&] {
    ran = true;
    meanwhile();
  };
  try {
    writeFileAtomically(path_, text, meanwhile ? std::function<void()>(once) : std::function<void()>());
    write_error_.reset();
  } catch (const std::exception& e) {
    write_error_ = std::string(e.what()) + (ran ? "" : "; the previous state file is kept");
  }
  if (meanwhile && !ran) meanwhile();
  return write_error_;
}

}  // namespace phri

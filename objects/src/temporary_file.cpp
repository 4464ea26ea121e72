#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <primgrasp/objects/temporary_file.hpp>
#include <string>
#include <system_error>

namespace primgrasp {

namespace fs = std::filesystem;

namespace {

/// Whether `pid` names no running process (kill with signal 0 only checks).
bool process_gone(const std::string& digits) {
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  return pid > 0 && pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH;
}

}  // namespace

fs::path temporary_beside(const fs::path& target) {
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + ".tmp";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && process_gone(name.substr(prefix.size()))) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);  // writers with companion files use a folder
    }
  }
  return target.parent_path() / (prefix + std::to_string(getpid()));
}

}  // namespace primgrasp

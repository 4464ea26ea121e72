#pragma once
// The readers take file names, not bytes: each fuzz input is written to a file of a private
// temporary folder (one per process, removed at exit), beside any companion files it names.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <utility>

namespace primgrasp::fuzz {

class FuzzFolder {
 public:
  /// `companions`: files of the source tree copied in, as {relative path, name in the folder}.
  explicit FuzzFolder(std::initializer_list<std::pair<const char*, const char*>> companions = {}) {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/primgrasp-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) std::abort();
    dir_ = pattern;
    for (const auto& [relative, name] : companions)
      std::filesystem::copy_file(std::filesystem::path(PRIMGRASP_SOURCE_DIR) / relative,
                                 dir_ / name);
  }
  ~FuzzFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  FuzzFolder(const FuzzFolder&) = delete;
  FuzzFolder& operator=(const FuzzFolder&) = delete;

  /// Writes the bytes to `name` in the folder and returns its path.
  std::filesystem::path write(const std::string& name, const uint8_t* data, size_t size) const {
    const std::filesystem::path file = dir_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return file;
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace primgrasp::fuzz

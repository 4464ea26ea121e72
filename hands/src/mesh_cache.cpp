#include "mesh_cache.hpp"

#include <map>
#include <mutex>
#include <primgrasp/objects/mesh_io.hpp>
#include <utility>

namespace primgrasp {

namespace fs = std::filesystem;

std::shared_ptr<const TriangleMesh> cached_mesh(const fs::path& file) {
  static std::mutex mutex;
  // Weak: the cache keeps nothing alive that no hand uses any more.
  static std::map<std::pair<std::string, fs::file_time_type>, std::weak_ptr<const TriangleMesh>>
      cache;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(file, ec);
  const auto key = std::make_pair((ec ? file : canonical).string(), fs::last_write_time(file, ec));
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto mesh = cache[key].lock()) return mesh;
  }
  // Read outside the lock: two threads may both read a new file once; either copy is right.
  auto mesh = std::make_shared<const TriangleMesh>(load_mesh(file));
  std::lock_guard<std::mutex> lock(mutex);
  cache[key] = mesh;
  return mesh;
}

}  // namespace primgrasp

#pragma once
/// The grasp database of `primgrasp batch`: one SQLite file (embedded, no server), schema
/// version 1 (docs/batch.md). An input (a mesh, or a scene of several objects) is stored once
/// per settings, in one transaction with its objects and their grasps, so a killed batch
/// loses at most the inputs in flight and never leaves a half-stored one (WAL journal).
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

struct sqlite3;

namespace primgrasp::cli {

/// Mass properties and primitives of one planned object.
struct ObjectRecord {
  std::string name;
  double mass = 0.0;    ///< kg
  double volume = 0.0;  ///< m^3
  std::array<double, 3> center_of_mass{};
  double max_radius = 0.0;                              ///< m
  nlohmann::json primitives = nlohmann::json::array();  ///< scene-file JSON of each
};

/// One input of a batch as stored.
struct InputRecord {
  std::string path;          ///< as the batch named it
  std::string content_hash;  ///< SHA-256 of the file and its list options
  bool failed = false;
  std::string error;         ///< the one-line reason when failed
  double planning_ms = 0.0;  ///< wall-clock time of the whole input (never compared)
  nlohmann::json timing;     ///< the result's timing_ms as planned (never compared)
  /// The `plan --json` result without its timing_ms (null when failed); its grasps are
  /// also stored row by row in the grasps table.
  nlohmann::json result;
  std::vector<ObjectRecord> objects;  ///< in the result's order
};

class GraspDatabase {
 public:
  /// Opens `file`, creating it (and the schema) when it does not exist and `create` is set.
  /// Throws InputError "<file>: <problem>" when it cannot be opened or written, or is not a
  /// primgrasp grasp database of this schema version.
  GraspDatabase(const std::filesystem::path& file, bool create);
  ~GraspDatabase();
  GraspDatabase(const GraspDatabase&) = delete;
  GraspDatabase& operator=(const GraspDatabase&) = delete;

  /// The id of these settings (their JSON dumped), stored when new.
  std::int64_t settings_id(const nlohmann::json& settings);
  /// Every settings stored, with its id, in id order.
  std::vector<std::pair<std::int64_t, nlohmann::json>> settings() const;

  /// Whether an input of this content hash is stored under these settings.
  bool contains(const std::string& content_hash, std::int64_t settings_id) const;

  /// Stores the input with its objects and grasps in one transaction; an input already
  /// stored (same hash and settings) is left as it is. Returns whether it was added.
  bool store(const InputRecord& input, std::int64_t settings_id);

  /// The inputs stored under these settings, in content-hash order.
  std::vector<InputRecord> inputs(std::int64_t settings_id) const;

  const std::filesystem::path& file() const { return file_; }

 private:
  void execute(const std::string& sql);
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
};

}  // namespace primgrasp::cli

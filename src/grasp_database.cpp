#include "grasp_database.hpp"

#include <sqlite3.h>

#include <primgrasp/objects/error.hpp>
#include <utility>

namespace primgrasp::cli {

namespace {

constexpr int kSchemaVersion = 1;

// Version 1. Poses are in the input's frame (the result JSON's), SI units.
constexpr const char* kSchema = R"sql(
CREATE TABLE settings (
  id INTEGER PRIMARY KEY,
  json TEXT NOT NULL UNIQUE);
CREATE TABLE inputs (
  id INTEGER PRIMARY KEY,
  settings_id INTEGER NOT NULL REFERENCES settings(id),
  path TEXT NOT NULL,
  content_hash TEXT NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('planned', 'failed')),
  error TEXT NOT NULL,
  planning_ms REAL NOT NULL,
  timing_json TEXT NOT NULL,
  result_json TEXT,
  UNIQUE (content_hash, settings_id));
CREATE TABLE objects (
  id INTEGER PRIMARY KEY,
  input_id INTEGER NOT NULL REFERENCES inputs(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  mass REAL NOT NULL, volume REAL NOT NULL,
  com_x REAL NOT NULL, com_y REAL NOT NULL, com_z REAL NOT NULL,
  max_radius REAL NOT NULL,
  primitives_json TEXT NOT NULL,
  UNIQUE (input_id, position));
CREATE TABLE grasps (
  object_id INTEGER NOT NULL REFERENCES objects(id) ON DELETE CASCADE,
  rank INTEGER NOT NULL,
  method TEXT NOT NULL, pregrasp TEXT NOT NULL,
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, qw REAL NOT NULL,
  approach_json TEXT NOT NULL, dofs_json TEXT NOT NULL, joints_json TEXT NOT NULL,
  epsilon REAL NOT NULL, volume REAL NOT NULL, force_closure INTEGER NOT NULL,
  contacts_json TEXT NOT NULL,
  lift_json TEXT,
  PRIMARY KEY (object_id, rank));
)sql";

/// A prepared statement, finalized when it goes.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &statement_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, const std::string& text) {
    check(sqlite3_bind_text(statement_, index, text.c_str(), static_cast<int>(text.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int index, double value) {
    check(sqlite3_bind_double(statement_, index, value));
    return *this;
  }
  Statement& bind(int index, std::int64_t value) {
    check(sqlite3_bind_int64(statement_, index, value));
    return *this;
  }
  Statement& bind_null(int index) {
    check(sqlite3_bind_null(statement_, index));
    return *this;
  }
  /// Steps once: true while a row is there.
  bool step() {
    const int code = sqlite3_step(statement_);
    if (code == SQLITE_ROW) return true;
    if (code == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db_));
  }
  void reset() {
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  std::int64_t integer(int column) const { return sqlite3_column_int64(statement_, column); }
  double real(int column) const { return sqlite3_column_double(statement_, column); }
  bool is_null(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }
  std::string text(int column) const {
    const unsigned char* value = sqlite3_column_text(statement_, column);
    return value ? std::string(reinterpret_cast<const char*>(value)) : std::string();
  }

 private:
  void check(int code) {
    if (code != SQLITE_OK) throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
};

std::string dump(const nlohmann::json& json) { return json.dump(); }

}  // namespace

GraspDatabase::GraspDatabase(const std::filesystem::path& file, bool create) : file_(file) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(file, ec);
  if (!exists && !create) throw InputError(file.string() + ": no such grasp database");
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(file.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(file.string() + ": cannot open the grasp database: " + why);
  }
  try {
    // Another process (a Slurm merge, a second batch) may hold the lock for a moment.
    sqlite3_busy_timeout(db_, 10000);
    execute("PRAGMA journal_mode = WAL");
    execute("PRAGMA foreign_keys = ON");
    Statement version(db_, "PRAGMA user_version");
    version.step();
    const std::int64_t found = version.integer(0);
    if (found == 0) {
      Statement tables(db_, "SELECT count(*) FROM sqlite_master");
      tables.step();
      if (tables.integer(0) != 0)
        throw InputError(file.string() + ": not a primgrasp grasp database (it has other tables)");
      execute("BEGIN");
      execute(kSchema);
      execute("PRAGMA user_version = " + std::to_string(kSchemaVersion));
      execute("COMMIT");
    } else if (found != kSchemaVersion) {
      throw InputError(file.string() + ": grasp database schema version " + std::to_string(found) +
                       ", this primgrasp reads version " + std::to_string(kSchemaVersion));
    }
  } catch (const InputError&) {
    sqlite3_close(db_);
    throw;
  } catch (const std::exception& e) {
    sqlite3_close(db_);
    throw InputError(file.string() + ": " + e.what());
  }
}

GraspDatabase::~GraspDatabase() { sqlite3_close(db_); }

void GraspDatabase::execute(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    fail(why);
  }
}

void GraspDatabase::fail(const std::string& what) const {
  throw InputError(file_.string() + ": " + what);
}

std::int64_t GraspDatabase::settings_id(const nlohmann::json& settings) {
  Statement insert(db_, "INSERT OR IGNORE INTO settings (json) VALUES (?1)");
  insert.bind(1, dump(settings)).step();
  Statement select(db_, "SELECT id FROM settings WHERE json = ?1");
  select.bind(1, dump(settings));
  if (!select.step()) fail("settings were not stored");
  return select.integer(0);
}

std::vector<std::pair<std::int64_t, nlohmann::json>> GraspDatabase::settings() const {
  Statement select(db_, "SELECT id, json FROM settings ORDER BY id");
  std::vector<std::pair<std::int64_t, nlohmann::json>> out;
  while (select.step()) out.emplace_back(select.integer(0), nlohmann::json::parse(select.text(1)));
  return out;
}

bool GraspDatabase::contains(const std::string& content_hash, std::int64_t settings_id) const {
  Statement select(db_, "SELECT 1 FROM inputs WHERE content_hash = ?1 AND settings_id = ?2");
  select.bind(1, content_hash).bind(2, settings_id);
  return select.step();
}

namespace {

void store_grasp(Statement& insert, std::int64_t object_id, const nlohmann::json& grasp) {
  const auto& position = grasp.at("pose").at("position");
  const auto& orientation = grasp.at("pose").at("orientation");
  const auto& quality = grasp.at("quality");
  insert.reset();
  insert.bind(1, object_id)
      .bind(2, grasp.at("rank").get<std::int64_t>())
      .bind(3, grasp.at("method").get<std::string>())
      .bind(4, grasp.at("pregrasp").get<std::string>());
  for (int i = 0; i < 3; ++i) insert.bind(5 + i, position.at(i).get<double>());
  for (int i = 0; i < 4; ++i) insert.bind(8 + i, orientation.at(i).get<double>());
  insert.bind(12, dump(grasp.at("approach")))
      .bind(13, dump(grasp.at("dofs")))
      .bind(14, dump(grasp.at("joints")))
      .bind(15, quality.at("epsilon").get<double>())
      .bind(16, quality.at("volume").get<double>())
      .bind(17, static_cast<std::int64_t>(quality.at("force_closure").get<bool>()))
      .bind(18, dump(grasp.at("contacts")));
  if (grasp.contains("lift"))
    insert.bind(19, dump(grasp.at("lift")));
  else
    insert.bind_null(19);
  insert.step();
}

}  // namespace

bool GraspDatabase::store(const InputRecord& input, std::int64_t settings_id) {
  execute("BEGIN IMMEDIATE");
  try {
    if (contains(input.content_hash, settings_id)) {
      execute("ROLLBACK");
      return false;
    }
    Statement insert_input(
        db_,
        "INSERT INTO inputs (settings_id, path, content_hash, status, error, "
        "planning_ms, timing_json, result_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, "
        "?8)");
    insert_input.bind(1, settings_id)
        .bind(2, input.path)
        .bind(3, input.content_hash)
        .bind(4, std::string(input.failed ? "failed" : "planned"))
        .bind(5, input.error)
        .bind(6, input.planning_ms)
        .bind(7, dump(input.timing));
    if (input.result.is_null())
      insert_input.bind_null(8);
    else
      insert_input.bind(8, dump(input.result));
    insert_input.step();
    const std::int64_t input_id = sqlite3_last_insert_rowid(db_);
    Statement insert_object(db_,
                            "INSERT INTO objects (input_id, position, name, mass, volume, com_x, "
                            "com_y, com_z, max_radius, primitives_json) VALUES (?1, ?2, ?3, ?4, "
                            "?5, ?6, ?7, ?8, ?9, ?10)");
    Statement insert_grasp(db_,
                           "INSERT INTO grasps VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                           "?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)");
    for (std::size_t o = 0; o < input.objects.size(); ++o) {
      const ObjectRecord& object = input.objects[o];
      insert_object.reset();
      insert_object.bind(1, input_id)
          .bind(2, static_cast<std::int64_t>(o))
          .bind(3, object.name)
          .bind(4, object.mass)
          .bind(5, object.volume)
          .bind(6, object.center_of_mass[0])
          .bind(7, object.center_of_mass[1])
          .bind(8, object.center_of_mass[2])
          .bind(9, object.max_radius)
          .bind(10, dump(object.primitives));
      insert_object.step();
      const std::int64_t object_id = sqlite3_last_insert_rowid(db_);
      if (input.result.is_null()) continue;
      for (const nlohmann::json& grasp : input.result.at("objects").at(o).at("grasps"))
        store_grasp(insert_grasp, object_id, grasp);
    }
    execute("COMMIT");
    return true;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<InputRecord> GraspDatabase::inputs(std::int64_t settings_id) const {
  Statement select_input(db_,
                         "SELECT id, path, content_hash, status, error, planning_ms, timing_json, "
                         "result_json "
                         "FROM inputs WHERE settings_id = ?1 ORDER BY content_hash");
  Statement select_objects(db_,
                           "SELECT name, mass, volume, com_x, com_y, com_z, max_radius, "
                           "primitives_json FROM objects WHERE input_id = ?1 ORDER BY position");
  select_input.bind(1, settings_id);
  std::vector<InputRecord> out;
  while (select_input.step()) {
    InputRecord input;
    input.path = select_input.text(1);
    input.content_hash = select_input.text(2);
    input.failed = select_input.text(3) == "failed";
    input.error = select_input.text(4);
    input.planning_ms = select_input.real(5);
    input.timing = nlohmann::json::parse(select_input.text(6));
    if (!select_input.is_null(7)) input.result = nlohmann::json::parse(select_input.text(7));
    select_objects.reset();
    select_objects.bind(1, select_input.integer(0));
    while (select_objects.step()) {
      ObjectRecord object;
      object.name = select_objects.text(0);
      object.mass = select_objects.real(1);
      object.volume = select_objects.real(2);
      for (int i = 0; i < 3; ++i) object.center_of_mass[i] = select_objects.real(3 + i);
      object.max_radius = select_objects.real(6);
      object.primitives = nlohmann::json::parse(select_objects.text(7));
      input.objects.push_back(std::move(object));
    }
    out.push_back(std::move(input));
  }
  return out;
}

}  // namespace primgrasp::cli

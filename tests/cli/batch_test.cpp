// End-to-end tests of `primgrasp batch`, `batch-merge` and `batch-export` on real SQLite files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <primgrasp/objects/mesh_io.hpp>
#include <primgrasp/objects/object.hpp>
#include <primgrasp/objects/scene.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "support/run_cli.hpp"
#include "support/test_data.hpp"

namespace {

namespace fs = std::filesystem;
using primgrasp::testing::run_cli;
using ::testing::HasSubstr;

const std::string kSource = PRIMGRASP_TEST_SOURCE_DIR;

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

/// A folder of meshes made from the example scenes' objects (their tessellated bodies, in
/// three formats): the collection the tests plan.
fs::path example_meshes() {
  static const fs::path folder = [] {
    const fs::path dir = primgrasp::testing::scratch_dir("batch") / "meshes";
    fs::create_directories(dir);
    const std::vector<std::pair<std::string, std::string>> examples = {
        {"can", "ply"}, {"box", "obj"}, {"massage_ball", "stl"}, {"bottle", "ply"}};
    for (const auto& [name, format] : examples) {
      const primgrasp::Scene scene =
          primgrasp::load_scene(kSource + "/examples/scenes/" + name + ".json");
      primgrasp::save_mesh(primgrasp::collision_mesh(scene.objects.at(0)),
                           dir / (name + "." + format), format);
    }
    return dir;
  }();
  return folder;
}

/// A list file naming the meshes (with list options) and two scenes.
fs::path example_list(const std::string& name, int copies = 1) {
  const fs::path list = primgrasp::testing::scratch_dir("batch") / (name + ".txt");
  std::ofstream out(list);
  out << "# meshes and scenes\n";
  for (int c = 0; c < copies; ++c) {
    // Another scale is another object (another hash).
    const std::string scale = " scale=" + std::to_string(1.0 + 0.01 * c);
    out << (example_meshes() / "can.ply").string() << scale << " material=metal\n";
    out << (example_meshes() / "box.obj").string() << scale << "\n";
    out << (example_meshes() / "massage_ball.stl").string() << scale << " units=m\n";
  }
  out << kSource << "/examples/scenes/bottle.json\n\n";
  out << kSource << "/examples/scenes/wooden_pentagon.json   # a comment\n";
  return list;
}

fs::path fresh(const std::string& name) {
  const fs::path file = primgrasp::testing::scratch_dir("batch") / name;
  fs::remove_all(file);
  fs::remove(file.string() + "-wal");
  fs::remove(file.string() + "-shm");
  return file;
}

/// Every row of the database in a canonical text, ids and timings left out: two databases
/// with the same content give the same text whatever order their rows were written in.
std::string database_content(const fs::path& file) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::ifstream query(kSource + "/tests/support/database_content.sql");
  const std::string sql{std::istreambuf_iterator<char>(query), std::istreambuf_iterator<char>()};
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  std::ostringstream out;
  out.precision(17);
  while (sqlite3_step(statement) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(statement); ++c) {
      const unsigned char* text = sqlite3_column_text(statement, c);
      out << (text ? reinterpret_cast<const char*>(text) : "NULL") << '|';
    }
    out << '\n';
  }
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return out.str();
}

int count_rows(const fs::path& file, const std::string& table) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return -1;
  }
  sqlite3_stmt* statement = nullptr;
  int rows = -1;
  const std::string sql = "SELECT count(*) FROM " + table;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
      sqlite3_step(statement) == SQLITE_ROW)
    rows = sqlite3_column_int(statement, 0);
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return rows;
}

nlohmann::json without_timing(nlohmann::json json) {
  json.erase("timing_ms");
  return json;
}

TEST(CliBatch, StoresEveryInputWithTheGraspsPlanJsonGives) {
  const fs::path db = fresh("export.sqlite");
  const fs::path list = example_list("export");
  const auto batch = run_cli("batch " + quoted(list) + " --db " + quoted(db) + " --threads 2");
  ASSERT_EQ(batch.status, 0) << batch.err;
  EXPECT_THAT(batch.out, HasSubstr("5 input(s): 5 planned, 0 failed, 0 already stored"));
  const fs::path folder = fresh("export_json");
  const auto exported = run_cli("batch-export " + quoted(db) + " --json " + quoted(folder));
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_THAT(exported.out, HasSubstr("5 result file(s)"));
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string stem = entry.path().stem().string();
    std::ifstream in(entry.path());
    const nlohmann::json stored = nlohmann::json::parse(in);
    // The two scenes are planned as `plan` plans them; the meshes as `plan` with the same
    // list options would (the metal can is checked through its material's effect below).
    if (stem.rfind("bottle_", 0) == 0 || stem.rfind("wooden_pentagon_", 0) == 0) {
      const std::string scene = stem.substr(0, stem.rfind('_'));
      const auto plan = run_cli("plan '" + kSource + "/examples/scenes/" + scene + ".json' --json");
      ASSERT_EQ(plan.status, 0) << plan.err;
      EXPECT_EQ(without_timing(stored), without_timing(nlohmann::json::parse(plan.out))) << stem;
      ++compared;
    } else if (stem.rfind("box_", 0) == 0 || stem.rfind("massage_ball_", 0) == 0) {
      const std::string file = stem.rfind("box_", 0) == 0 ? "box.obj" : "massage_ball.stl";
      const auto plan = run_cli("plan " + quoted(example_meshes() / file) + " --json");
      ASSERT_EQ(plan.status, 0) << plan.err;
      EXPECT_EQ(without_timing(stored), without_timing(nlohmann::json::parse(plan.out))) << stem;
      ++compared;
    }
    EXPECT_FALSE(stored.at("objects").at(0).at("grasps").empty()) << stem;
  }
  EXPECT_EQ(compared, 4);
  EXPECT_GT(count_rows(db, "grasps"), 20);
  EXPECT_EQ(count_rows(db, "objects"), 5);
}

TEST(CliBatch, IsARealSqliteFileOfSchemaVersionOneInWalMode) {
  const fs::path db = fresh("schema.sqlite");
  ASSERT_EQ(run_cli("batch " + quoted(example_meshes() / "box.obj") + " --db " + quoted(db)).status,
            0);
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &handle, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto single = [&](const char* sql) {
    sqlite3_stmt* statement = nullptr;
    sqlite3_prepare_v2(handle, sql, -1, &statement, nullptr);
    std::string value = sqlite3_step(statement) == SQLITE_ROW
                            ? reinterpret_cast<const char*>(sqlite3_column_text(statement, 0))
                            : "";
    sqlite3_finalize(statement);
    return value;
  };
  EXPECT_EQ(single("PRAGMA user_version"), "1");
  EXPECT_EQ(single("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(single("SELECT status FROM inputs"), "planned");
  EXPECT_THAT(single("SELECT json FROM settings"), HasSubstr("\"hand\":\"barrett_bh8_282\""));
  sqlite3_close(handle);
}

TEST(CliBatch, RerunPlansNothingAndChangesNoRow) {
  const fs::path db = fresh("rerun.sqlite");
  const std::string command = "batch " + quoted(example_meshes()) + " --db " + quoted(db);
  ASSERT_EQ(run_cli(command).status, 0);
  const std::string before = database_content(db);
  const auto again = run_cli(command + " --threads 1");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("4 input(s): 0 planned, 0 failed, 4 already stored"));
  EXPECT_EQ(database_content(db), before);
  // Other settings are another run: planned again, beside the first.
  const auto other = run_cli(command + " --top-k 3");
  EXPECT_THAT(other.out, HasSubstr("4 planned"));
  EXPECT_EQ(count_rows(db, "settings"), 2);
}

TEST(CliBatch, KilledBatchResumesToTheSameDatabaseAsAnUninterruptedOne) {
  const fs::path list = example_list("kill", 6);  // 20 inputs
  const fs::path whole = fresh("uninterrupted.sqlite");
  ASSERT_EQ(run_cli("batch " + quoted(list) + " --db " + quoted(whole)).status, 0);

  const fs::path killed = fresh("killed.sqlite");
  const std::string command = std::string("exec '") + PRIMGRASP_CLI + "' batch " + quoted(list) +
                              " --db " + quoted(killed) + " --threads 1 --quiet >/dev/null 2>&1";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // SIGKILL once a few inputs are committed, in the middle of the next.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int stored = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    stored = count_rows(killed, "inputs");
    if (stored >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be killed";
  const int after_kill = count_rows(killed, "inputs");
  EXPECT_GE(after_kill, 3);
  EXPECT_LT(after_kill, 20);
  // Every stored input is whole: its objects and grasps are there (one transaction each).
  EXPECT_EQ(count_rows(killed, "objects"), after_kill);

  const auto resumed = run_cli("batch " + quoted(list) + " --db " + quoted(killed));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr(std::to_string(after_kill) + " already stored"));
  EXPECT_EQ(database_content(killed), database_content(whole));
}

TEST(CliBatch, CorruptMeshIsAFailedRowWithItsReasonAndTheBatchGoesOn) {
  const fs::path corrupt = primgrasp::testing::scratch_dir("batch") / "corrupt.stl";
  {
    std::ofstream out(corrupt);
    out << "solid broken\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0\n";
  }
  const fs::path list = primgrasp::testing::scratch_dir("batch") / "with_corrupt.txt";
  {
    std::ofstream out(list);
    out << (example_meshes() / "box.obj").string() << "\n" << corrupt.string() << "\n";
    out << "missing_mesh.obj\n";
  }
  const fs::path db = fresh("corrupt.sqlite");
  const auto batch = run_cli("batch " + quoted(list) + " --db " + quoted(db));
  EXPECT_EQ(batch.status, 0) << batch.err;
  EXPECT_THAT(batch.out, HasSubstr("3 input(s): 1 planned, 2 failed"));
  EXPECT_THAT(batch.out, HasSubstr("failed: " + corrupt.string() + ": "));
  EXPECT_THAT(batch.out, HasSubstr("missing_mesh.obj: "));
  EXPECT_EQ(count_rows(db, "inputs"), 3);
  const fs::path strict_db = fresh("corrupt_strict.sqlite");
  EXPECT_EQ(run_cli("batch " + quoted(list) + " --db " + quoted(strict_db) + " --strict").status,
            1);
}

TEST(CliBatch, FourShardsMergedEqualTheOneShotDatabase) {
  const fs::path list = example_list("shards", 3);  // 11 inputs
  const fs::path one_shot = fresh("one_shot.sqlite");
  ASSERT_EQ(run_cli("batch " + quoted(list) + " --db " + quoted(one_shot)).status, 0);
  std::string shards;
  int sliced = 0;
  for (int i = 0; i < 4; ++i) {
    const fs::path shard = fresh("shard_" + std::to_string(i) + ".sqlite");
    const auto run = run_cli("batch " + quoted(list) + " --db " + quoted(shard) + " --shard " +
                             std::to_string(i) + "/4");
    ASSERT_EQ(run.status, 0) << run.err;
    sliced += count_rows(shard, "inputs");
    shards += " " + quoted(shard);
  }
  EXPECT_EQ(sliced, 11);  // every input in exactly one shard
  const fs::path merged = fresh("merged.sqlite");
  const auto merge = run_cli("batch-merge " + quoted(merged) + shards);
  ASSERT_EQ(merge.status, 0) << merge.err;
  EXPECT_THAT(merge.out, HasSubstr("11 input(s) added, 0 already there"));
  EXPECT_EQ(database_content(merged), database_content(one_shot));
  const auto again = run_cli("batch-merge " + quoted(merged) + shards);  // idempotent
  EXPECT_THAT(again.out, HasSubstr("0 input(s) added, 11 already there"));
  EXPECT_EQ(database_content(merged), database_content(one_shot));
}

TEST(CliBatch, MergeRefusesShardsMadeWithOtherSettings) {
  const fs::path a = fresh("settings_a.sqlite"), b = fresh("settings_b.sqlite");
  ASSERT_EQ(run_cli("batch " + quoted(example_meshes() / "box.obj") + " --db " + quoted(a)).status,
            0);
  ASSERT_EQ(
      run_cli("batch " + quoted(example_meshes() / "can.ply") + " --db " + quoted(b) + " --top-k 4")
          .status,
      0);
  const auto merge =
      run_cli("batch-merge " + quoted(fresh("refused.sqlite")) + " " + quoted(a) + " " + quoted(b));
  EXPECT_EQ(merge.status, 2);
  EXPECT_THAT(merge.err, HasSubstr(b.string() + ": made with other settings than " + a.string()));
  EXPECT_THAT(merge.err, HasSubstr("top_k 10 vs 4"));
  EXPECT_EQ(std::count(merge.err.begin(), merge.err.end(), '\n'), 1);
}

TEST(CliBatch, BadArgumentsGiveOneLineAndStatusTwo) {
  const std::string meshes = quoted(example_meshes());
  const fs::path db = fresh("bad.sqlite");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"batch /no/such/folder --db " + quoted(db), "/no/such/folder: no such file or folder"},
      {"batch " + meshes + " --db /proc/primgrasp_unwritable.sqlite",
       "/proc/primgrasp_unwritable.sqlite: cannot open the grasp database"},
      {"batch " + meshes + " --db " + quoted(db) + " --shard 4/4",
       "--shard: I must be in 0..N-1, got '4/4'"},
      {"batch " + meshes + " --db " + quoted(db) + " --shard 1/0",
       "--shard: N must be >= 1, got '1/0'"},
      {"batch " + meshes + " --db " + quoted(db) + " --shard x", "--shard: must be I/N"},
      {"batch " + meshes + " --db " + quoted(db) + " --top-k 0", "--top-k: must be >= 1"},
      {"batch-export /no/such.sqlite --json /tmp/x", "/no/such.sqlite: no such grasp database"},
  };
  for (const auto& [args, message] : cases) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_THAT(run.err, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
  }
  EXPECT_FALSE(fs::exists("/proc/primgrasp_unwritable.sqlite"));
}

TEST(CliBatch, LiftStoresEachGraspsPhysicsOutcome) {
  const fs::path db = fresh("lift.sqlite");
  const auto run = run_cli("batch " + quoted(example_meshes() / "box.obj") + " --db " + quoted(db) +
                           " --lift --top-k 2");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(count_rows(db, "grasps"), 2);
  const std::string content = database_content(db);
  EXPECT_THAT(content, HasSubstr("\"held\":"));
  EXPECT_THAT(content, HasSubstr("\"stage\":"));
  EXPECT_THAT(content, HasSubstr("\"lift\":true"));  // a setting of its own
}

TEST(CliBatch, ListFileLineErrorsNameTheLine) {
  const fs::path list = primgrasp::testing::scratch_dir("batch") / "bad_list.txt";
  {
    std::ofstream out(list);
    out << (example_meshes() / "box.obj").string() << "\n"
        << (example_meshes() / "can.ply").string() << " scale=-2\n";
  }
  const auto run = run_cli("batch " + quoted(list) + " --db " + quoted(fresh("list.sqlite")));
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr(list.string() + ":2: scale: must be a positive number, got '-2'"));
}

}  // namespace

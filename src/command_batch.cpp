// primgrasp batch OBJECTS --db FILE: plan a collection into a grasp database;
// primgrasp batch-merge OUT SHARD...: merge the shards of a sliced batch;
// primgrasp batch-export DB --json DIR: one plan result JSON per stored input.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <primgrasp/io/plan_input.hpp>
#include <primgrasp/io/plan_json.hpp>
#include <primgrasp/objects/error.hpp>
#include <primgrasp/objects/scene.hpp>
#include <string>
#include <vector>

#include "batch_inputs.hpp"
#include "commands.hpp"
#include "grasp_database.hpp"
#include "output.hpp"
#include "plan_lift.hpp"
#include "plan_options.hpp"
#include "progress_bar.hpp"

namespace primgrasp::cli {

namespace {

struct BatchOptions : PlanOptions {
  std::string objects;
  std::string db;
  std::string shard;  ///< "I/N": plan only the I-th of N slices
  bool quiet = false;
  bool strict = false;
  bool lift = false;  ///< check every stored grasp in physics on the input itself
};

struct Shard {
  std::uint64_t index = 0, count = 1;
};

Shard parse_shard(const std::string& text) {
  if (text.empty()) return {};
  const std::size_t slash = text.find('/');
  Shard shard;
  try {
    std::size_t used_index = 0, used_count = 0;
    if (slash == std::string::npos || text[0] == '-' || text[slash + 1] == '-')
      throw std::invalid_argument(text);
    shard.index = std::stoull(text.substr(0, slash), &used_index);
    shard.count = std::stoull(text.substr(slash + 1), &used_count);
    if (used_index != slash || used_count != text.size() - slash - 1)
      throw std::invalid_argument(text);
  } catch (const std::exception&) {
    throw InputError("--shard: must be I/N with whole numbers, got '" + text + "'");
  }
  if (shard.count < 1) throw InputError("--shard: N must be >= 1, got '" + text + "'");
  if (shard.index >= shard.count)
    throw InputError("--shard: I must be in 0..N-1, got '" + text + "'");
  return shard;
}

ObjectRecord object_record(const Object& object) {
  const MassProperties mass = mass_properties(object);
  ObjectRecord record;
  record.name = object.name;
  record.mass = object.mass;
  record.volume = mass.volume;
  for (int i = 0; i < 3; ++i) record.center_of_mass[i] = mass.center_of_mass[i];
  record.max_radius = mass.max_radius;
  for (const Primitive& primitive : object.primitives)
    record.primitives.push_back(primitive_to_json(primitive));
  return record;
}

/// Plans one input as `plan --json` (with --lift: `plan --lift --json`) would, on one thread:
/// the batch runs inputs in parallel. Any error the input causes is recorded as its failure.
InputRecord plan_one(const BatchInput& input, const BatchOptions& options,
                     const PlanRequest& request, const HandModel& hand) {
  const auto start = std::chrono::steady_clock::now();
  InputRecord record;
  record.path = input.path.string();
  record.content_hash = input.content_hash;
  try {
    if (!input.error.empty()) throw InputError(input.error);
    PlanInput plan_input = load_plan_input(input.path, false, options.seed, 1);
    if (input.scale != 1.0) {
      if (plan_input.kind == InputKind::Cloud)
        throw InputError(input.path.string() +
                         ": scale and units apply to meshes and scenes, "
                         "not to clouds");
      plan_input.scene = scaled(plan_input.scene, input.scale);
    }
    if (options.lift && plan_input.kind == InputKind::Cloud)
      throw InputError(input.path.string() +
                       ": --lift checks grasps on the true object, which a cloud does not give");
    if (input.material)
      for (Object& object : plan_input.scene.objects) object.material = *input.material;
    PlanRequest input_request = request;
    input_request.observed = plan_input.observed;  // a cloud's points are its obstacle
    const PlanResult result = plan(plan_input.scene, hand, input_request);
    std::vector<std::vector<nlohmann::json>> lifts;
    if (options.lift)
      for (const auto& object :
           lift_checks(plan_input.scene, true, plan_input, result, hand, LiftRequest{}, 1)) {
        lifts.emplace_back();
        for (const LiftResult& lift : object) lifts.back().push_back(lift_json(lift));
      }
    record.result =
        plan_json(plan_input, result, hand, options.seed, options.lift ? &lifts : nullptr);
    record.timing = record.result.at("timing_ms");
    record.result.erase("timing_ms");
    for (const Object& object : plan_input.scene.objects)
      record.objects.push_back(object_record(object));
  } catch (const std::exception& e) {
    // InputError already names the file; anything else is put in its context.
    const bool named = dynamic_cast<const InputError*>(&e) != nullptr;
    record.failed = true;
    record.error = named ? e.what() : input.path.string() + ": " + e.what();
    record.result = nullptr;
    record.objects.clear();
  }
  record.planning_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return record;
}

std::size_t grasp_count(const InputRecord& record) {
  std::size_t count = 0;
  if (!record.result.is_null())
    for (const auto& object : record.result.at("objects")) count += object.at("grasps").size();
  return count;
}

int run_batch(const BatchOptions& options) {
  PlanRequest request = plan_request(options);
  const Shard shard = parse_shard(options.shard);
  if (options.db.empty()) throw InputError("--db: give the grasp database file");
  const std::vector<BatchInput> all =
      batch_inputs(options.objects, options.units == "mm" ? 1e-3 : 1.0);
  const HandModel hand = load_hand(options.hand);
  GraspDatabase db(options.db, true);
  nlohmann::json settings_json = planning_settings(options, hand);
  settings_json["lift"] = options.lift;
  const std::int64_t settings = db.settings_id(settings_json);

  std::vector<const BatchInput*> todo;
  std::size_t other_shards = 0, stored_before = 0;
  for (const BatchInput& input : all) {
    if (shard_of(input, shard.count) != shard.index)
      ++other_shards;
    else if (db.contains(input.content_hash, settings))
      ++stored_before;
    else
      todo.push_back(&input);
  }

  const int threads =
      options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  request.threads = 1;  // the inputs run in parallel; each plan alone
  ProgressBar progress(todo.size(), !options.quiet && ProgressBar::stderr_is_terminal());
  std::mutex store_mutex;
  std::vector<std::string> failures;
  std::size_t planned = 0, grasps = 0;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t i) {
      const InputRecord record = plan_one(*todo[i], options, request, hand);
      const std::size_t count = grasp_count(record);
      {
        std::lock_guard<std::mutex> lock(store_mutex);
        db.store(record, settings);
        if (record.failed)
          failures.push_back(record.error);
        else
          ++planned, grasps += count;
      }
      progress.advance(count);
    });
  });
  progress.finish();

  std::sort(failures.begin(), failures.end());
  std::cout << "batch: " << all.size() << " input(s)";
  if (shard.count > 1)
    std::cout << ", shard " << shard.index << "/" << shard.count << " has "
              << all.size() - other_shards;
  std::cout << ": " << planned << " planned, " << failures.size() << " failed, " << stored_before
            << " already stored; " << grasps << " grasp(s) stored in " << options.db << '\n';
  for (const std::string& failure : failures) std::cout << "failed: " << failure << '\n';
  return options.strict && !failures.empty() ? 1 : 0;
}

/// "top_k 10 here, 5 there; seed ..." for two settings that differ.
std::string settings_difference(const nlohmann::json& a, const nlohmann::json& b) {
  std::string out;
  for (const auto& [key, value] : a.items()) {
    const nlohmann::json other = b.contains(key) ? b.at(key) : nlohmann::json(nullptr);
    if (value != other)
      out += (out.empty() ? "" : "; ") + key + " " + value.dump() + " vs " + other.dump();
  }
  for (const auto& [key, value] : b.items())
    if (!a.contains(key)) out += (out.empty() ? "" : "; ") + key + " null vs " + value.dump();
  return out;
}

/// The one settings of a shard database with its id (refusing one with several).
std::pair<std::int64_t, nlohmann::json> only_settings(const GraspDatabase& db) {
  const auto settings = db.settings();
  if (settings.size() != 1)
    throw InputError(db.file().string() + ": a shard holds one batch's settings, this has " +
                     std::to_string(settings.size()));
  return settings.front();
}

void run_merge(const std::string& out, const std::vector<std::string>& shards) {
  std::vector<std::unique_ptr<GraspDatabase>> inputs;
  for (const std::string& shard : shards)
    inputs.push_back(std::make_unique<GraspDatabase>(shard, false));
  const nlohmann::json settings = only_settings(*inputs.front()).second;
  for (const auto& shard : inputs) {
    const nlohmann::json other = only_settings(*shard).second;
    if (other != settings)
      throw InputError(shard->file().string() + ": made with other settings than " +
                       inputs.front()->file().string() + " (" +
                       settings_difference(settings, other) + ")");
  }
  GraspDatabase merged(out, true);
  for (const auto& [existing_id, existing] : merged.settings())
    if (existing != settings)
      throw InputError(out + ": holds other settings than the shards (" +
                       settings_difference(existing, settings) + ")");
  const std::int64_t id = merged.settings_id(settings);
  std::size_t added = 0, present = 0;
  for (const auto& shard : inputs)
    for (const InputRecord& record : shard->inputs(only_settings(*shard).first))
      (merged.store(record, id) ? added : present) += 1;
  std::cout << "batch-merge: " << shards.size() << " shard(s) into " << out << ": " << added
            << " input(s) added, " << present << " already there\n";
}

std::string export_name(const InputRecord& record) {
  return std::filesystem::path(record.path).stem().string() + "_" +
         record.content_hash.substr(0, 12) + ".json";
}

void run_export(const std::string& file, const std::string& folder) {
  if (folder.empty()) throw InputError("--json: give the folder to write into");
  const GraspDatabase db(file, false);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(folder + ": cannot create the folder: " + ec.message());
  const auto all_settings = db.settings();
  std::size_t written = 0, failed = 0;
  for (const auto& [id, settings] : all_settings) {
    const std::string prefix = all_settings.size() > 1 ? "s" + std::to_string(id) + "_" : "";
    for (const InputRecord& record : db.inputs(id)) {
      if (record.failed) {
        ++failed;
        continue;
      }
      nlohmann::json result = record.result;
      result["timing_ms"] = record.timing;
      write_output((std::filesystem::path(folder) / (prefix + export_name(record))).string(),
                   result.dump(2) + "\n");
      ++written;
    }
  }
  std::cout << "batch-export: " << written << " result file(s) in " << folder << " (" << failed
            << " failed input(s) have none)\n";
}

}  // namespace

void add_batch_commands(CLI::App& app) {
  auto options = std::make_shared<BatchOptions>();
  options->threads = 0;
  CLI::App* batch = app.add_subcommand(
      "batch",
      "Plan a collection (a folder of meshes, a list file or a scene) into a grasp "
      "database (SQLite); resumable, shardable for a cluster");
  batch
      ->add_option("objects", options->objects,
                   "a folder of meshes, a list file (.txt/.list: PATH [scale=S] [units=m|mm] "
                   "[material=NAME] a line) or one scene/mesh")
      ->required();
  batch->add_option("--db", options->db, "the grasp database (SQLite) to add to")->required();
  batch->add_option("--shard", options->shard,
                    "I/N: plan only the I-th of N slices of OBJECTS (by content hash)");
  batch->add_flag("--quiet", options->quiet, "no progress bar");
  batch->add_flag("--strict", options->strict, "exit status 1 when an input failed");
  batch->add_flag("--lift", options->lift,
                  "check every stored grasp in physics (the lift-and-shake of plan --lift) on "
                  "the input itself (not for clouds)");
  add_planning_options(batch, *options);
  batch->callback([options] {
    const int status = run_batch(*options);
    if (status != 0) throw CLI::RuntimeError(status);
  });

  auto merge_out = std::make_shared<std::string>();
  auto merge_shards = std::make_shared<std::vector<std::string>>();
  CLI::App* merge = app.add_subcommand(
      "batch-merge", "Merge shard databases of one batch (idempotent; settings must match)");
  merge->add_option("out", *merge_out, "the merged database (created when missing)")->required();
  merge->add_option("shards", *merge_shards, "shard databases")->required();
  merge->callback([merge_out, merge_shards] { run_merge(*merge_out, *merge_shards); });

  auto export_db = std::make_shared<std::string>();
  auto export_dir = std::make_shared<std::string>();
  CLI::App* exporter = app.add_subcommand(
      "batch-export", "One result JSON per stored input, in the schema `plan --json` writes");
  exporter->add_option("db", *export_db, "the grasp database")->required();
  exporter->add_option("--json", *export_dir, "folder to write the JSON files into")->required();
  exporter->callback([export_db, export_dir] { run_export(*export_db, *export_dir); });
}

}  // namespace primgrasp::cli

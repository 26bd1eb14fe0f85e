#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/step_worker.h"
#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "core/number_format.h"
#include "core/sha256.h"
#include "core/standard_io.h"
#include "model/model_file.h"
#include "pipeline/batch_manifest.h"
#include "regression/observation_table.h"
#include "store/fleet_store.h"

namespace drillkit::cli {
namespace {

namespace fs = std::filesystem;

struct BatchOptions {
  std::string manifest_path;
  std::string shard;
  int jobs = 0;
  // For a CSV manifest, which holds only the holes:
  std::string run = "observe";
  std::string output_dir;
  std::string model;
  std::string strata;
  std::string store;  // the fleet store to keep each hole in, "" for none
};

pipeline::Manifest ReadManifest(const std::string& path, const BatchOptions& o) {
  if (std::filesystem::path(path).extension() == ".csv") {
    // A CSV manifest lists the holes; the rest comes from the options, as a JSON
    // manifest's "holes_csv" does.
    if (o.output_dir.empty())
      throw InputError(path, "", "expected --output-dir with a CSV manifest");
    nlohmann::json json = {{"schema", "drillkit.batch/1"},
                           {"output_dir", fs::absolute(o.output_dir).string()},
                           {"run", nlohmann::json::array()},
                           {"holes_csv", fs::absolute(path).string()}};
    std::stringstream steps(o.run);
    for (std::string step; std::getline(steps, step, ',');)
      json["run"].push_back(pipeline::BatchStep(step, nullptr));
    if (!o.model.empty()) json["model"] = fs::absolute(o.model).string();
    if (!o.strata.empty()) json["strata"] = fs::absolute(o.strata).string();
    return pipeline::ManifestFromJson(json, path);
  }
  return pipeline::ManifestFromJson(ReadJsonFile(path), path);
}

struct StepResult {
  std::string step;
  // ok, skipped (its record matches), partial (exit 3: it wrote what it could and named what
  // it could not, in its step log), failed
  std::string status;
  std::string reason;  // why it ran: no record, a failed run, which file changed
  int exit_code = 0;
  double seconds = 0.0;
};

// A step's files: what it reads and what it writes, and the arguments it runs with.
struct StepPlan {
  std::vector<std::string> args;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::string record;  // OUT/HOLE/STEP.record.json
};

// The digests of files, each read once per hole; "" for a file that does not exist.
class Digests {
 public:
  const std::string& Of(const std::string& path) {
    const auto it = known_.find(path);
    if (it != known_.end()) return it->second;
    std::error_code error;
    return known_[path] = fs::is_regular_file(path, error) ? Sha256OfFile(path) : "";
  }
  void Forget(const std::string& path) { known_.erase(path); }

 private:
  std::map<std::string, std::string> known_;
};

// drillkit.step-record/1 (docs/formats.md, "Batch step record"): the arguments, the exit
// code and the SHA-256 of every input and output of a step's last run.
nlohmann::json RecordOf(const StepPlan& plan, int exit_code, Digests& digests) {
  nlohmann::json record = {{"schema", "drillkit.step-record/1"},
                           {"args", plan.args},
                           {"exit_code", exit_code},
                           {"inputs", nlohmann::json::object()},
                           {"outputs", nlohmann::json::object()}};
  for (const std::string& path : plan.inputs) record["inputs"][path] = digests.Of(path);
  for (const std::string& path : plan.outputs) record["outputs"][path] = digests.Of(path);
  return record;
}

// Why the step must run again, or "" when its record still holds: it exited 0 with these
// arguments, and every input and output is as it recorded them.
std::string WhyRedo(const StepPlan& plan, Digests& digests) {
  nlohmann::json record;
  try {
    record = ReadJsonFile(plan.record);
  } catch (const InputError&) {
    return "no record of a run";
  }
  if (!record.is_object() || record.value("schema", "") != "drillkit.step-record/1" ||
      !record.value("exit_code", nlohmann::json()).is_number_integer()) {
    return "its record is not a step record";
  }
  if (record["exit_code"].get<int>() != 0) return "its last run failed";
  if (record.value("args", nlohmann::json()) != nlohmann::json(plan.args)) {
    return "its arguments changed";
  }
  for (const auto& [kind, paths] :
       {std::pair{"inputs", &plan.inputs}, std::pair{"outputs", &plan.outputs}}) {
    const nlohmann::json& recorded = record.value(kind, nlohmann::json::object());
    for (const std::string& path : *paths) {
      const auto it = recorded.find(path);
      if (it == recorded.end() || !it->is_string() || it->get<std::string>() != digests.Of(path)) {
        return std::string(kind == std::string("inputs") ? "input" : "output") + " " +
               fs::path(path).filename().string() + " changed";
      }
    }
  }
  return "";
}

std::vector<StepResult> RunHole(const pipeline::Manifest& m,
                                const pipeline::Hole& h,
                                StepWorker& worker) {
  const fs::path dir = fs::path(m.output_dir) / h.id;
  fs::create_directories(dir);
  const std::string stem = fs::path(h.log).stem().string();
  const std::string observations = (dir / "observations.csv").string();
  const std::string model = (dir / "model.json").string();
  const std::string validation = (dir / (stem + ".validation.csv")).string();
  const std::string overlay = (dir / (stem + ".validation.svg")).string();
  const std::string recognized = (dir / "recognized.strata.json").string();
  const std::string recognized_table = (dir / "recognized.csv").string();
  std::vector<std::string> inputs = {h.log, h.strata};
  inputs.push_back(h.channels.empty() ? fs::path(h.log).replace_extension(".channels.json").string()
                                      : h.channels);
  Digests digests;
  std::vector<StepResult> results;
  for (const std::string& step : m.run) {
    StepPlan plan;
    plan.args = {step};
    plan.inputs = inputs;
    plan.record = (dir / (step + ".record.json")).string();
    if (step == "observe") {
      plan.args.insert(plan.args.end(), {h.log, "--strata", h.strata, "-o", observations});
      if (m.observe_by_depth) {
        plan.args.insert(plan.args.end(),
                         {"--by", "depth", "--interval-ft", Significant(m.interval_ft, 17)});
      }
      plan.outputs = {observations};
    } else if (step == "fit") {
      // One thread a fit: the holes are what run side by side.
      plan.args.insert(plan.args.end(), {h.log, "--strata", h.strata, "--base", m.model, "-o",
                                         model, "--threads", "1"});
      plan.outputs = {model};
      plan.inputs.push_back(m.model);
    } else if (step == "recognize") {
      plan.args.insert(plan.args.end(),
                       {h.log, "--model", m.model, "--interval", Significant(m.interval_ft, 17),
                        "ft", "-o", recognized, "--table", recognized_table});
      plan.outputs = {recognized, recognized_table};
      plan.inputs.push_back(m.model);
    } else {
      const bool fitted = std::find(m.run.begin(), m.run.end(), "fit") != m.run.end();
      const std::string used = fitted ? model : m.model;
      plan.args.insert(plan.args.end(), {"--model", used, h.log, "--strata", h.strata,
                                         "--output-dir", dir.string()});
      plan.outputs = {validation, overlay};
      plan.inputs.push_back(used);
    }
    if (!h.channels.empty()) plan.args.insert(plan.args.end(), {"--channels", h.channels});
    StepResult r{step, "ok", WhyRedo(plan, digests), 0, 0.0};
    if (r.reason.empty()) {
      r.status = "skipped";
    } else {
      const auto start = std::chrono::steady_clock::now();
      r.exit_code = worker.Run(plan.args, (dir / (step + ".log")).string());
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (r.exit_code == 3) r.status = "partial";
      if (r.exit_code != 0 && r.exit_code != 3) r.status = "failed";
      for (const std::string& output : plan.outputs) digests.Forget(output);
      const nlohmann::json record = RecordOf(plan, r.exit_code, digests);
      WriteFileAtomically(plan.record, [&](std::ostream& out) { out << record.dump(2) << '\n'; });
    }
    results.push_back(r);
    if (r.status == "failed") break;  // later steps need this one's output
  }
  return results;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto whole = [](const std::string& digits) {
    return !digits.empty() && digits.size() <= 6 &&
           digits.find_first_not_of("0123456789") == std::string::npos;
  };
  if (slash != std::string::npos && whole(text.substr(0, slash)) && whole(text.substr(slash + 1))) {
    const int index = std::stoi(text.substr(0, slash));
    const int count = std::stoi(text.substr(slash + 1));
    if (count >= 1 && index < count) return {index, count};
  }
  throw InputError("--shard", text, "expected I/N, two whole numbers with 0 <= I < N");
}

// The hole as the store keeps it: its steps, and the observations and laws they left.
store::HoleOutcome OutcomeOf(const pipeline::Manifest& m,
                             const pipeline::Hole& h,
                             const std::vector<StepResult>& results) {
  store::HoleOutcome outcome;
  outcome.hole = h;
  outcome.drilling_order = static_cast<int>(&h - m.holes.data());
  const fs::path dir = fs::path(m.output_dir) / h.id;
  for (const StepResult& r : results) {
    outcome.steps.push_back({r.step, r.status, r.reason, r.exit_code, r.seconds});
    if (r.status == "failed") continue;
    const fs::path observations = dir / "observations.csv", fitted = dir / "model.json",
                   recognized = dir / "recognized.strata.json";
    if (r.step == "observe" && fs::exists(observations)) {
      outcome.observations = regression::ReadObservationsCsv(observations.string());
    } else if (r.step == "fit" && fs::exists(fitted)) {
      outcome.fitted = model::ReadModelFile(fitted.string());
    } else if (r.step == "recognize" && fs::exists(recognized)) {
      outcome.recognized = model::ReadStrataFile(recognized.string());
    }
  }
  return outcome;
}

void RunBatch(const BatchOptions& o) {
  const pipeline::Manifest m = ReadManifest(o.manifest_path, o);
  std::optional<store::FleetStore> fleet;
  if (!o.store.empty()) fleet.emplace(o.store);
  const auto [index, count] = o.shard.empty() ? std::pair<int, int>{0, 1} : ParseShard(o.shard);
  std::vector<const pipeline::Hole*> mine;
  for (std::size_t i = 0; i < m.holes.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(count)) == index) mine.push_back(&m.holes[i]);
  }
  const unsigned jobs = o.jobs > 0 ? static_cast<unsigned>(o.jobs)
                                   : std::max(1u, std::thread::hardware_concurrency());
  const bool terminal = isatty(2);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0}, failed{0}, partial{0};
  std::mutex print;
  std::string store_error;  // the first hole the store could not keep: the batch stops there
  const auto work = [&] {
    StepWorker worker("/proc/self/exe");
    for (std::size_t i; (i = next++) < mine.size();) {
      const pipeline::Hole& h = *mine[i];
      const std::vector<StepResult> results = RunHole(m, h, worker);
      const std::lock_guard<std::mutex> lock(print);
      if (fleet) {
        try {
          fleet->PutHole(OutcomeOf(m, h, results));
        } catch (const Error& e) {
          if (store_error.empty()) store_error = "hole " + h.id + ": " + e.what();
          next = mine.size();
          return;
        }
      }
      bool ok = true;
      bool whole = true;
      for (const StepResult& r : results) {
        ok = ok && r.status != "failed";
        whole = whole && r.status != "partial";
        nlohmann::json line = {{"hole", h.id},
                               {"log", h.log},
                               {"step", r.step},
                               {"status", r.status},
                               {"seconds", r.seconds}};
        if (r.status != "skipped") line["reason"] = r.reason;
        if (r.status == "failed" || r.status == "partial") {
          line["exit_code"] = r.exit_code;
          line["details"] = (fs::path(m.output_dir) / h.id / (r.step + ".log")).string();
        }
        if (!terminal) std::cout << line.dump() << std::endl;
      }
      if (!ok) {
        ++failed;
      } else if (!whole) {
        ++partial;
      }
      ++done;
      if (terminal) {
        const int width = 30;
        const int filled = static_cast<int>(width * done / static_cast<int>(mine.size()));
        std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
                  << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done
                  << "/" << mine.size() << " holes, " << failed << " failed, " << partial
                  << " partial" << std::flush;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<std::size_t>(jobs, std::max<std::size_t>(1, mine.size())); ++t)
    pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (terminal) std::cerr << "\n";
  if (!store_error.empty()) {
    throw Error("the fleet store " + o.store + " could not keep " + store_error +
                "; the holes before it are kept, a rerun resumes from there");
  }
  nlohmann::json summary = {{"holes", mine.size()},
                            {"failed", failed.load()},
                            {"partial", partial.load()},
                            {"shard", std::to_string(index) + "/" + std::to_string(count)}};
  if (fleet) summary["store"] = fleet->path();
  std::cout << summary.dump() << std::endl;
  if (failed > 0 || partial > 0) {
    throw NoResultError(std::to_string(failed.load()) + " of " + std::to_string(mine.size()) +
                        " holes failed and " + std::to_string(partial.load()) +
                        " are partial; each one's step log is named in its result line");
  }
}

void RunMerge(const std::vector<std::string>& tables, const std::string& output) {
  regression::ObservationTable merged;
  for (const std::string& path : tables) {
    regression::ObservationTable t = regression::ReadObservationsCsv(path);
    if (!merged.rows.empty() && !(t.quantities == merged.quantities)) {
      throw InputError(path, "header",
                       "expected the same W and rotation quantities as " + tables.front());
    }
    merged.quantities = t.quantities;
    merged.logs.insert(merged.logs.end(), t.logs.begin(), t.logs.end());
    merged.rows.insert(merged.rows.end(), t.rows.begin(), t.rows.end());
  }
  WriteFileAtomically(output,
                      [&](std::ostream& out) { regression::WriteObservationsCsv(merged, out); });
  std::cout << "Wrote " << DisplayPath(output) << ": " << merged.rows.size()
            << " observations from " << tables.size() << " tables\n";
}

}  // namespace

void AddBatchCommands(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* batch = app.add_subcommand(
      "batch", "Run observe, fit and validate over a fleet's holes on every core");
  batch
      ->add_option("MANIFEST", o->manifest_path,
                   "drillkit.batch/1 manifest (.json), or a CSV of holes (log,channels,strata)")
      ->required();
  batch->add_option("--run", o->run, "With a CSV manifest: the steps, comma separated")
      ->capture_default_str();
  batch->add_option("--output-dir", o->output_dir, "With a CSV manifest: the output folder");
  batch->add_option("--model", o->model, "With a CSV manifest: the base / validated model");
  batch->add_option("--strata", o->strata, "With a CSV manifest: the default strata");
  batch->add_option("--shard", o->shard, "I/N: every N-th hole from the I-th (0-based)");
  batch->add_option("--jobs", o->jobs, "Holes at a time; default one per core")->check(Positive());
  batch->add_option("--store", o->store,
                    "Fleet store (SQLite) to keep each hole's steps, observations and fits in; "
                    "made when missing (docs/store.md)");
  batch->callback([o] { RunBatch(*o); });

  auto tables = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>();
  CLI::App* merge =
      app.add_subcommand("merge", "Combine per-hole observation tables into one, for a fleet fit");
  merge->add_option("TABLE", *tables, "Observation tables")->required();
  merge->add_option("-o,--output", *output, "Merged table to write")->required();
  merge->callback([tables, output] { RunMerge(*tables, *output); });
}

}  // namespace drillkit::cli

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "regression/observation_table.h"

namespace drillkit::cli {
namespace {

namespace fs = std::filesystem;

// One hole of a fleet: its log, and the map and strata it is read with.
struct Hole {
  std::string id;  // the log's file name without extension: its output folder
  std::string log, channels, strata;
};

struct Manifest {
  std::vector<Hole> holes;
  std::vector<std::string> run;  // observe, fit, validate, in that order
  std::string model;             // the base for fit, the model for validate without fit
  std::string output_dir;
};

struct BatchOptions {
  std::string manifest_path;
  std::string shard;
  int jobs = 0;
  // For a CSV manifest, which holds only the holes:
  std::string run = "observe";
  std::string output_dir;
  std::string model;
  std::string strata;
};

// drillkit.batch/1 (docs/formats.md): {"schema", "output_dir", "run": ["observe", "fit",
// "validate"], "model", "strata" and "channels" (the defaults), "holes": [{"log",
// "channels", "strata"}], or "holes_csv": a CSV with a header line and one hole a line,
// log[,channels[,strata]]}; paths relative to the manifest's folder.
// The steps a manifest or --run names: observe, fit, validate.
std::string Step(const std::string& name, const JsonNode* where) {
  if (name == "observe" || name == "fit" || name == "validate") return name;
  if (where) where->Fail("expected \"observe\", \"fit\" or \"validate\"");
  throw InputError("--run", name, "expected observe, fit or validate, comma separated");
}

Manifest ManifestFromJson(const nlohmann::json& json, const std::string& path);

Manifest ReadManifest(const std::string& path, const BatchOptions& o) {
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
      json["run"].push_back(Step(step, nullptr));
    if (!o.model.empty()) json["model"] = fs::absolute(o.model).string();
    if (!o.strata.empty()) json["strata"] = fs::absolute(o.strata).string();
    return ManifestFromJson(json, path);
  }
  return ManifestFromJson(ReadJsonFile(path), path);
}

Manifest ManifestFromJson(const nlohmann::json& json, const std::string& path) {
  const JsonNode root(json, path);
  root.CheckSchema("batch", 1);
  root.ExpectOnlyKeys({"schema", "description", "output_dir", "run", "model", "strata", "channels",
                       "holes", "holes_csv"});
  const fs::path base = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& p) {
    return p.empty() || fs::path(p).is_absolute() ? p : (base / p).lexically_normal().string();
  };
  Manifest m;
  m.output_dir = resolve(root.At("output_dir").String());
  m.model = resolve(root.StringOr("model", ""));
  const std::string strata = resolve(root.StringOr("strata", ""));
  const std::string channels = resolve(root.StringOr("channels", ""));
  root.At("run").ForEachElement(
      [&](const JsonNode& step) { m.run.push_back(Step(step.String(), &step)); });
  const auto add = [&](std::string log, std::string map, std::string hole_strata) {
    Hole h;
    h.log = resolve(log);
    h.channels = map.empty() ? channels : resolve(map);
    h.strata = hole_strata.empty() ? strata : resolve(hole_strata);
    h.id = fs::path(h.log).stem().string();
    m.holes.push_back(h);
  };
  if (const auto holes = root.Find("holes")) {
    holes->ForEachElement([&](const JsonNode& hole) {
      hole.ExpectOnlyKeys({"log", "channels", "strata"});
      add(hole.At("log").String(), hole.StringOr("channels", ""), hole.StringOr("strata", ""));
    });
  }
  if (const auto csv = root.Find("holes_csv")) {
    // One hole a line: log[,channels[,strata]] after a header line.
    const std::string csv_path = resolve(csv->String());
    std::ifstream in(csv_path);
    if (!in) csv->Fail("expected a readable CSV of holes, " + csv_path);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
      cells.resize(3);
      add(cells[0], cells[1], cells[2]);
    }
  }
  if (m.holes.empty()) root.Fail("expected holes (\"holes\" or \"holes_csv\")");
  for (const Hole& h : m.holes) {
    if (h.strata.empty()) root.Fail("expected a strata file for " + h.log);
  }
  const bool fits = std::find(m.run.begin(), m.run.end(), "fit") != m.run.end();
  const bool validates = std::find(m.run.begin(), m.run.end(), "validate") != m.run.end();
  if ((fits || validates) && m.model.empty()) {
    root.Fail("expected \"model\": fit needs a base, validate a model");
  }
  return m;
}

struct StepResult {
  std::string step;
  std::string status;  // ok, skipped (up to date), failed
  int exit_code = 0;
  double seconds = 0.0;
};

// Runs drillkit itself with `args`, its output into `log_path`; the exit code.
int RunSelf(const std::vector<std::string>& args, const std::string& log_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    std::vector<char*> argv;
    static char self[] = "drillkit";
    argv.push_back(self);
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

bool UpToDate(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code error;
  const auto made = fs::last_write_time(output, error);
  if (error) return false;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const auto changed = fs::last_write_time(input, error);
    if (error || changed > made) return false;
  }
  return true;
}

std::vector<StepResult> RunHole(const Manifest& m, const Hole& h) {
  const fs::path dir = fs::path(m.output_dir) / h.id;
  fs::create_directories(dir);
  const std::string observations = (dir / "observations.csv").string();
  const std::string model = (dir / "model.json").string();
  const std::string validation = (dir / (h.id + ".validation.csv")).string();
  std::vector<std::string> inputs = {h.log, h.channels, h.strata};
  if (h.channels.empty())
    inputs.push_back(fs::path(h.log).replace_extension(".channels.json").string());
  std::vector<StepResult> results;
  for (const std::string& step : m.run) {
    std::vector<std::string> args = {step};
    std::string output;
    std::vector<std::string> needs = inputs;
    if (step == "observe") {
      args.insert(args.end(), {h.log, "--strata", h.strata, "-o", observations});
      output = observations;
    } else if (step == "fit") {
      args.insert(args.end(), {h.log, "--strata", h.strata, "--base", m.model, "-o", model});
      output = model;
      needs.push_back(m.model);
    } else {
      const bool fitted = std::find(m.run.begin(), m.run.end(), "fit") != m.run.end();
      const std::string used = fitted ? model : m.model;
      args.insert(args.end(),
                  {"--model", used, h.log, "--strata", h.strata, "--output-dir", dir.string()});
      output = validation;
      needs.push_back(used);
    }
    if (!h.channels.empty()) args.insert(args.end(), {"--channels", h.channels});
    StepResult r{step, "ok", 0, 0.0};
    if (UpToDate(output, needs)) {
      r.status = "skipped";
    } else {
      const auto start = std::chrono::steady_clock::now();
      r.exit_code = RunSelf(args, (dir / (step + ".log")).string());
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (r.exit_code != 0) r.status = "failed";
    }
    results.push_back(r);
    if (r.status == "failed") break;  // later steps need this one's output
  }
  return results;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      const int index = std::stoi(text.substr(0, slash));
      const int count = std::stoi(text.substr(slash + 1));
      if (count >= 1 && index >= 0 && index < count) return {index, count};
    }
  } catch (const std::exception&) {
  }
  throw InputError("--shard", text, "expected I/N with 0 <= I < N");
}

void RunBatch(const BatchOptions& o) {
  const Manifest m = ReadManifest(o.manifest_path, o);
  const auto [index, count] = o.shard.empty() ? std::pair<int, int>{0, 1} : ParseShard(o.shard);
  std::vector<const Hole*> mine;
  for (std::size_t i = 0; i < m.holes.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(count)) == index) mine.push_back(&m.holes[i]);
  }
  const unsigned jobs = o.jobs > 0 ? static_cast<unsigned>(o.jobs)
                                   : std::max(1u, std::thread::hardware_concurrency());
  const bool terminal = isatty(2);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0}, failed{0};
  std::mutex print;
  const auto work = [&] {
    for (std::size_t i; (i = next++) < mine.size();) {
      const Hole& h = *mine[i];
      const std::vector<StepResult> results = RunHole(m, h);
      const std::lock_guard<std::mutex> lock(print);
      bool ok = true;
      for (const StepResult& r : results) {
        ok = ok && r.status != "failed";
        nlohmann::json line = {{"hole", h.id},
                               {"log", h.log},
                               {"step", r.step},
                               {"status", r.status},
                               {"seconds", r.seconds}};
        if (r.status == "failed") {
          line["exit_code"] = r.exit_code;
          line["details"] = (fs::path(m.output_dir) / h.id / (r.step + ".log")).string();
        }
        if (!terminal) std::cout << line.dump() << std::endl;
      }
      if (!ok) ++failed;
      ++done;
      if (terminal) {
        const int width = 30;
        const int filled = static_cast<int>(width * done / static_cast<int>(mine.size()));
        std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
                  << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done
                  << "/" << mine.size() << " holes, " << failed << " failed" << std::flush;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<std::size_t>(jobs, std::max<std::size_t>(1, mine.size())); ++t)
    pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (terminal) std::cerr << "\n";
  const nlohmann::json summary = {{"holes", mine.size()},
                                  {"failed", failed.load()},
                                  {"shard", std::to_string(index) + "/" + std::to_string(count)}};
  std::cout << summary.dump() << std::endl;
  if (failed > 0) {
    throw NoResultError(std::to_string(failed.load()) + " of " + std::to_string(mine.size()) +
                        " holes failed; each one's step log is named in its result line");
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
  std::cout << "Wrote " << output << ": " << merged.rows.size() << " observations from "
            << tables.size() << " tables\n";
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

#include "pipeline/batch_manifest.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "acquisition/number_text.h"
#include "core/csv.h"
#include "core/error.h"

namespace drillkit::pipeline {
namespace {

namespace fs = std::filesystem;

// Each hole's output folder: the log's name without extension; where two logs share it,
// the folders that tell them apart are put in front ("bench1_hole7"), and a number after
// any that still collide.
void AssignHoleIds(std::vector<Hole>& holes) {
  std::map<std::string, std::vector<std::size_t>> by_stem;
  for (std::size_t i = 0; i < holes.size(); ++i) {
    by_stem[SafeName(fs::path(holes[i].log).stem().string())].push_back(i);
  }
  for (const auto& [stem, group] : by_stem) {
    if (group.size() == 1) {
      holes[group.front()].id = stem;
      continue;
    }
    std::vector<std::vector<std::string>> folders;
    for (const std::size_t i : group) {
      std::vector<std::string> parts;
      for (const auto& part : fs::absolute(holes[i].log).lexically_normal().parent_path()) {
        parts.push_back(part.string());
      }
      folders.push_back(parts);
    }
    std::size_t common = 0;
    const auto same_at = [&](std::size_t k) {
      for (const auto& f : folders) {
        if (k >= f.size() || f[k] != folders.front()[k]) return false;
      }
      return true;
    };
    while (same_at(common)) ++common;
    for (std::size_t g = 0; g < group.size(); ++g) {
      std::string id;
      for (std::size_t k = common; k < folders[g].size(); ++k) id += folders[g][k] + "_";
      holes[group[g]].id = SafeName(id + stem);
    }
  }
  std::map<std::string, int> seen;
  for (Hole& h : holes) {
    const int n = ++seen[h.id];
    if (n > 1) h.id += "_" + std::to_string(n);
  }
}

}  // namespace

std::string SafeName(const std::string& text) {
  std::string name;
  for (const char c : text) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '.';
    name += plain ? c : '_';
  }
  const auto first = name.find_first_not_of('.');
  return first == std::string::npos ? "hole" : name.substr(first);
}

std::string BatchStep(const std::string& name, const JsonNode* where) {
  if (name == "observe" || name == "fit" || name == "validate" || name == "recognize") return name;
  if (where) where->Fail("expected \"observe\", \"fit\", \"validate\" or \"recognize\"");
  throw InputError("--run", name, "expected observe, fit, validate or recognize, comma separated");
}

Manifest ManifestFromJson(const nlohmann::json& json, const std::string& path) {
  const JsonNode root(json, path);
  root.CheckSchema("batch", 1);
  root.ExpectOnlyKeys({"schema", "description", "output_dir", "run", "model", "strata", "channels",
                       "holes", "holes_csv", "observe_by", "interval_ft"});
  const fs::path base = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& p) {
    return p.empty() || fs::path(p).is_absolute() ? p : (base / p).lexically_normal().string();
  };
  Manifest m;
  m.output_dir = resolve(root.At("output_dir").String());
  m.model = resolve(root.StringOr("model", ""));
  if (const auto by = root.Find("observe_by")) {
    m.observe_by_depth = by->Choice<bool>({{"state", false}, {"depth", true}});
  }
  if (const auto interval = root.Find("interval_ft")) {
    if (!m.observe_by_depth) interval->Fail("expected \"observe_by\": \"depth\" with an interval");
    m.interval_ft = interval->NumberInHalfOpen(0.0, 1e4);
  }
  const std::string strata = resolve(root.StringOr("strata", ""));
  const std::string channels = resolve(root.StringOr("channels", ""));
  root.At("run").ForEachElement(
      [&](const JsonNode& step) { m.run.push_back(BatchStep(step.String(), &step)); });
  const auto add = [&](std::string log, std::string map, std::string hole_strata, Hole h) {
    h.log = resolve(log);
    h.channels = map.empty() ? channels : resolve(map);
    h.strata = hole_strata.empty() ? strata : resolve(hole_strata);
    m.holes.push_back(std::move(h));
  };
  if (const auto holes = root.Find("holes")) {
    holes->ForEachElement([&](const JsonNode& hole) {
      hole.ExpectOnlyKeys({"log", "channels", "strata", "rig", "bit", "bench", "collar_east_ft",
                           "collar_north_ft"});
      Hole h;
      h.rig = hole.StringOr("rig", "");
      h.bit = hole.StringOr("bit", "");
      h.bench = hole.StringOr("bench", "");
      const auto east = hole.Find("collar_east_ft");
      const auto north = hole.Find("collar_north_ft");
      if (east.has_value() != north.has_value()) {
        hole.Fail("expected collar_east_ft and collar_north_ft together");
      }
      if (east) {
        h.collar_east_ft = east->Number();
        h.collar_north_ft = north->Number();
      }
      add(hole.At("log").String(), hole.StringOr("channels", ""), hole.StringOr("strata", ""),
          std::move(h));
    });
  }
  if (const auto csv = root.Find("holes_csv")) {
    // One hole a record, log[,channels[,strata[,rig[,bit[,bench[,east,north]]]]]], after a
    // header record.
    const std::string csv_path = resolve(csv->String());
    std::ifstream in(csv_path, std::ios::binary);
    if (!in) csv->Fail("expected a readable CSV of holes, " + csv_path);
    CsvReader reader(in, csv_path);
    std::vector<std::string> cells;
    reader.Next(cells);
    while (reader.Next(cells)) {
      if (cells.size() == 1 && cells[0].empty()) continue;
      const std::string line = "line " + std::to_string(reader.line());
      if (cells.size() > 8 || cells.size() == 7) {
        throw InputError(csv_path, line,
                         "expected log[,channels[,strata[,rig[,bit[,bench[,collar_east_ft,"
                         "collar_north_ft]]]]]], got " +
                             std::to_string(cells.size()) + " cells");
      }
      cells.resize(8);
      Hole h;
      h.rig = cells[3];
      h.bit = cells[4];
      h.bench = cells[5];
      if (!cells[6].empty() || !cells[7].empty()) {
        const auto east = acquisition::ParseDecimal(acquisition::TrimCell(cells[6]), false);
        const auto north = acquisition::ParseDecimal(acquisition::TrimCell(cells[7]), false);
        if (!east || !north) {
          throw InputError(csv_path, line,
                           "expected the collar's east and north in ft, two numbers, got \"" +
                               cells[6] + "\" and \"" + cells[7] + "\"");
        }
        h.collar_east_ft = east;
        h.collar_north_ft = north;
      }
      add(cells[0], cells[1], cells[2], std::move(h));
    }
  }
  if (m.holes.empty()) root.Fail("expected holes (\"holes\" or \"holes_csv\")");
  if (m.run.empty()) {
    root.At("run").Fail("expected at least one step: observe, fit, validate or recognize");
  }
  for (std::size_t i = 0; i < m.run.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (m.run[i] == m.run[j]) {
        root.At("run").Fail("expected each step once, got \"" + m.run[i] + "\" as step " +
                            std::to_string(j + 1) + " and step " + std::to_string(i + 1));
      }
    }
  }
  AssignHoleIds(m.holes);
  for (const Hole& h : m.holes) {
    if (h.strata.empty()) root.Fail("expected a strata file for " + h.log);
  }
  const bool fits = std::find(m.run.begin(), m.run.end(), "fit") != m.run.end();
  const bool validates = std::find(m.run.begin(), m.run.end(), "validate") != m.run.end();
  const bool recognizes = std::find(m.run.begin(), m.run.end(), "recognize") != m.run.end();
  if ((fits || validates || recognizes) && m.model.empty()) {
    root.Fail("expected \"model\": fit needs a base, validate a model, recognize the laws");
  }
  return m;
}

}  // namespace drillkit::pipeline

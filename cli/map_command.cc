#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "acquisition/channel_map.h"
#include "acquisition/survey.h"
#include "cli/commands.h"
#include "cli/table.h"
#include "core/error.h"
#include "core/standard_io.h"

namespace drillkit::cli {
namespace {

struct DraftOptions {
  std::string recording_path;
  std::string output_path;
  bool force = false;
};

void RunDraft(const DraftOptions& o) {
  if (!std::filesystem::exists(o.recording_path)) {
    throw InputError(o.recording_path, "", "no such file");
  }
  const std::string output =
      o.output_path.empty() ? acquisition::SidecarMapPath(o.recording_path) : o.output_path;
  if (output != "-" && !o.force && std::filesystem::exists(output)) {
    throw InputError(output, "",
                     "expected a new file: a channel map is already there (pass -o NAME for "
                     "another, or --force to replace it)");
  }
  const acquisition::FileSurvey survey = acquisition::SurveyRecording(o.recording_path);
  const acquisition::ChannelMap map = acquisition::DraftChannelMap(survey);
  acquisition::WriteChannelMap(output, map);  // "-": standard output, this report to standard error
  TextTable table({"column", "quantity", "unit", "why"});
  int mapped = 0;
  for (const acquisition::ChannelSpec& c : map.channels) {
    const bool used = c.quantity != acquisition::Quantity::kUnused;
    mapped += used ? 1 : 0;
    table.AddRow({c.column ? *c.column : "channel " + std::to_string(*c.index),
                  used ? std::string(acquisition::QuantityName(c.quantity)) : "-",
                  used ? c.unit : "-", c.comment});
  }
  table.Print(std::cout);
  for (const std::string& note : survey.notes) std::cout << "note: " << note << "\n";
  std::cout << "Wrote " << DisplayPath(output) << ": " << mapped << " of " << survey.columns.size()
            << (survey.kind == acquisition::FileSurvey::Kind::kSound ? " channels"
                                                                     : " columns besides the index")
            << " mapped, indexed by \"" << survey.index_name
            << "\". It is a draft: check every entry, then read the log with --channels "
            << (IsStandardStream(output) ? "MAP" : output) << "\n";
}

}  // namespace

void AddMapCommands(CLI::App& app) {
  CLI::App* map = app.add_subcommand("map", "Channel map (drillkit.channels/1) files");
  map->require_subcommand(1);
  auto o = std::make_shared<DraftOptions>();
  CLI::App* draft = map->add_subcommand(
      "draft",
      "Draft a channel map from a log's own columns, units and names, each entry saying why");
  draft->add_option("FILE", o->recording_path, "Log (text export, LAS or sound file)")->required();
  draft->add_option("-o,--output", o->output_path,
                    "Map to write; default NAME.channels.json beside FILE; - for standard output");
  draft->add_flag("--force", o->force, "Replace a map already at the output path");
  draft->callback([o] { RunDraft(*o); });
}

}  // namespace drillkit::cli

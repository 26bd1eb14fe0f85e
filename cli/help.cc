// The text every --help ends with (an example and the exit codes), and the shell completion
// and manual page generated from the same application, so they cannot drift from it.
#include "cli/help.h"

#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "core/atomic_file.h"
#include "core/number_format.h"
#include "core/version.h"

namespace drillkit::cli {
namespace {

constexpr const char* kExitCodes =
    "Exit codes: 0 success; 1 internal error (a bug to report); 2 bad usage or bad input (one "
    "line naming the file, the place and what was expected); 3 ran but produced no result.";

// One example per command path, on the shipped samples where it can be.
const std::map<std::string, std::string>& Examples() {
  static const std::map<std::string, std::string> examples = {
      {"model check", "drillkit model check samples/models/delta-mine-1990.json"},
      {"strata check", "drillkit strata check samples/strata/chapter8-five-layers.json"},
      {"simulate",
       "drillkit simulate --model samples/models/delta-mine-1990.json --scenario "
       "samples/scenarios/fig8-3.json -o run.csv --plot run.svg"},
      {"synth",
       "drillkit synth --model samples/models/delta-mine-1990.json --strata "
       "samples/strata/synthetic-test-bench.json --protocol "
       "samples/protocols/feed-steps-five-rocks.json -o hole.flac"},
      {"inspect", "drillkit inspect samples/logs/feed-steps-five-rocks.flac"},
      {"map draft", "drillkit map draft LOG.csv -o LOG.channels.json"},
      {"filter-info", "drillkit filter-info --preset depth"},
      {"derive",
       "drillkit derive samples/logs/feed-steps-five-rocks.flac --model "
       "samples/models/delta-mine-1990.json -o series.csv"},
      {"observe",
       "drillkit observe samples/logs/feed-steps-five-rocks.flac --strata "
       "samples/strata/synthetic-test-bench.json --model samples/models/delta-mine-1990.json -o "
       "observations.csv"},
      {"spectrum", "drillkit spectrum samples/logs/actuator-steps.flac --band 10:50 --band 50:200"},
      {"fit",
       "drillkit fit --observations observations.csv --base samples/models/delta-mine-1990.json "
       "-o fitted.json"},
      {"validate",
       "drillkit validate --model fitted.json samples/logs/feed-steps-five-rocks.flac --strata "
       "samples/strata/synthetic-test-bench.json --output-dir out"},
      {"batch", "drillkit batch fleet.batch.json --jobs 2"},
      {"merge", "drillkit merge out/*/observations.csv -o fleet.csv"},
      {"report",
       "drillkit report --model fitted.json --observations observations.csv -o report.html"},
      {"margins",
       "drillkit margins --model samples/models/delta-mine-1990.json --scenario "
       "samples/scenarios/fig8-3.json --plot margins.svg"},
      {"tune",
       "drillkit tune --model fitted.json --scenarios samples/scenarios/robust --template "
       "samples/scenarios/fig8-3.json -o tuned.json"},
      {"recognize",
       "drillkit recognize hole.flac --model samples/models/delta-mine-1990.json --interval 0.25 "
       "ft -o strata.json --table strata.csv"},
      {"track",
       "drillkit track fleet.batch.json --model fitted.json -o track.json --plot-dir plots"},
      {"completion",
       "drillkit completion bash -o ~/.local/share/bash-completion/completions/drillkit"},
      {"man", "drillkit man > drillkit.1"},
  };
  return examples;
}

std::string PathOf(const CLI::App& command) {
  std::string path;
  for (const CLI::App* at = &command; at->get_parent() != nullptr; at = at->get_parent()) {
    path = at->get_name() + (path.empty() ? "" : " " + path);
  }
  return path;
}

void AddFooters(CLI::App& command) {
  const auto example = Examples().find(PathOf(command));
  std::string footer = example == Examples().end() ? "" : "Example:\n  " + example->second + "\n\n";
  command.footer(footer + kExitCodes);
  for (CLI::App* sub : command.get_subcommands({})) AddFooters(*sub);
}

std::vector<std::string> OptionNames(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  return names;
}

// Each command path with its subcommands and options, for the completion.
void Walk(const CLI::App& command, std::vector<std::pair<std::string, std::string>>& entries) {
  std::vector<std::string> words = OptionNames(command);
  for (const CLI::App* sub : command.get_subcommands({})) words.push_back(sub->get_name());
  entries.emplace_back(PathOf(command), Joined(words, " "));
  for (const CLI::App* sub : command.get_subcommands({})) Walk(*sub, entries);
}

std::string BashCompletion(const CLI::App& app) {
  std::vector<std::pair<std::string, std::string>> entries;
  Walk(app, entries);
  std::ostringstream out;
  out << "# bash completion for drillkit " << kVersion
      << " (generated by drillkit completion bash)\n"
      << "_drillkit() {\n"
      << "  local cur=${COMP_WORDS[COMP_CWORD]} path='' word i\n"
      << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      << "    word=${COMP_WORDS[i]}\n"
      << "    case \"$path${path:+ }$word\" in\n";
  for (const auto& [path, words] : entries) {
    if (!path.empty()) out << "      '" << path << "') path=\"" << path << "\" ;;\n";
  }
  out << "    esac\n"
      << "  done\n"
      << "  local words\n"
      << "  case \"$path\" in\n";
  for (const auto& [path, words] : entries) {
    out << "    '" << path << "') words='" << words << "' ;;\n";
  }
  out << "  esac\n"
      << "  if [[ $cur == -* ]]; then\n"
      << "    mapfile -t COMPREPLY < <(compgen -W \"$words\" -- \"$cur\")\n"
      << "  else\n"
      << "    mapfile -t COMPREPLY < <(compgen -W \"$words\" -- \"$cur\"; compgen -f -- \"$cur\")\n"
      << "  fi\n"
      << "}\n"
      << "complete -o filenames -F _drillkit drillkit\n";
  return out.str();
}

// Text for roff: a leading dot or quote escaped, backslashes doubled, '-' as a hyphen.
std::string Roff(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

void ManCommand(const CLI::App& command, std::ostream& out) {
  if (command.get_parent() != nullptr && command.get_subcommands({}).empty()) {
    out << ".SS " << Roff("drillkit " + PathOf(command)) << "\n"
        << Roff(command.get_description()) << "\n";
    for (const CLI::Option* option : command.get_options()) {
      const std::string name = option->get_name(true, true);
      if (name.empty()) continue;
      out << ".TP\n.B " << Roff(name) << "\n" << Roff(option->get_description()) << "\n";
    }
    const auto example = Examples().find(PathOf(command));
    if (example != Examples().end()) {
      out << ".PP\nExample:\n.PP\n.RS\n" << Roff(example->second) << "\n.RE\n";
    }
  }
  for (const CLI::App* sub : command.get_subcommands({})) ManCommand(*sub, out);
}

std::string ManPage(const CLI::App& app) {
  std::ostringstream out;
  out << ".TH DRILLKIT 1 \"\" \"drillkit " << kVersion << "\" \"User Commands\"\n"
      << ".SH NAME\ndrillkit \\- " << Roff("models of rotary blasthole drills from field data")
      << "\n.SH SYNOPSIS\n.B drillkit\n.I command\n[options]\n"
      << ".SH DESCRIPTION\n"
      << Roff(app.get_description()) << ". Every text input and output may be " << Roff("-")
      << ": standard input or standard output.\n"
      << ".SH COMMANDS\n";
  ManCommand(app, out);
  out << ".SH EXIT STATUS\n" << Roff(kExitCodes) << "\n";
  return out.str();
}

}  // namespace

// Writes `text` to `path` (through the output set, so "-" or nothing is standard output).
void Emit(const std::string& text, const std::string& path) {
  if (path.empty()) {
    std::cout << text;
    return;
  }
  WriteFileAtomically(path, [&](std::ostream& out) { out << text; });
}

void AddHelpCommands(CLI::App& app) {
  struct Options {
    std::string shell;
    std::string output_path;
  };
  auto o = std::make_shared<Options>();
  CLI::App* completion = app.add_subcommand(
      "completion", "Print the shell completion script (bash, or zsh through bashcompinit)");
  completion->add_option("SHELL", o->shell, "bash or zsh")
      ->required()
      ->check(CLI::IsMember({"bash", "zsh"}));
  completion->add_option("-o,--output", o->output_path, "File to write; default standard output");
  completion->callback([&app, o] {
    Emit((o->shell == "zsh" ? "autoload -U +X bashcompinit && bashcompinit\n" : "") +
             BashCompletion(app),
         o->output_path);
  });
  CLI::App* man =
      app.add_subcommand("man", "Print the manual page (roff), as cmake --install installs it");
  man->add_option("-o,--output", o->output_path, "File to write; default standard output");
  man->callback([&app, o] { Emit(ManPage(app), o->output_path); });
  AddFooters(app);
}

}  // namespace drillkit::cli

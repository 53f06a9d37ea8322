// The command registry of the `smart-trocar` executable, git-style: `smart-trocar <command> [args]`, and
// for `bench` and `eval` a second word naming what to run (`smart-trocar bench trocar`).
// A command file in server/commands/ registers itself with a file-scope RegisterCommand; nothing else
// needs an edit to add a command.
// Thread-safety: registration happens during static initialisation, before main; afterwards the registry
// is only read.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace st::cli {

// A command's entry point: its arguments after the command word(s); returns the process exit code.
// It throws UsageError (exit 2) for bad arguments and any std::exception (exit 1) for bad input; main
// prints either as one line on stderr.
using CommandFn = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  std::string group;    // "" for a top-level command, else "bench" or "eval"
  std::string name;     // the word after the group
  std::string summary;  // one line for the listing
  CommandFn run;
};

class Registry {
 public:
  static Registry& instance();
  void add(Command command);  // throws std::logic_error on a duplicate name
  const Command* find(const std::string& group, const std::string& name) const;
  // Commands of one group in name order.
  std::vector<const Command*> list(const std::string& group) const;
  // Names of the groups that have commands ("bench", "cohort", "eval"), in order.
  std::vector<std::string> groups() const;

 private:
  std::map<std::pair<std::string, std::string>, Command> commands_;
};

struct RegisterCommand {
  RegisterCommand(std::string group, std::string name, std::string summary, CommandFn run) {
    Registry::instance().add({std::move(group), std::move(name), std::move(summary), std::move(run)});
  }
};

}  // namespace st::cli

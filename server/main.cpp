// smart-trocar: one executable, git-style commands (DESIGN.md, "Command line").
#include <iostream>
#include <opencv2/core/utils/logger.hpp>
#include <string>
#include <vector>

#include "server/cli/args.h"
#include "server/cli/registry.h"

namespace {

using st::cli::Registry;

void print_listing(const std::string& group) {
  const auto commands = Registry::instance().list(group);
  if (group.empty()) {
    std::cout << "usage: smart-trocar <command> [options]   (smart-trocar <command> --help for details)\n\n"
                 "Operating-room awareness from trocar cameras.\n\ncommands:\n";
  } else {
    std::cout << "usage: smart-trocar " << group << " <name> [options]\n\n" << group << " names:\n";
  }
  for (const auto* c : commands) {
    std::string left = "  " + c->name;
    std::cout << left << std::string(left.size() < 14 ? 14 - left.size() : 1, ' ') << c->summary << "\n";
  }
  if (!group.empty()) return;
  for (const auto& g : Registry::instance().groups()) {
    std::string names;
    for (const auto* c : Registry::instance().list(g)) names += (names.empty() ? "" : ", ") + c->name;
    std::string left = "  " + g;
    std::cout << left << std::string(left.size() < 14 ? 14 - left.size() : 1, ' ') << g << " NAME: " << names << "\n";
  }
}

// Runs one command, mapping its failures to one line on stderr and an exit code.
int run(const std::string& label, const st::cli::Command& command, const std::vector<std::string>& args) {
  try {
    return command.run(args);
  } catch (const st::cli::HelpShown&) {
    return 0;
  } catch (const st::cli::UsageError& e) {
    std::cerr << "smart-trocar " << label << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "smart-trocar " << label << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // OpenCV's own warnings (an unreadable file, say) would break the one-line error contract; the
  // commands report such failures themselves.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_listing("");
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "smart-trocar 0.1.0\n";
    return 0;
  }
  const std::string word = args[0];
  args.erase(args.begin());
  // Groups: a command with sub-commands registered under its name ("bench trocar", "eval jigsaws").
  if (!Registry::instance().list(word).empty()) {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      print_listing(word);
      return args.empty() ? 2 : 0;
    }
    const std::string name = args[0];
    args.erase(args.begin());
    const auto* command = Registry::instance().find(word, name);
    if (!command) {
      std::cerr << "smart-trocar " << word << ": unknown name '" << name << "' (see smart-trocar " << word
                << " --help)\n";
      return 2;
    }
    return run(word + " " + name, *command, args);
  }
  const auto* command = Registry::instance().find("", word);
  if (!command) {
    std::cerr << "smart-trocar: unknown command '" << word << "' (see smart-trocar --help)\n";
    return 2;
  }
  return run(word, *command, args);
}

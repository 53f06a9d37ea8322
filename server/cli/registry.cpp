#include "server/cli/registry.h"

#include <stdexcept>

namespace st::cli {

Registry& Registry::instance() {
  static Registry registry;
  return registry;
}

void Registry::add(Command command) {
  auto key = std::make_pair(command.group, command.name);
  if (commands_.count(key)) throw std::logic_error("command registered twice: " + command.group + " " + command.name);
  commands_.emplace(std::move(key), std::move(command));
}

const Command* Registry::find(const std::string& group, const std::string& name) const {
  auto it = commands_.find({group, name});
  return it == commands_.end() ? nullptr : &it->second;
}

std::vector<const Command*> Registry::list(const std::string& group) const {
  std::vector<const Command*> out;
  for (const auto& [key, command] : commands_)
    if (key.first == group) out.push_back(&command);
  return out;
}

std::vector<std::string> Registry::groups() const {
  std::vector<std::string> out;
  for (const auto& [key, command] : commands_)
    if (!key.first.empty() && (out.empty() || out.back() != key.first)) out.push_back(key.first);
  return out;
}

}  // namespace st::cli

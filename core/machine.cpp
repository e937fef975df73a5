#include "core/machine.hpp"

#include <fstream>
#include <string>

namespace hvi {

std::string cpu_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name, family, model;
  auto value = [](const std::string& l) {
    const auto colon = l.find(':');
    std::string v = colon == std::string::npos ? "" : l.substr(colon + 1);
    const auto first = v.find_first_not_of(" \t");
    return first == std::string::npos ? std::string() : v.substr(first);
  };
  while (std::getline(in, line)) {
    if (line.empty()) break;  // the first processor's block ends here
    const std::string key = line.substr(0, line.find(':'));
    if (key.rfind("model name", 0) == 0)
      name = value(line);
    else if (key.rfind("cpu family", 0) == 0)
      family = value(line);
    else if (key.rfind("model", 0) == 0 && key.find("name") == std::string::npos)
      model = value(line);
  }
  if (name.empty()) return "unknown";
  if (family.empty() || model.empty()) return name;
  return name + " (family " + family + ", model " + model + ")";
}

}  // namespace hvi

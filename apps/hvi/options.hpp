#pragma once
// Small parsers for command-line values shared by the subcommands.
#include <string>
#include <utility>
#include <vector>

namespace hvi::app {

// A finite number, else InputError naming the option.
double parse_number(const std::string& text, const std::string& option);
// "a,b" -> (a, b); finite numbers, else InputError naming the option.
std::pair<double, double> parse_pair(const std::string& text, const std::string& option);
// "a,b,c,d" -> 4 numbers, likewise.
std::vector<double> parse_list(const std::string& text, const std::string& option,
                               std::size_t count);
// A file-name-safe form of an id.
std::string file_stem(const std::string& id);

}  // namespace hvi::app

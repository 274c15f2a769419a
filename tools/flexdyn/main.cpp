// flexdyn: one executable, sub-commands (DESIGN.md "CLI").
#include "Command.hpp"

#include <exception>
#include <iostream>
#include <new>

namespace {

void printHelp() {
  std::cout << "flexdyn " FLEXDYN_VERSION
               " - structural dynamics of spacecraft with flexible appendages\n\n"
               "usage: flexdyn <command> [options]     flexdyn <command> --help\n\ncommands:\n";
  for (const auto& c : flexdyn::cli::commands())
    std::cout << "  " << c.name << std::string(14 - c.name.size(), ' ') << c.purpose << '\n';
}

} // namespace

int main(int argc, char** argv) {
  using namespace flexdyn::cli;
  if (argc < 2) {
    printHelp();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printHelp();
    return 0;
  }
  if (name == "--version") {
    std::cout << "flexdyn " FLEXDYN_VERSION "\n";
    return 0;
  }
  for (const auto& c : commands()) {
    if (c.name != name) continue;
    try {
      return c.run(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const UsageError& e) {
      std::cerr << "flexdyn " << name << ": error: " << e.message << "\n(see flexdyn " << name
                << " --help)\n";
      return 2;
    } catch (const std::bad_alloc&) {
      std::cerr << "flexdyn: error: out of memory (fewer modes or outputs, or a longer output "
                   "interval?)\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "flexdyn: error: " << e.what() << '\n';
      return 1;
    }
  }
  std::cerr << "flexdyn: error: unknown command '" << name << "' (see flexdyn --help)\n";
  return 2;
}

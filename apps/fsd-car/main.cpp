// fsd-car: runs the stack on the car. Until AutonomousSystem exists it only checks a
// configuration file and prints the documented defaults.
#include <cstdio>
#include <iostream>
#include <string>

#include "config.hpp"
#include "fsd/can/dbc.hpp"

namespace {

constexpr const char* kUsage =
    "usage: fsd-car --check-config FILE     load FILE (and its DBC), print a summary\n"
    "       fsd-car --print-default-config  the defaults as a documented YAML file\n";

int check_config(const std::string& file) {
  auto config = fsd::car::load_config(file);
  if (!config) {
    std::cerr << config.error().message() << "\n";
    return 2;
  }
  // The DBC is part of a working configuration: a broken one is reported here, not on the grid.
  fsd::can::TextError where;
  auto dbc = fsd::can::read_dbc_file(config->can.dbc, &where);
  if (!dbc) {
    std::cerr << file << ": can.dbc: " << dbc.error().message() << "\n";
    return 2;
  }
  std::cout << file << ": ok\n" << fsd::car::summary(*config);
  std::cout << "dbc: " << dbc->messages.size() << " messages\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "--check-config" && argc == 3) return check_config(argv[2]);
  if (cmd == "--print-default-config" && argc == 2) {
    std::cout << fsd::car::default_config_yaml();
    return 0;
  }
  std::cerr << kUsage;
  return 64;
}

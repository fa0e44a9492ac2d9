// SPDX-License-Identifier: MIT
#include "race_reference.hpp"

#include <iostream>

namespace fsd::app {

RaceReference race_reference(const sim::Scenario& sc, const VehicleParams& car) {
  RaceReference ref;
  ref.applies = sc.discipline == sim::Discipline::trackdrive || sc.discipline == sim::Discipline::autocross;
  if (!ref.applies) return ref;
  auto lines = planning::reference_lines(sc.path->points(), sc.track.positions(ConeColor::blue),
                                         sc.track.positions(ConeColor::yellow), car);
  if (!lines) {
    std::cerr << "fsd-sim: warning: no minimum-time reference (min_time_lap_s is null): " << lines.error().message()
              << "\n";
    return ref;
  }
  ref.lines = std::move(*lines);
  return ref;
}

}  // namespace fsd::app

#include <iostream>

#include "model/model_file.h"

// Prints the Sandy Shale penetration-rate exponent of the model file named on the command
// line, using only the installed headers and libraries.
int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto model = drillkit::model::ReadModelFile(argv[1]);
  std::cout << model.RockById("sandy_shale").penetration_rate.x << '\n';
  return 0;
}

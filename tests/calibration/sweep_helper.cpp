// Test helper: runs the sweep of sweep_test_model.h; the sweep test kills it with SIGKILL midway.
// usage: calibration_sweep_helper DIR JOBS DELAY_MS RUNS
#include <cstdlib>
#include <iostream>

#include "tests/calibration/sweep_test_model.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: calibration_sweep_helper DIR JOBS DELAY_MS RUNS\n";
    return 2;
  }
  straw::calibration::SweepOptions o;
  o.dir = argv[1];
  o.jobs = std::atoi(argv[2]);
  o.progress = false;
  try {
    const auto out = straw::calibration::run_sweep(sweep_test::runs(std::atoi(argv[4])),
                                                   sweep_test::model(o.dir + "/executions.log", std::atoi(argv[3])), o);
    std::cout << "executed " << out.executed << " reused " << out.reused << "\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}

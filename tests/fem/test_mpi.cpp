// 1 and 2 MPI ranks give the same slopes (to 1e-8 relative): `straw fem` run under
// `mpirun --allow-run-as-root -np 2`, with the direct and with the CG + AMG solver.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {
nlohmann::json run(const std::string& launcher, const std::string& case_file,
                   const std::string& out) {
  const std::string cmd = launcher + " " + STRAW_BINARY + " fem " + std::string(STRAW_SOURCE_DIR) +
                          "/cases/verification/" + case_file + " --out " + out + " > " + out +
                          ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out + "/summary.json");
  EXPECT_TRUE(in.good()) << out;
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(TubeMpi, TwoRanksGiveTheSlopesOfOne) {
  for (const std::string& c : {"fe_mpi_direct.toml", "fe_mpi_cg_amg.toml"}) {
    const nlohmann::json one = run("", c, "mpi1_" + c);
    const nlohmann::json two = run("mpirun --allow-run-as-root --oversubscribe -np 2", c, "mpi2_" + c);
    ASSERT_EQ(two["mpi_ranks"], 2);
    for (const char* key : {"slope_beam_N_per_mm", "slope_load_N_per_mm"}) {
      const double a = one[key], b = two[key];
      EXPECT_NEAR(b / a, 1.0, 1e-8) << c << " " << key;
    }
    EXPECT_EQ(one["dofs"], two["dofs"]);
  }
}

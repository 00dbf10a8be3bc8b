// `softgrain sweep` as a user meets it: a grid of runs in parallel processes,
// a run that blows up is reported in its row and the others finish; bad
// input stops before anything runs, with one line and no output directory.
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {
namespace fs = std::filesystem;

std::string tmp(const std::string& name) { return sg::test::temp_file("softgrain_sweep_cli", name); }

std::string write(const std::string& name, const std::string& body) {
  std::ofstream(tmp(name)) << body;
  return tmp(name);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SweepCli, AFailedRunIsReportedAndTheOthersFinish) {
  write("tiny.toml",
        "[run]\nmax_time = 0.6\n[box]\nwidth = 0.2\nheight = 0.3\n[grains]\ncount = 6\ndiameter = 0.04\n"
        "[equilibrium]\nkinetic_ratio = 1e-3\nunbalanced_ratio = 0.05\n");
  // A penetration bound of 1e-7 d stops the second run at its first contact.
  const std::string cfg = write("fail.toml",
                                "[sweep]\nbase = \"tiny.toml\"\nseeds = [1]\njobs = 2\n[grid]\n"
                                "\"safety.max_depth_fraction\" = [0.05, 1e-7]\n");
  const std::string out = tmp("fail_out");
  fs::remove_all(out);
  const sg::test::CliResult r = sg::test::run_cli("sweep " + cfg + " -o " + out + " -q --plot");
  EXPECT_EQ(r.code, 6) << r.out;
  EXPECT_GT(fs::file_size(out + "/void_ratio.png"), 1000u);  // the figure of sweep.csv
  EXPECT_NE(r.out.find("2 runs, 1 in equilibrium, 1 failed"), std::string::npos) << r.out;
  const std::string runs = slurp(out + "/runs.csv");
  EXPECT_NE(runs.find("max_depth_fraction0.05_seed1,0.05,1,ok,1,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("max_depth_fraction1e-07_seed1,1e-07,1,failed,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("penetration"), std::string::npos) << runs;  // the reason, from the run's log
  EXPECT_TRUE(fs::exists(out + "/runs/max_depth_fraction0.05_seed1/deposit/final.h5"));
  EXPECT_TRUE(fs::exists(out + "/sweep.csv"));
  EXPECT_NE(slurp(out + "/summary.json").find("\"failed\": 1"), std::string::npos);
}

TEST(SweepCli, BadGridKeyStopsBeforeAnyRun) {
  write("tiny2.toml", "[grains]\ncount = 6\n[box]\nwidth = 0.2\nheight = 0.3\n");
  const std::string cfg = write("typo.toml", "[sweep]\nbase = \"tiny2.toml\"\n[grid]\n\"contact.muu\" = [0, 1]\n");
  const std::string out = tmp("typo_out");
  fs::remove_all(out);
  const sg::test::CliResult r = sg::test::run_cli("sweep " + cfg + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "error: " + cfg + ":4: grid.contact.muu: " + tmp("tiny2.toml") + ": contact.muu: unknown key\n");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

namespace {
// Issue 8: `mpirun -np 2 softgrain sweep` gives the same summary CSV as the
// local sweep, and a run that fails on one rank is reported while the
// others finish.
TEST(SweepCli, MpiSweepOfFourRunsMatchesTheLocalSweep) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed (openmpi-bin)";
  write("tiny3.toml",
        "[run]\nmax_time = 0.6\n[box]\nwidth = 0.2\nheight = 0.3\n[grains]\ncount = 6\ndiameter = 0.04\n"
        "[equilibrium]\nkinetic_ratio = 1e-3\nunbalanced_ratio = 0.05\n");
  const std::string cfg = write("mpi.toml",
                                "[sweep]\nbase = \"tiny3.toml\"\nseeds = [1, 2]\n[grid]\n"
                                "\"safety.max_depth_fraction\" = [0.05, 1e-7]\n");
  const std::string local = tmp("mpi_local"), farm = tmp("mpi_farm");
  fs::remove_all(local);
  fs::remove_all(farm);
  const sg::test::CliResult a = sg::test::run_cli("sweep " + cfg + " -o " + local + " -q");
  EXPECT_EQ(a.code, 6) << a.out;  // two runs stop at their penetration bound
  // detect_leaks=0: Open MPI keeps ~120 kB from MPI_Init to exit, which
  // LeakSanitizer reports as leaks in libmpi (asan preset); no effect otherwise.
  const std::string mpirun =
      "ASAN_OPTIONS=detect_leaks=0 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader "
      "mpirun -np 2 --oversubscribe ";
  const std::string cmd = mpirun + SOFTGRAIN_BINARY + " sweep " + cfg + " -o " + farm + " -q > " + tmp("mpi.log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = slurp(tmp("mpi.log"));
  if (log.find("built without MPI") != std::string::npos) GTEST_SKIP() << "softgrain built without MPI";
  EXPECT_EQ(WEXITSTATUS(status), 6) << log;
  EXPECT_NE(log.find("4 runs, 2 in equilibrium, 2 failed"), std::string::npos) << log;
  const std::string csv = slurp(local + "/sweep.csv");
  EXPECT_FALSE(csv.empty());
  EXPECT_EQ(slurp(farm + "/sweep.csv"), csv);
  EXPECT_NE(slurp(farm + "/runs.csv").find("max_depth_fraction1e-07_seed2,1e-07,2,failed,"), std::string::npos);
}
}  // namespace

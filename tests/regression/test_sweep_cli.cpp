// `softgrain sweep` as a user meets it: a grid of runs in parallel processes,
// a run that blows up is reported in its row and the others finish; bad
// input stops before anything runs, with one line and no output directory.
#include "support/cli.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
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

namespace {
// As if the run had been killed after its older checkpoint: its newest one
// (of the two kept) goes; step_<12 digits>.h5, so the larger name is newer.
void cut_newest_checkpoint(const std::string& run_dir) {
  std::vector<fs::path> cps;
  for (const auto& e : fs::directory_iterator(run_dir + "/checkpoints")) cps.push_back(e.path());
  ASSERT_EQ(cps.size(), 2u) << run_dir;  // the newest two are kept: the end and one before it
  fs::remove(std::max(cps[0], cps[1]));
}

std::set<std::string> checkpoint_names(const std::string& run) {
  std::set<std::string> n;
  for (const auto& e : fs::directory_iterator(run + "/deposit/checkpoints")) n.insert(e.path().filename().string());
  return n;
}

// A sweep stopped partway is continued with `--resume` (docs/sweep.md,
// "Resuming"). The stopped state is made by hand from a straight sweep: one
// deposition and the other's oedometer lose their end (metrics, status, the
// final files and the newest checkpoint: as if killed after an older
// checkpoint), and the first one's oedometer never ran. The resumed sweep
// keeps the finished deposition untouched, continues the two cut runs from
// their checkpoints (not afresh: their logs would say so) and runs the
// missing oedometer; sweep.csv (no wall times) and the continued run's
// final.h5 equal the straight sweep's, since a resume continues bit for bit
// (docs/checkpoints.md).
TEST(SweepCli, ResumeKeepsFinishedRunsAndContinuesTheOthers) {
  const std::string base_text =
      "[run]\nmax_time = 0.6\ncheckpoint_interval = 0.05\n[box]\nwidth = 0.2\nheight = 0.3\n"
      "[grains]\ncount = 6\ndiameter = 0.04\n[equilibrium]\nkinetic_ratio = 1e-3\nunbalanced_ratio = 0.05\n";
  write("tiny4.toml", base_text);
  write("tiny4_oedo.toml",
        "[stop]\ne_min = 0.1\ne_max = 0.9\nrelative_density = 0.99\nmax_stress = 2000.0\n"
        "[record]\ncheckpoint_interval = 0.01\n");
  const std::string cfg = write("resume.toml",
                                "[sweep]\nbase = \"tiny4.toml\"\nseeds = [1]\njobs = 2\n[grid]\n"
                                "\"contact.mu\" = [0.1, 0.5]\n[oedometer]\nconfig = \"tiny4_oedo.toml\"\n");
  const std::string straight = tmp("resume_straight"), stopped = tmp("resume_stopped");
  fs::remove_all(straight);
  fs::remove_all(stopped);
  const sg::test::CliResult a = sg::test::run_cli("sweep " + cfg + " -o " + straight + " -q");
  ASSERT_EQ(a.code, 0) << a.out;
  fs::copy(straight, stopped, fs::copy_options::recursive);
  const std::string cut = stopped + "/runs/mu0.1_seed1", kept = stopped + "/runs/mu0.5_seed1";
  for (const char* f : {"/deposit_metrics.toml", "/deposit.status", "/deposit/final.h5", "/deposit/summary.json"})
    fs::remove(cut + f);
  cut_newest_checkpoint(cut + "/deposit");
  for (const char* f : {"/oedometer_metrics.toml", "/oedometer.status"}) fs::remove(cut + f), fs::remove(kept + f);
  fs::remove_all(cut + "/oedometer");
  for (const char* f : {"/snapshots/t2.h5", "/summary.json"}) fs::remove(kept + "/oedometer" + f);
  cut_newest_checkpoint(kept + "/oedometer");
  for (const char* f : {"/runs.csv", "/sweep.csv", "/summary.json"}) fs::remove(stopped + f);
  const auto kept_time = fs::last_write_time(kept + "/deposit/final.h5");

  const sg::test::CliResult b = sg::test::run_cli("sweep " + cfg + " -o " + stopped + " --resume");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("resuming the depositions: 1 of 2 finished before (kept), 1 continue from a checkpoint"),
            std::string::npos)
      << b.out;
  EXPECT_NE(b.out.find("resuming the oedometers: 0 of 2 finished before (kept), 1 continue from a checkpoint"),
            std::string::npos)
      << b.out;
  EXPECT_EQ(slurp(cut + "/deposit.log").find("cannot continue"), std::string::npos);
  EXPECT_EQ(slurp(kept + "/oedometer.log").find("cannot continue"), std::string::npos);
  EXPECT_EQ(slurp(stopped + "/sweep.csv"), slurp(straight + "/sweep.csv"));
  EXPECT_EQ(slurp(cut + "/deposit/final.h5"), slurp(straight + "/runs/mu0.1_seed1/deposit/final.h5"));
  // The continued run saves no second checkpoint of the step it resumed from.
  EXPECT_EQ(checkpoint_names(cut), checkpoint_names(straight + "/runs/mu0.1_seed1"));
  EXPECT_EQ(fs::last_write_time(kept + "/deposit/final.h5"), kept_time);  // not run again
  EXPECT_TRUE(fs::exists(kept + "/oedometer/summary.json"));
  EXPECT_TRUE(fs::exists(cut + "/oedometer/summary.json"));

  // The same sweep file by another path resumes (all kept); another sweep does not.
  const std::string same = fs::path(cfg).parent_path().string() + "/./resume.toml";
  EXPECT_EQ(sg::test::run_cli("sweep " + same + " -o " + stopped + " --resume -q").code, 0);
  std::string more = slurp(cfg);
  more.replace(more.find("seeds = [1]"), 11, "seeds = [1, 2]");
  const std::string other = write("resume2.toml", more);
  const sg::test::CliResult c = sg::test::run_cli("sweep " + other + " -o " + stopped + " --resume");
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.out.find("error: " + stopped + "/sweep.toml"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("('seeds = [1]' there, 'seeds = [1, 2]' now): only the sweep that made this directory"),
            std::string::npos)
      << c.out;
  write("tiny4.toml", base_text + "[contact]\nkn = 2e8\n");  // the base edited after the runs
  const sg::test::CliResult d = sg::test::run_cli("sweep " + cfg + " -o " + stopped + " --resume");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.out.find("was its base config edited?"), std::string::npos) << d.out;
  EXPECT_EQ(sg::test::run_cli("sweep " + cfg + " -o " + stopped + " --resume --force").code, 2);
  EXPECT_EQ(sg::test::run_cli("sweep " + cfg + " -o " + tmp("resume_none") + " --resume").code, 2);
  EXPECT_FALSE(fs::exists(tmp("resume_none")));
}
}  // namespace

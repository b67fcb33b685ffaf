// End-to-end tests of the `heliotrope` command: the output shapes users rely on, and exit
// status 2 with one line on stderr for every usage error or bad input.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/heliotrope/test/cli_run.h"
#include "heliotrope/estimation/paper_estimator.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/study/paper_figures.h"

namespace {

using namespace heliotrope::cli_test;
namespace study = heliotrope::study;

// One mention (the shared check takes a list).
void ExpectUsageError(const std::string& args, const std::string& mention) {
  heliotrope::cli_test::ExpectUsageError(args, {mention});
}

TEST(CliTest, CurrentsJsonHasTheDocumentedShape) {
  const Result r = RunCli("currents --alpha 75 --phi 10 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::regex shape(
      R"(\{"currents":\[[-0-9.e]+,[-0-9.e]+,[-0-9.e]+,[-0-9.e]+\],"alpha_deg":75,"phi_deg":10,"k":[0-9.e-]+\}\n)");
  EXPECT_TRUE(std::regex_match(r.out, shape)) << r.out;
}

TEST(CliTest, CurrentsFromAVectorAgreeWithTheAngles) {
  const Result a = RunCli("currents --sun 0.5,0.5,0.5 --json");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.out.find("\"phi_deg\":45"), std::string::npos) << a.out;
}

TEST(CliTest, RecoverRoundTripsTheCurrents) {
  const auto sensor =
      heliotrope::sensor::PyramidSensor(heliotrope::sensor::DefaultPyramidSensorParams());
  const auto i = heliotrope::sensor::MeasureCurrentsAt(sensor, heliotrope::DegToRad(40.0),
                                                       heliotrope::DegToRad(100.0));
  std::ostringstream args;
  args.precision(17);
  args << "recover --json --currents " << i[0] << "," << i[1] << "," << i[2] << "," << i[3];
  const Result r = RunCli(args.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::regex shape(
      R"(\{"sun_s":\[[-0-9.e]+,[-0-9.e]+,[-0-9.e]+\],"alpha_deg":([-0-9.e]+),"phi_deg":([-0-9.e]+),"lit":([0-4]),"status":"ok","residual":([0-9.e-]+)(,"unique":.*)?\}\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(r.out, m, shape)) << r.out;
  EXPECT_NEAR(std::stod(m[1]), 40.0, 1e-9);
  EXPECT_NEAR(std::stod(m[2]), 100.0, 1e-9);
  EXPECT_LT(std::stod(m[4]), 1e-12);
}

TEST(CliTest, RecoverSaysWhenNoSunDirectionGivesTheCurrents) {
  // Opposite faces lit, the others dark: no direction gives it; the best fit misses by 0.1.
  const std::regex inconsistent(
      R"(\{"sun_s":null,"alpha_deg":null,"phi_deg":null,"lit":2,"status":"inconsistent",)"
      R"("residual":([0-9.e-]+),"reason":"no Sun direction [^"]*0\.044 I_max[^"]*"\}\n)");
  std::smatch m;
  for (const char* estimator : {"model", "tracking"}) {
    const Result r =
        RunCli(std::string("recover --json --estimator ") + estimator + " --currents 0.1,0.1,0,0");
    EXPECT_EQ(r.status, 0) << r.err;
    ASSERT_TRUE(std::regex_match(r.out, m, inconsistent)) << r.out;
    EXPECT_NEAR(std::stod(m[1]), 0.1, 1e-6);
  }
  const Result text = RunCli("recover --estimator model --currents 1,1,1,1");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out.rfind("status inconsistent: no Sun direction gives these currents", 0), 0u)
      << text.out;
  EXPECT_EQ(Lines(text.out), 1);
  // The paper's method answers as the paper does, with the residual of its answer.
  const Result paper = RunCli("recover --json --estimator paper --currents 0.1,0.1,0,0");
  const std::regex ok_residual(R"(.*"status":"ok","residual":([0-9.e-]+)\}\n)");
  ASSERT_TRUE(std::regex_match(paper.out, m, ok_residual)) << paper.out;
  EXPECT_GT(std::stod(m[1]), 0.1);
  const Result none = RunCli("recover --json --estimator model --currents 0,0,0,0");
  EXPECT_NE(none.out.find("\"status\":\"no_sun\",\"residual\":null,"), std::string::npos)
      << none.out;
}

TEST(CliTest, RecoverReportsNoSunAndBadCurrents) {
  const Result none = RunCli("recover --currents 0,0,0,0 --json");
  EXPECT_EQ(none.status, 0);
  EXPECT_NE(none.out.find("\"status\":\"no_sun\""), std::string::npos) << none.out;
  for (const auto& [currents, status] :
       std::initializer_list<std::pair<const char*, const char*>>{{"0.1,nan,0,0", "not_finite"},
                                                                  {"0.1,inf,0,0", "not_finite"},
                                                                  {"0.1,-0.2,0,0", "negative"},
                                                                  {"0.1,1.5,0,0", "over_range"}}) {
    const Result r = RunCli(std::string("recover --json --currents ") + currents);
    EXPECT_EQ(r.status, 2) << currents;
    EXPECT_NE(r.out.find(std::string("\"status\":\"") + status + "\""), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"reason\":"), std::string::npos) << r.out;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
  }
}

TEST(CliTest, RecoverWithTheModelReportsItsCandidates) {
  const Result amb = RunCli(
      "recover --estimator model --json --currents "
      "0.7530524081576655,0,0.7530524081576656,0");  // α = 65°, φ = 45°
  ASSERT_EQ(amb.status, 0) << amb.err;
  EXPECT_NE(amb.out.find("\"unique\":false"), std::string::npos) << amb.out;
  EXPECT_NE(amb.out.find("\"candidates\":[["), std::string::npos) << amb.out;
  const Result arc = RunCli("recover --estimator model --json --currents 0,0,0.2,0");
  EXPECT_NE(arc.out.find("\"arc_length_deg\":"), std::string::npos) << arc.out;
  const Result paper = RunCli(
      "recover --json --estimator paper --currents 0.7530524081576655,0,0.7530524081576656,0");
  EXPECT_EQ(paper.out.find("candidates"), std::string::npos) << paper.out;
  EXPECT_EQ(RunCli("errmap --estimator wls --alpha-step 2 --phi-step 2 --out " +
                   (TempDir() / "w.csv").string())
                .status,
            0);
}

TEST(CliTest, ResumeRefusesTheCasesOfAnOlderVersion) {
  const fs::path dir = TempDir() / "older";
  ASSERT_EQ(RunCli("campaign --cases 3 --out " + dir.string()).status, 0);
  EXPECT_NE(Slurp(dir / "summary.json").find("\"inconsistent_readings\":{\"total\":0,\"cases\":0}"),
            std::string::npos);
  // cases.csv as the versions before the detected column (the last), before the fault column
  // (the one before it), before the orbit's columns (the two before that) and before the
  // eclipse columns (the two before them) wrote it.
  const std::string current = Slurp(dir / "cases.csv");
  for (const auto& [dropped, columns] : std::vector<std::pair<int, std::string>>{
           {1, "detected"},
           {2, "fault,detected"},
           {4, "orbit_phase_deg,epoch_offset_s,fault,detected"},
           {6, "eclipse_at_start,eclipse_s,orbit_phase_deg,epoch_offset_s,fault,detected"}}) {
    std::istringstream in(current);
    std::string older, line;
    while (std::getline(in, line)) {
      for (int k = 0; k < dropped; ++k) line = line.substr(0, line.rfind(','));
      older += line + "\n";
    }
    std::ofstream(dir / "cases.csv") << older;
    ExpectUsageError("campaign --cases 3 --resume --out " + dir.string(),
                     "cases.csv:1 is the header of an older version's cases.csv, without the "
                     "columns " +
                         columns);
    EXPECT_EQ(Slurp(dir / "cases.csv"), older);
  }
}

TEST(CliTest, StudiesWriteTheirExactHeaders) {
  const fs::path characteristic = TempDir() / "characteristic.csv";
  const Result c = RunCli("characteristic --step 1 --out " + characteristic.string());
  ASSERT_EQ(c.status, 0) << c.err;
  const std::string text = Slurp(characteristic);
  EXPECT_EQ(text.substr(0, text.find('\n')), "alpha_deg,k_cos_eps1,i1_minus_i2");
  EXPECT_EQ(Lines(text), 182);

  const fs::path errmap = TempDir() / "errmap.csv";
  const Result e =
      RunCli("errmap --alpha-step 1 --phi-step 1 --threads 2 --out " + errmap.string());
  ASSERT_EQ(e.status, 0) << e.err;
  const std::string map = Slurp(errmap);
  EXPECT_EQ(map.substr(0, map.find('\n')),
            "alpha_deg,max_alpha_err_deg,max_phi_err_deg,max_angle_err_deg,lit_min,lit_max");
  EXPECT_EQ(Lines(map), 31);
  EXPECT_NE(e.out.find("up to 60 deg"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("peak alpha error"), std::string::npos) << e.out;
}

TEST(CliTest, DefaultConfigLoadsBackAndSetIsApplied) {
  const Result def = RunCli("config");
  ASSERT_EQ(def.status, 0);
  const fs::path file = TempDir() / "default.toml";
  std::ofstream(file) << def.out;
  const Result back = RunCli("config --config " + file.string() + " --set sensor.alpha_m_deg=72");
  ASSERT_EQ(back.status, 0) << back.err;
  EXPECT_NE(back.out.find("sensor.alpha_m_deg = 72"), std::string::npos) << back.out;
  EXPECT_NE(back.out.find("--set 'sensor.alpha_m_deg=72'"), std::string::npos) << back.out;
}

TEST(CliTest, UsageErrorsExitTwoWithOneLine) {
  ExpectUsageError("", "subcommand");
  ExpectUsageError("fly", "fly");
  ExpectUsageError("recover", "--currents");
  ExpectUsageError("recover --currents 1,2", "four numbers");
  ExpectUsageError("recover --currents 0.1,0,0,0 --estimator kalman", "one of: paper, model, wls");
  ExpectUsageError("currents", "--alpha");
  ExpectUsageError("currents --alpha abc", "--alpha");
  ExpectUsageError("currents --alpha 200", "0 <= alpha <= 180");
  ExpectUsageError("currents --sun 0,0,0", "zero");
  ExpectUsageError("currents --sun 1,nan,0", "non-finite");
  ExpectUsageError("currents --alpha 10 --sun 1,0,0", "excludes");
  ExpectUsageError("currents --alpha 10 --set sensor.beta_deg=95", "sensor.beta_deg = 95");
  ExpectUsageError("currents --alpha 10 --set sensor.colour=red", "unknown key 'sensor.colour'");
  ExpectUsageError("currents --alpha 10 --config /nonexistent.toml", "cannot read");
  ExpectUsageError("errmap --alpha-step 0", "alpha_step_deg");
  ExpectUsageError("errmap --threads 0", "--threads");
  ExpectUsageError("characteristic --step -1", "step_deg");
  ExpectUsageError("characteristic --out /nonexistent/dir/x.csv", "cannot write");
  EXPECT_FALSE(fs::exists("/nonexistent/dir/x.csv"));
}

TEST(CliTest, SimulateSummaryAndTraceHaveTheDocumentedShapes) {
  const Result json = RunCli("simulate --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const std::regex shape(
      R"(\{"success":true,"acquisition_time_s":[0-9.e+-]+,"fuel_kg":[0-9.e+-]+,"pulses":[0-9]+,)"
      R"("max_alpha_err_deg":[0-9.e+-]+,"max_phi_err_deg":[0-9.e+-]+,"max_angle_err_deg":[0-9.e+-]+,)"
      R"("max_angle_err_after_10s_deg":[0-9.e+-]+,"final_pointing_err_deg":[0-9.e+-]+,)"
      R"("final_rate_deg_s":[0-9.e+-]+,"sim_time_s":[0-9.e+-]+,"inconsistent_readings":0,)"
      R"("failure":null,"eclipse_s":0(\.0)?,"sun_first_visible_s":0(\.0)?,)"
      R"("max_reacquisition_after_eclipse_s":null,"max_albedo_current":0(\.0)?,)"
      R"("faults":\[\],"detections":\[\]\}\n)");
  EXPECT_TRUE(std::regex_match(json.out, shape)) << json.out;
  // With a fault: what it was and what the fault management made of it.
  const Result faulty = RunCli(
      "simulate --json --set 'faults=[{component=\"thruster\", index=5, kind=\"stuck_on\", "
      "start_s=30.0}]'");
  ASSERT_EQ(faulty.status, 0) << faulty.err;
  const nlohmann::json f = nlohmann::json::parse(faulty.out);
  ASSERT_EQ(f.at("faults").size(), 1u);
  EXPECT_EQ(f.at("faults")[0].at("component"), "thruster");
  EXPECT_EQ(f.at("faults")[0].at("index"), 5);
  EXPECT_EQ(f.at("faults")[0].at("kind"), "stuck_on");
  EXPECT_EQ(f.at("faults")[0].at("start_s"), 30.0);
  EXPECT_GE(f.at("faults")[0].at("detected_s").get<double>(), 30.0);
  EXPECT_TRUE(f.at("faults")[0].at("isolated").get<bool>());
  EXPECT_EQ(f.at("detections").size(), 1u);

  const fs::path a = TempDir() / "sim_a", b = TempDir() / "sim_b";
  ASSERT_EQ(RunCli("simulate --out " + a.string()).status, 0);
  ASSERT_EQ(RunCli("simulate --out " + b.string()).status, 0);
  const std::string trace = Slurp(a / "trace.csv");
  EXPECT_EQ(trace.substr(0, trace.find('\n')),
            "t_s,alpha_true_deg,phi_true_deg,alpha_est_deg,phi_est_deg,sun_b_x,sun_b_y,sun_b_z,"
            "w_x_deg_s,w_y_deg_s,w_z_deg_s,q_w,q_x,q_y,q_z,mode,lit,fuel_kg,sun_fraction,fdir,"
            "albedo_1,albedo_2,albedo_3,albedo_4,i_1,i_2,i_3,i_4,thrusters,moon_b_x,moon_b_y,"
            "moon_b_z,moon_radius_deg,earth_b_x,earth_b_y,earth_b_z,earth_radius_deg");
  EXPECT_EQ(trace, Slurp(b / "trace.csv")) << "the same configuration gives the same trace";
  EXPECT_GT(Lines(trace), 1000);

  const Result behind = RunCli("simulate --json --set initial.sun_alpha_deg=150");
  EXPECT_NE(behind.out.find("\"success\":true"), std::string::npos) << behind.out;
  const Result quaternion =
      RunCli("simulate --json --set initial.attitude=[1,0,0,0] --set sim.time_limit_s=50");
  EXPECT_EQ(quaternion.status, 0) << quaternion.err;
}

TEST(CliTest, SimulateRejectsBadKeys) {
  ExpectUsageError("simulate --set control.period_s=0", "control.period_s = 0");
  ExpectUsageError("simulate --set sim.step_s=0.03", "sim.step_s");
  ExpectUsageError("simulate --set spacecraft.inertia_kg_m2=[1,2,3]", "9 numbers");
  ExpectUsageError("simulate --set spacecraft.inertia_kg_m2=[700,1,0,0,650,0,0,0,550]",
                   "symmetric");
  ExpectUsageError("simulate --set initial.attitude=[0,0,0,0]", "initial.attitude");
  ExpectUsageError("simulate --set control.search_axis_b=[0,0,1]", "control.search_axis_b");
  ExpectUsageError("simulate --set sensor.r_bs=[1,0,0,0,1,0,0,0,2]", "sensor.r_bs");
  ExpectUsageError("simulate --set thrusters.min_on_time_s=0.5", "thrusters.min_on_time_s");
  ExpectUsageError("simulate --set control.enabled=3", "must be true or false");
  ExpectUsageError("simulate --set thrusters.isp_s=0", "--set 'thrusters.isp_s=0'");
  ExpectUsageError("simulate --set thrusters.custom=[[0,1,0,0,0,1,5,0.02,220]]",
                   "thrusters.custom");
  ExpectUsageError("simulate --set thrusters.custom=[[1,2,3]]", "arrays of 9 numbers");
}

// The names in `dir`, sorted.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CliTest, SimulateStreamsItsTraceInConstantMemory) {
  // 50,000 control cycles of a torque-free body: a trace of about 14 MB, which held in memory
  // would add at least its size to the peak resident memory of the run without --out.
  const std::vector<std::string> run = {"simulate", "--set", "control.enabled=false", "--set",
                                        "sim.time_limit_s=5000"};
  const Result bare = RunCliArgs(run);
  ASSERT_EQ(bare.status, 0) << bare.err;
  const fs::path dir = TempDir() / "long_trace";
  std::vector<std::string> traced = run;
  traced.insert(traced.end(), {"--out", dir.string()});
  const Result r = RunCliArgs(traced);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string trace = Slurp(dir / "trace.csv");
  EXPECT_EQ(Lines(trace), 50002);  // the header, then t = 0, 0.1, ..., 5000 s
  EXPECT_EQ(trace.substr(trace.rfind('\n', trace.size() - 2) + 1, 5), "5000,");
  ASSERT_GT(trace.size(), 10'000'000u);
  EXPECT_LT(r.max_rss_kb - bare.max_rss_kb, static_cast<long>(trace.size() / 1024 / 4))
      << "peak " << r.max_rss_kb << " kB with the trace, " << bare.max_rss_kb << " kB without";
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"trace.csv"});
}

TEST(CliTest, AnInterruptedSimulateLeavesNoTraceAndNoFolder) {
  for (const int signal : {SIGINT, SIGTERM}) {
    const fs::path dir = TempDir() / "interrupted" / "turn";
    const fs::path out = TempDir() / "interrupted_out", err = TempDir() / "interrupted_err";
    // A run of 10^8 cycles, interrupted once its trace is being written.
    const pid_t pid = StartCli({"simulate", "--set", "control.enabled=false", "--set",
                                "sim.time_limit_s=10000000", "--out", dir.string()},
                               {}, out, err);
    for (int k = 0; k < 6000 && !fs::exists(dir / "trace.csv.partial"); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid, signal);
    const Result r = WaitCli(pid, out, err, 120);
    EXPECT_EQ(r.status, 130) << signal << ": " << r.err;
    EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(TempDir() / "interrupted")) << signal;
  }
}

// cases.csv without its header, rows sorted by case.
std::vector<std::string> SortedRows(const fs::path& csv) {
  std::istringstream in(Slurp(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  std::sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
    return std::stol(a.substr(0, a.find(','))) < std::stol(b.substr(0, b.find(',')));
  });
  return rows;
}

// summary.json without its "timing" part, which is the only part that depends on the run.
std::string Untimed(const fs::path& json) {
  const std::string text = Slurp(json);
  return text.substr(0, text.find("\"timing\""));
}

TEST(CliTest, CampaignIsIndependentOfThreadsAndCasesRerunAlone) {
  const fs::path one = TempDir() / "camp1", two = TempDir() / "camp2";
  const Result a = RunCli("campaign --cases 300 --seed 5 --threads 1 --out " + one.string());
  ASSERT_EQ(a.status, 0) << a.err;
  const Result b = RunCli("campaign --cases 300 --seed 5 --threads 2 --out " + two.string());
  ASSERT_EQ(b.status, 0) << b.err;
  const std::string header =
      Slurp(one / "cases.csv").substr(0, Slurp(one / "cases.csv").find('\n'));
  EXPECT_EQ(
      header,
      "case,seed,success,acquisition_time_s,fuel_kg,pulses,sun_in_view_at_start,initial_alpha_deg,"
      "initial_rate_deg_s,max_alpha_err_deg,max_phi_err_deg,final_pointing_err_deg,final_rate_deg_"
      "s,sim_time_s,inconsistent_readings,eclipse_at_start,eclipse_s,orbit_phase_deg,epoch_"
      "offset_s,fault,detected");
  const auto rows = SortedRows(one / "cases.csv");
  ASSERT_EQ(rows.size(), 300u);
  EXPECT_EQ(rows, SortedRows(two / "cases.csv"));
  EXPECT_EQ(Untimed(one / "summary.json"), Untimed(two / "summary.json"));
  EXPECT_NE(a.out.find("Wilson 95% interval"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("heliotrope simulate --case"), std::string::npos) << a.out;
  for (int k : {0, 123, 299}) {
    const Result r = RunCli("simulate --case " + std::to_string(k) + " --seed 5");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find(rows[static_cast<std::size_t>(k)] + "\n"), std::string::npos) << r.out;
  }
  // The folder holds a campaign: a new one there needs --resume, and --resume needs the same
  // options.
  ExpectUsageError("campaign --cases 300 --seed 5 --out " + one.string(), "--resume");
  ExpectUsageError(
      "campaign --cases 300 --seed 5 --resume --set dispersion.thrust_sigma=0.1 --out " +
          one.string(),
      "differ");
  const Result again = RunCli("campaign --cases 300 --seed 5 --resume --out " + one.string());
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(SortedRows(one / "cases.csv"), rows);
}

#ifdef HELIOTROPE_MPIRUN
TEST(CliTest, CampaignOnTwoMpiRanksEqualsTheThreadedOne) {
  const fs::path threaded = TempDir() / "mpi_threaded", ranks = TempDir() / "mpi_ranks";
  // With thrusters so misaligned that some cases fail internally, so that their reasons
  // cross between ranks too.
  const std::string misaligned = " --set dispersion.thruster_misalignment_sigma_deg=20";
  ASSERT_EQ(
      RunCli("campaign --cases 400 --seed 3 --threads 2 --out " + threaded.string() + misaligned)
          .status,
      0);
  // OpenMPI does not free everything at exit: no leak report for it under ASan.
  const std::string command = "ASAN_OPTIONS=detect_leaks=0 " + std::string(HELIOTROPE_MPIRUN) +
                              " --allow-run-as-root --oversubscribe -np 2 " + HELIOTROPE_CLI +
                              " campaign --cases 400 --seed 3 --threads 1 --out " + ranks.string() +
                              misaligned + " >" + (TempDir() / "mpi_out").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << Slurp(TempDir() / "mpi_out");
  EXPECT_NE(Slurp(TempDir() / "mpi_out").find("2 MPI ranks"), std::string::npos)
      << Slurp(TempDir() / "mpi_out");
  EXPECT_EQ(SortedRows(ranks / "cases.csv"), SortedRows(threaded / "cases.csv"));
  EXPECT_EQ(Untimed(ranks / "summary.json"), Untimed(threaded / "summary.json"));
  EXPECT_FALSE(SortedRows(threaded / "failures.csv").empty());
  EXPECT_EQ(SortedRows(ranks / "failures.csv"), SortedRows(threaded / "failures.csv"));
}
#endif

TEST(CliTest, CampaignKilledAndResumedEndsAsAnUninterruptedRun) {
  const fs::path whole = TempDir() / "whole", killed = TempDir() / "killed",
                 stopped = TempDir() / "stopped";
  ASSERT_EQ(RunCli("campaign --cases 1500 --threads 2 --out " + whole.string()).status, 0);
  for (const auto& [dir, signal] : {std::pair{killed, "KILL"}, std::pair{stopped, "TERM"}}) {
    const std::string command =
        std::string(HELIOTROPE_CLI) + " campaign --cases 1500 --threads 2 --out " + dir.string() +
        " >/dev/null 2>&1 & pid=$!; sleep 0.4; kill -" + signal + " $pid; wait $pid; true";
    ASSERT_EQ(std::system(command.c_str()), 0);
    const auto partial = SortedRows(dir / "cases.csv");
    EXPECT_LT(partial.size(), 1500u)
        << signal << ": the run finished before the signal; the test proves less";
    const Result resumed =
        RunCli("campaign --cases 1500 --threads 2 --resume --out " + dir.string());
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_EQ(SortedRows(dir / "cases.csv"), SortedRows(whole / "cases.csv")) << signal;
    EXPECT_EQ(Untimed(dir / "summary.json"), Untimed(whole / "summary.json")) << signal;
  }
}

TEST(CliTest, CampaignRecordsCasesThatFailInternallyAndGoesOn) {
  // 20 deg thruster misalignment leaves some cases without a thruster for an axis: those
  // throw, are recorded as failed with their reason, and the others run.
  const fs::path dir = TempDir() / "internal", whole = TempDir() / "internal_whole";
  const std::string options =
      "campaign --cases 60 --threads 2 --set dispersion.thruster_misalignment_sigma_deg=20 ";
  const Result r = RunCli(options + "--out " + whole.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = SortedRows(whole / "cases.csv");
  const auto failures = SortedRows(whole / "failures.csv");
  ASSERT_EQ(rows.size(), 60u);
  ASSERT_GT(failures.size(), 0u);
  ASSERT_LT(failures.size(), 60u);
  EXPECT_EQ(Slurp(whole / "failures.csv").substr(0, 17), "case,seed,reason\n");
  for (const std::string& f : failures) {
    EXPECT_NE(f.find("thruster whose torque points within 25 deg"), std::string::npos) << f;
    const long k = std::stol(f.substr(0, f.find(',')));
    EXPECT_NE(rows[static_cast<std::size_t>(k)].find(",false,,"), std::string::npos);
  }
  EXPECT_NE(Slurp(whole / "summary.json")
                .find("\"internal_failures\":{\"count\":" + std::to_string(failures.size())),
            std::string::npos);
  EXPECT_NE(r.out.find("internal failures"), std::string::npos) << r.out;

  // Cut both files as a kill after some rows would: cases.csv mid-row, failures.csv with
  // the reasons of the rows kept and half of the next one. Resume: the same files, summary.
  fs::create_directories(dir);
  fs::copy_file(whole / "campaign.txt", dir / "campaign.txt");
  const std::string cases_text = Slurp(whole / "cases.csv");
  const std::size_t cut = cases_text.size() / 3;
  const std::size_t kept_end = cases_text.rfind('\n', cut) + 1;
  std::set<std::string> kept_cases;
  for (std::size_t at = cases_text.find('\n') + 1; at < kept_end;) {
    const std::size_t end = cases_text.find('\n', at);
    kept_cases.insert(cases_text.substr(at, cases_text.find(',', at) - at));
    at = end + 1;
  }
  std::ofstream(dir / "cases.csv", std::ios::binary) << cases_text.substr(0, cut);
  std::string failures_text = "case,seed,reason\n";
  std::string next_reason;
  std::istringstream whole_failures(Slurp(whole / "failures.csv"));
  for (std::string f; std::getline(whole_failures, f);) {
    if (f.rfind("case,", 0) == 0) continue;  // the header
    if (kept_cases.count(f.substr(0, f.find(','))) != 0) {
      failures_text += f + "\n";
    } else if (next_reason.empty()) {
      next_reason = f;
    }
  }
  std::ofstream(dir / "failures.csv", std::ios::binary)
      << failures_text + next_reason.substr(0, next_reason.size() / 2);
  const Result resumed = RunCli(options + "--resume --out " + dir.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(SortedRows(dir / "cases.csv"), rows);
  EXPECT_EQ(SortedRows(dir / "failures.csv"), failures);
  EXPECT_EQ(Untimed(dir / "summary.json"), Untimed(whole / "summary.json"));

  // Killed between a failure's reason and its row, at the first, second and fifth failure:
  // after --resume, exactly one reason per failed row.
  for (const char* n : {"1", "2", "5"}) {
    const fs::path killed = TempDir() / ("internal_killed_" + std::string(n));
    const Result k =
        RunCli(options + "--threads 1 --out " + killed.string(),
               std::string("HELIOTROPE_TEST_SIGNAL_AT=campaign-reason-written:KILL:") + n + " ");
    EXPECT_NE(k.status, 0) << n;  // killed
    ASSERT_LT(SortedRows(killed / "cases.csv").size(), 60u) << n;
    const Result again = RunCli(options + "--resume --out " + killed.string());
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(SortedRows(killed / "cases.csv"), rows) << n;
    EXPECT_EQ(SortedRows(killed / "failures.csv"), failures) << n;
    EXPECT_EQ(Untimed(killed / "summary.json"), Untimed(whole / "summary.json")) << n;
  }

  // A state that overflows: every case fails with that reason, and the campaign ends.
  const fs::path blown = TempDir() / "blown";
  const Result b = RunCli(
      "campaign --cases 4 --set 'spacecraft.disturbance_n_m=[1e305,0,0]' --out " + blown.string());
  ASSERT_EQ(b.status, 0) << b.err;
  const auto blown_failures = SortedRows(blown / "failures.csv");
  ASSERT_EQ(blown_failures.size(), 4u);
  for (const std::string& f : blown_failures) EXPECT_NE(f.find("non-finite"), std::string::npos);
  EXPECT_EQ(Slurp(blown / "cases.csv").find("nan"), std::string::npos);
}

// A stand-in for the plotting program (HELIOTROPE_PYTHON), far quicker than matplotlib: it
// passes the up-front check (report.py --check), then records its arguments in `name`.args
// (each ended by a NUL), writes DIR/report.html and exits with `status`.
fs::path FakePlotter(const std::string& name, int status = 0) {
  const fs::path script = TempDir() / (name + ".sh");
  std::ofstream(script) << "#!/bin/sh\n[ \"$2\" = --check ] && exit 0\nprintf '%s\\0' \"$@\" > '"
                        << (TempDir() / (name + ".args")).string()
                        << "'\necho fake > \"$2/report.html\"\nexit " << status << "\n";
  fs::permissions(script, fs::perms::owner_all);
  return script;
}

std::vector<std::string> RecordedArgs(const std::string& name) {
  const std::string text = Slurp(TempDir() / (name + ".args"));
  std::vector<std::string> args;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = text.find('\0', start);
    args.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return args;
}

// Every file under `dir` with its contents.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[entry.path().lexically_relative(dir)] = Slurp(entry.path());
  }
  return files;
}

TEST(CliTest, AReportFolderMayHaveAnyNameAndNoShellSeesIt) {
  // Each character a shell would act on: expansions, quotes, backslashes, spaces, a newline.
  const fs::path parent = TempDir() / "names";
  fs::create_directories(parent);
  const std::string name =
      "rep $(touch PWNED) `touch PWNED2` ${HOME} 'single' \"double\" back\\slash\nnew line";
  const fs::path dir = parent / name;
  const Result r = RunCliArgs({"report", "--cases", "2", "--threads", "2", "--out", dir.string()},
                              {{"HELIOTROPE_PYTHON", FakePlotter("names").string()}});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> args = RecordedArgs("names");
  ASSERT_EQ(args.size(), 2u);
  EXPECT_TRUE(args[0].ends_with("tools/plot/report.py")) << args[0];
  EXPECT_EQ(args[1], dir.string());
  // The report is in exactly that folder, and nothing was made anywhere else.
  EXPECT_EQ(Entries(parent), std::vector<std::string>{name});
  for (const char* file :
       {"report.txt", "characteristic.csv", "errmap_wls.csv", "turn_tracking/trace.csv",
        "campaign/summary.json", "manifest.json", "report.html"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
  }
  EXPECT_TRUE(fs::is_empty(TempDir() / "cwd"));
  // Without an orbit, none of the orbit's figures.
  const auto manifest = nlohmann::json::parse(Slurp(dir / "manifest.json"));
  EXPECT_FALSE(manifest.contains("eclipse_turn"));
  EXPECT_FALSE(manifest.at("figures").contains("campaign_time_vs_phase"));
  EXPECT_FALSE(manifest.at("figures").contains("turn_eclipse"));
  EXPECT_FALSE(fs::exists(dir / "turn_eclipse"));
  // A replay of each test turn and of the campaign's worst case, rerun alone: that case is
  // the summary's first worst one, and its trace is the one `simulate --case` writes.
  std::vector<std::string> replays;
  for (const auto& replay : manifest.at("replays")) {
    replays.push_back(replay.at("name").get<std::string>());
    const fs::path page = dir / replay.at("page").get<std::string>();
    EXPECT_TRUE(fs::is_regular_file(page)) << page;
    EXPECT_EQ(replay.at("bytes").get<std::size_t>(), fs::file_size(page));
    EXPECT_NE(replay.at("command").get<std::string>().find(" && heliotrope replay --trace "),
              std::string::npos);
  }
  EXPECT_EQ(replays, (std::vector<std::string>{"turn_paper", "turn_tracking", "worst_case"}));
  const auto worst =
      nlohmann::json::parse(Slurp(dir / "campaign" / "summary.json")).at("worst").at(0);
  const long k = manifest.at("worst_case").at("case").get<long>();
  EXPECT_EQ(k, worst.at("case").get<long>());
  const fs::path alone = TempDir() / "names_worst";
  ASSERT_EQ(RunCliArgs({"simulate", "--case", std::to_string(k), "--out", alone.string()}).status,
            0);
  EXPECT_EQ(Slurp(dir / "worst_case" / "trace.csv"), Slurp(alone / "trace.csv"));
  for (const auto& entry : fs::recursive_directory_iterator(TempDir())) {
    const std::string file = entry.path().filename();
    EXPECT_TRUE(file != "PWNED" && file != "PWNED2") << entry.path();
  }
}

TEST(CliTest, AReportFolderOfAnotherConfigurationIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = TempDir() / "report_config";
  const std::vector<std::pair<std::string, std::string>> env = {
      {"HELIOTROPE_PYTHON", FakePlotter("config").string()}};
  const std::vector<std::string> report = {"report", "--threads", "2", "--out", dir.string()};
  const auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), report.begin(), report.end());
    return more;
  };
  ASSERT_EQ(RunCliArgs(with({"--cases", "2"}), env).status, 0);
  const auto before = Snapshot(dir);
  for (const std::vector<std::string>& other :
       {std::vector<std::string>{"--cases", "2", "--set", "sensor.beta_deg=60"},
        {"--cases", "3"},
        {"--cases", "2", "--set", "campaign.seed=2"}}) {
    const Result r = RunCliArgs(with(other), env);
    ExpectErrorLine(r, other[other.size() - 1],
                    {"--out " + dir.string(), "another configuration", "choose another --out"});
    EXPECT_EQ(r.err.find("--resume"), std::string::npos) << r.err;
    EXPECT_EQ(Snapshot(dir), before) << other[other.size() - 1];
  }
  // The same configuration reuses the finished campaign; a plotting program that fails then
  // passes on its status and leaves the earlier report as it was.
  const Result again = RunCliArgs(with({"--cases", "2"}),
                                  {{"HELIOTROPE_PYTHON", FakePlotter("config_fails", 5).string()}});
  EXPECT_EQ(again.status, 5) << again.err;
  EXPECT_NE(again.err.find("resuming: 2 cases done, 0 to run"), std::string::npos) << again.err;
  const std::string last = again.err.substr(again.err.rfind('\n', again.err.size() - 2) + 1);
  EXPECT_EQ(last.rfind("heliotrope: error: ", 0), 0u) << again.err;
  EXPECT_NE(last.find("status 5"), std::string::npos) << again.err;
  auto after = Snapshot(dir);
  EXPECT_EQ(Untimed(dir / "campaign" / "summary.json"),
            before.at("campaign/summary.json")
                .substr(0, before.at("campaign/summary.json").find("\"timing\"")));
  after.erase("campaign/summary.json");
  auto untimed_before = before;
  untimed_before.erase("campaign/summary.json");
  EXPECT_EQ(after, untimed_before);
}

// manifest.json's "paper_figures": the paper's figures beside this run's, one row each.
nlohmann::json PaperFigures(const fs::path& dir) {
  return nlohmann::json::parse(Slurp(dir / "manifest.json")).at("paper_figures");
}

TEST(CliTest, AReportSetsThePapersFiguresBesideItsOwn) {
  // With α_M = 72.13°, the fitted sensor's, the band α_M … α_M + 4° of the paper estimator's
  // map (α on the report's grid 60°, 60.1°, … 89.9°) peaks at the paper's 57° in α.
  const fs::path dir = TempDir() / "report_paper";
  const Result r = RunCliArgs({"report", "--cases", "3", "--threads", "2", "--set",
                               "sensor.alpha_m_deg=72.13", "--out", dir.string()},
                              {{"HELIOTROPE_PYTHON", FakePlotter("paper").string()}});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json rows = PaperFigures(dir);
  const std::vector<double> paper = {study::kPaperAlphaGrDeg,
                                     study::kPaperBandAlphaErrDeg,
                                     study::kPaperBandPhiErrDeg,
                                     study::kPaperTurnAlphaErrDeg,
                                     study::kPaperTurnPhiErrDeg,
                                     1.0,
                                     1.0};
  ASSERT_EQ(rows.size(), paper.size()) << rows.dump();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const nlohmann::json& row = rows[k];
    EXPECT_EQ(row.at("paper").get<double>(), paper[k]) << row.dump();
    ASSERT_TRUE(row.at("ours").is_number()) << row.dump();
    EXPECT_TRUE(std::isfinite(row.at("ours").get<double>())) << row.dump();
    const std::string command = row.at("command");
    EXPECT_TRUE(command.ends_with(" --set 'sensor.alpha_m_deg=72.13'")) << command;
    // The terminal sees each row, with the command that reproduces it.
    EXPECT_NE(r.out.find(row.at("figure").get<std::string>()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("$ " + command), std::string::npos) << r.out;
  }
  EXPECT_NEAR(rows[1].at("ours").get<double>(), study::kPaperBandAlphaErrDeg, 1.0) << rows[1];
  EXPECT_TRUE(rows[1].at("within").get<bool>()) << rows[1];
  EXPECT_NE(rows[1].at("figure").get<std::string>().find("72.13° … 76.13°"), std::string::npos);
  // The campaign's row holds the campaign's successes of its 3 cases.
  const auto all = nlohmann::json::parse(Slurp(dir / "campaign" / "summary.json")).at("all");
  EXPECT_EQ(rows[6].at("ours").get<double>(), all.at("success_rate").get<double>());
  EXPECT_NE(rows[6].at("ours_shown").get<std::string>().find(" of 3"), std::string::npos);
  // The turn's rows are what `simulate` prints for the command they name.
  const Result turn = RunCli("simulate --estimator paper --json --set 'sensor.alpha_m_deg=72.13'");
  ASSERT_EQ(turn.status, 0) << turn.err;
  const auto simulated = nlohmann::json::parse(turn.out);
  EXPECT_EQ(rows[3].at("ours").get<double>(), simulated.at("max_alpha_err_deg").get<double>());
  EXPECT_EQ(rows[4].at("ours").get<double>(), simulated.at("max_phi_err_deg").get<double>());
  EXPECT_EQ(rows[5].at("ours").get<double>(), simulated.at("success").get<bool>() ? 1.0 : 0.0);
}

TEST(CliTest, ReportWritesEveryFigureAndOnlySummaryNumbers) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Debian's python3-matplotlib is not installed (tools/deps.sh installs it)";
  }
  const fs::path dir = TempDir() / "the report of $USER";  // the name reaches no shell
  const Result r = RunCliArgs({"report", "--cases", "80", "--threads", "2", "--out", dir.string()});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  for (const char* name :
       {"fig4", "fig5", "fig6", "fig7", "fig9", "fig10", "fig11", "campaign_time", "campaign_fuel",
        "campaign_time_vs_alpha", "campaign_success"}) {
    const std::string png = Slurp(dir / (std::string(name) + ".png"));
    ASSERT_GT(png.size(), 2000u) << name;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    const std::string svg = Slurp(dir / (std::string(name) + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
  }
  // Every number in report.html's tables is one that summary.json holds, or one of ours beside
  // the paper's figures in manifest.json (shown rounded, the exact value in its <data> element).
  const std::string summary = Slurp(dir / "campaign" / "summary.json");
  std::vector<double> known;
  const std::regex number(R"((-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?))");
  for (auto it = std::sregex_iterator(summary.begin(), summary.end(), number);
       it != std::sregex_iterator(); ++it) {
    known.push_back(std::stod(it->str()));
  }
  const nlohmann::json paper_figures = PaperFigures(dir);
  for (const auto& row : paper_figures) {
    if (row.at("ours").is_number()) known.push_back(row.at("ours").get<double>());
  }
  const std::string report = Slurp(dir / "report.html");
  // The paper's figures: one row each, marked within its acceptance or not.
  EXPECT_NE(report.find("<h2>The paper's figures beside this run's</h2>"), std::string::npos);
  std::size_t marks = 0;
  for (const char* mark : {"✓ yes: ", "✗ no: "}) {
    for (std::size_t at = report.find(mark); at != std::string::npos;
         at = report.find(mark, at + 1)) {
      ++marks;
    }
  }
  EXPECT_EQ(marks, paper_figures.size());
  const std::regex cell(R"(<data value='([^']+)')");
  int checked = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), cell);
       it != std::sregex_iterator(); ++it) {
    const double value = std::stod((*it)[1].str());
    EXPECT_NE(std::find(known.begin(), known.end(), value), known.end()) << (*it)[1].str();
    ++checked;
  }
  EXPECT_GT(checked, 30);
  EXPECT_NE(report.find("heliotrope report --out"), std::string::npos);
  EXPECT_NE(report.find("data:image/png;base64,"), std::string::npos);
}

// A cases.csv as rows of named fields (its header's).
std::vector<std::map<std::string, std::string>> CaseRows(const fs::path& csv) {
  std::istringstream in(Slurp(csv));
  std::string line;
  std::getline(in, line);
  const auto fields = [](const std::string& text) {
    std::vector<std::string> f;
    std::string field;
    std::istringstream row(text);
    while (std::getline(row, field, ',')) f.push_back(field);
    if (!text.empty() && text.back() == ',') f.push_back("");
    return f;
  };
  const std::vector<std::string> header = fields(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields(line);
    EXPECT_EQ(f.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < std::min(f.size(), header.size()); ++k) row[header[k]] = f[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

const std::string kLunar = std::string(HELIOTROPE_SOURCE_DIR) + "/scenarios/lunar_orbit.toml";

TEST(CliTest, ALunarReportDrawsTheOrbitsFiguresAndATurnThroughAnEclipse) {
  const fs::path dir = TempDir() / "report_lunar";
  const Result r = RunCliArgs(
      {"report", "--cases", "20", "--threads", "2", "--config", kLunar, "--out", dir.string()},
      {{"HELIOTROPE_PYTHON", FakePlotter("lunar").string()}});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto manifest = nlohmann::json::parse(Slurp(dir / "manifest.json"));
  const auto& figures = manifest.at("figures");
  EXPECT_EQ(figures.at("campaign_time_vs_phase").get<std::string>(),
            "heliotrope campaign --cases 20 --out campaign --config " + kLunar);
  // The reflected light over one orbit, as `heliotrope albedo-orbit` writes it: one row every
  // 30 s of the 7,067 s period, the worst attitude never below hold.
  EXPECT_EQ(figures.at("albedo_orbit").get<std::string>(),
            "heliotrope albedo-orbit --out albedo_orbit.csv --config " + kLunar);
  const auto albedo_rows = CaseRows(dir / "albedo_orbit.csv");
  EXPECT_EQ(albedo_rows.size(), 236u);
  for (const auto& row : albedo_rows) {
    EXPECT_GE(std::stod(row.at("worst")), std::stod(row.at("hold_max"))) << row.at("t_s");
    EXPECT_GE(std::stod(row.at("hold_max")), std::stod(row.at("hold_3"))) << row.at("t_s");
  }
  // The chosen case: a success that starts in an eclipse, with the median acquisition time
  // of those (the earlier of the middle two), and the rerun is that case exactly.
  const auto& turn = manifest.at("eclipse_turn");
  const long k = turn.at("case").get<long>();
  // Its replay, with the Moon's disc in the scene.
  std::vector<std::string> replays;
  for (const auto& replay : manifest.at("replays"))
    replays.push_back(replay.at("name").get<std::string>());
  EXPECT_EQ(replays, (std::vector<std::string>{"turn_paper", "turn_tracking", "turn_eclipse",
                                               "worst_case"}));
  EXPECT_NE(Slurp(dir / "turn_eclipse" / "replay.html").find("\"moon\":["), std::string::npos);
  EXPECT_EQ(figures.at("turn_eclipse").get<std::string>(),
            "heliotrope simulate --case " + std::to_string(k) + " --seed " +
                std::to_string(turn.at("seed").get<std::uint64_t>()) +
                " --out turn_eclipse --config " + kLunar);
  std::vector<std::pair<double, long>> eclipsed;
  std::map<std::string, std::string> chosen;
  for (const auto& row : CaseRows(dir / "campaign" / "cases.csv")) {
    EXPECT_FALSE(row.at("orbit_phase_deg").empty());  // with an orbit every case has both
    EXPECT_FALSE(row.at("epoch_offset_s").empty());
    if (row.at("case") == std::to_string(k)) chosen = row;
    if (row.at("success") == "true" && row.at("eclipse_at_start") == "true")
      eclipsed.emplace_back(std::stod(row.at("acquisition_time_s")), std::stol(row.at("case")));
  }
  ASSERT_GE(eclipsed.size(), 2u) << "the seed's 20 cases should have some eclipses at start";
  // Each case's place from orbit midnight: one that starts in the shadow is on the night side
  // (within 90 degrees of midnight, and a little more for the penumbra's spread).
  const auto phases = CaseRows(dir / "campaign_phase.csv");
  ASSERT_EQ(phases.size(), 20u);
  std::map<std::string, double> from_midnight;
  for (const auto& row : phases)
    from_midnight[row.at("case")] = std::stod(row.at("phase_from_midnight_deg"));
  for (const auto& row : CaseRows(dir / "campaign" / "cases.csv")) {
    ASSERT_EQ(from_midnight.count(row.at("case")), 1u) << row.at("case");
    const double phase = from_midnight[row.at("case")];
    EXPECT_TRUE(phase >= -180.0 && phase <= 180.0) << phase;
    if (row.at("eclipse_at_start") == "true") {
      EXPECT_LT(std::abs(phase), 91.0) << row.at("case");
    }
  }
  std::sort(eclipsed.begin(), eclipsed.end());
  EXPECT_EQ(eclipsed[(eclipsed.size() - 1) / 2].second, k);
  ASSERT_FALSE(chosen.empty());
  EXPECT_EQ(chosen.at("eclipse_at_start"), "true");
  EXPECT_TRUE(turn.at("eclipse_at_start").get<bool>());
  EXPECT_EQ(turn.at("acquisition_time_s").get<double>(),
            std::stod(chosen.at("acquisition_time_s")));
  EXPECT_EQ(turn.at("rerun_acquisition_time_s").get<double>(),
            turn.at("acquisition_time_s").get<double>());
  // Its trace starts in the dark, leaves it, and is the one its command writes.
  const auto trace = CaseRows(dir / "turn_eclipse" / "trace.csv");
  ASSERT_GT(trace.size(), 10u);
  EXPECT_LT(std::stod(trace.front().at("sun_fraction")), 1.0);
  EXPECT_EQ(std::stod(trace.back().at("sun_fraction")), 1.0);
  const fs::path again = TempDir() / "lunar_turn_again";
  const Result sim = RunCliArgs({"simulate", "--case", std::to_string(k), "--seed",
                                 std::to_string(turn.at("seed").get<std::uint64_t>()), "--out",
                                 again.string(), "--config", kLunar});
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_EQ(Slurp(again / "trace.csv"), Slurp(dir / "turn_eclipse" / "trace.csv"));
  // With matplotlib, the plotting program draws both figures and shows them in report.html.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    const std::string script = RecordedArgs("lunar").at(0);
    const std::string draw = "/usr/bin/python3 '" + script + "' '" + dir.string() + "'";
    ASSERT_EQ(std::system(draw.c_str()), 0) << draw;  // both paths without quotes
    for (const char* name : {"campaign_time_vs_phase", "turn_eclipse"}) {
      EXPECT_EQ(Slurp(dir / (std::string(name) + ".png")).substr(0, 8),
                std::string("\x89PNG\r\n\x1a\n", 8))
          << name;
      EXPECT_NE(Slurp(dir / "report.html").find("alt='" + std::string(name) + "'"),
                std::string::npos)
          << name;
    }
  }

  // The orbit's columns round-trip through --resume: a campaign cut to its first successes
  // and resumed writes the rows of the whole one.
  const fs::path cut = TempDir() / "lunar_resumed";
  fs::copy(dir / "campaign", cut);
  fs::remove(cut / "failures.csv");
  const auto whole = SortedRows(dir / "campaign" / "cases.csv");
  std::string kept = Slurp(cut / "cases.csv").substr(0, Slurp(cut / "cases.csv").find('\n') + 1);
  int left = 8;
  for (const std::string& row : whole) {
    const std::size_t success = row.find(',', row.find(',') + 1) + 1;  // the third field
    if (row.compare(success, 5, "true,") == 0 && left-- > 0) kept += row + "\n";
  }
  std::ofstream(cut / "cases.csv", std::ios::trunc) << kept;
  const Result resumed = RunCliArgs({"campaign", "--cases", "20", "--threads", "2", "--resume",
                                     "--config", kLunar, "--out", cut.string()});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: 8 cases done, 12 to run"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(SortedRows(cut / "cases.csv"), whole);
}

TEST(CliTest, HelpAndVersionExitZero) {
  EXPECT_EQ(RunCli("--help").status, 0);
  EXPECT_EQ(RunCli("errmap --help").status, 0);
  EXPECT_EQ(RunCli("--version").status, 0);
}

}  // namespace

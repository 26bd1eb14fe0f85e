// drillkit fit end to end: the sample logs to a model that simulate runs, the round trip
// through the logs' protocols, observation tables in, and every bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/json_reader.h"
#include "model/model_file.h"
#include "regression/observation_table.h"
#include "tests/test_support.h"

namespace drillkit::cli {
namespace {

using ::testing::HasSubstr;
using testing::RunDrillkit;
using testing::SourcePath;

std::vector<std::string> SampleLogs() {
  return {SourcePath("samples/logs/actuator-steps.flac"),
          SourcePath("samples/logs/feed-steps-five-rocks.flac"),
          SourcePath("samples/logs/speed-steps-five-rocks.flac")};
}

std::vector<std::string> FitArgs(const std::string& output) {
  std::vector<std::string> args = {"fit"};
  for (const auto& log : SampleLogs()) args.push_back(log);
  args.insert(args.end(),
              {"--strata", SourcePath("samples/strata/synthetic-test-bench.json"), "--base",
               SourcePath("samples/models/delta-mine-1990.json"), "-o", output});
  return args;
}

// The model written runs in simulate without edits, records its inputs with their hashes,
// and carries every fit's statistics.
TEST(Fit, SampleLogsToAModelThatSimulates) {
  const testing::TempDir dir;
  const std::string model_path = (dir.path() / "fitted.json").string();
  const auto run = RunDrillkit(FitArgs(model_path));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("like table 5.1"));
  EXPECT_THAT(run.out, HasSubstr("Friction line fitted to 7 states"));
  EXPECT_THAT(run.out, HasSubstr("Actuators from step tests"));
  EXPECT_THAT(run.out, HasSubstr("from the base model: feed actuator delay and gain (no feed "
                                 "set-point recorded), rig"));
  const model::DrillModel m = model::ReadModelFile(model_path);
  EXPECT_EQ(m.rocks.size(), 5u);
  EXPECT_EQ(m.rocks.at("sandy_shale").penetration_rate.fit.observations, 15);
  EXPECT_NEAR(*m.rocks.at("sandy_shale").penetration_rate.fit.r2, 1.0, 1e-3);
  EXPECT_NEAR(m.rotation_friction.offset_psi, 325.0, 10.0);
  EXPECT_NEAR(m.rotation_friction.per_rpm_psi, 1.8443, 0.05 * 1.8443);
  // The actuators identified from the actuator log's steps (eq 6.2's wn 4.7, zeta 0.65,
  // delay 0.2 s, gain 1 once the droop is taken out; eq 6.4's tau 0.3 s).
  EXPECT_NEAR(m.rotary_actuator.wn_rad_per_s, 4.7, 0.05 * 4.7);
  EXPECT_NEAR(m.rotary_actuator.zeta, 0.65, 0.05);
  EXPECT_NEAR(m.rotary_actuator.delay_s, 0.2, 0.02);
  EXPECT_NEAR(m.rotary_actuator.gain, 1.0, 0.01);
  EXPECT_NEAR(m.feed_actuator.tau_s, 0.3, 0.03);
  EXPECT_EQ(m.provenance.source, "drillkit fit");
  ASSERT_EQ(m.provenance.inputs.size(), 5u);
  EXPECT_THAT(m.provenance.inputs[0], HasSubstr("actuator-steps.flac sha256:"));
  const auto sim = RunDrillkit({"simulate", "--model", model_path, "--scenario",
                                SourcePath("samples/scenarios/fig8-3.json"), "-o",
                                (dir.path() / "run.csv").string()});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

// The fitted model driven through the logs' own protocols: its steady feed pressure,
// rotation pressure and R per state against what the logs recorded (their observations),
// within the issue's 5 % NRMSE (RMS error over the log's RMS).
TEST(Fit, RoundTripThroughTheLogsProtocols) {
  const testing::TempDir dir;
  const std::string model_path = (dir.path() / "fitted.json").string();
  ASSERT_EQ(RunDrillkit(FitArgs(model_path)).exit_code, 0);
  for (const std::string name : {"feed-steps-five-rocks", "speed-steps-five-rocks"}) {
    SCOPED_TRACE(name);
    const std::string log = SourcePath("samples/logs/" + name + ".flac");
    const std::string obs = (dir.path() / (name + ".csv")).string();
    ASSERT_EQ(RunDrillkit({"observe", log, "--strata",
                           SourcePath("samples/strata/synthetic-test-bench.json"), "-o", obs})
                  .exit_code,
              0);
    const std::string replay = (dir.path() / (name + ".flac")).string();
    const auto synth = RunDrillkit({"synth", "--model", model_path, "--strata",
                                    SourcePath("samples/strata/synthetic-test-bench.json"),
                                    "--protocol", SourcePath("samples/protocols/" + name + ".json"),
                                    "-o", replay, "--seed", "1"});
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    const auto truth = ReadJsonFile((dir.path() / (name + ".truth.json")).string())["states"];
    const regression::ObservationTable recorded = regression::ReadObservationsCsv(obs);
    ASSERT_EQ(truth.size(), recorded.rows.size());
    double err[3] = {0, 0, 0}, scale[3] = {0, 0, 0};
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const auto& s = truth[i]["steady"];
      const regression::Observation& o = recorded.rows[i];
      const double simulated[3] = {s["feed_psi"], s["rot_psi"], s["rate_ft_per_hr"]};
      const double logged[3] = {o.w, o.rotation, o.rate_ft_per_hr};
      for (int k = 0; k < 3; ++k) {
        err[k] += std::pow(simulated[k] - logged[k], 2);
        scale[k] += logged[k] * logged[k];
      }
    }
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::sqrt(err[k] / scale[k]), 0.05) << k;
  }
}

TEST(Fit, ObservationTablesIn) {
  const testing::TempDir dir;
  const std::string obs = (dir.path() / "obs.csv").string();
  std::vector<std::string> observe = {"observe"};
  for (const auto& log : SampleLogs()) observe.push_back(log);
  observe.insert(observe.end(),
                 {"--strata", SourcePath("samples/strata/synthetic-test-bench.json"), "-o", obs});
  ASSERT_EQ(RunDrillkit(observe).exit_code, 0);
  auto run = RunDrillkit({"fit", "--observations", obs});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("75 observations"));
  EXPECT_THAT(run.out, HasSubstr("sandy_shale"));
  // The same tables on one thread as on every core (the default) and on three.
  for (const char* threads : {"1", "3"}) {
    const auto on = RunDrillkit({"fit", "--observations", obs, "--threads", threads});
    ASSERT_EQ(on.exit_code, 0) << on.err;
    EXPECT_EQ(on.out, run.out) << threads << " threads";
  }
  // A user's own table: the laboratory sweeps, weight on bit in lbf, one speed per 2015
  // series (their y is not determined, and said so).
  run = RunDrillkit(
      {"fit", "--observations",
       std::string(DRILLKIT_SHARED_DIR) + "/data/public/lab-pdc-rop/ROP_data_Akhtarmanesh_SWG.csv",
       "--columns", SourcePath("tests/regression/maps/lab-pdc-rop.columns.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("R ft/hr, W klbf"));
  EXPECT_THAT(run.out, HasSubstr("SWG_4B_100/4: y not determined: every N is 100 rev/min"));
}

// A Volve USROP depth log (weight on bit and torque, depth-indexed) observed by depth
// interval and fitted as one unit. Its P_dist needs a friction line in torque, which
// drillkit does not fit, so the rock is written with its penetration-rate law alone and
// marked rate_only; the feed-pressure base's laws cannot stand beside weight-on-bit ones.
TEST(Fit, VolveDepthLog) {
  const testing::TempDir dir;
  const std::string out = (dir.path() / "volve.json").string();
  auto run = RunDrillkit(
      {"fit", std::string(DRILLKIT_SHARED_DIR) + "/data/public/volve-usrop/USROP_A1_F-7_depth.csv",
       "--channels", SourcePath("tests/acquisition/maps/equinor-depth-log.channels.json"),
       "--strata", SourcePath("tests/regression/maps/one-unit-well.strata.json"), "--interval-ft",
       "10", "--base", SourcePath("samples/models/delta-mine-1990.json"), "-o", out});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("109 depth intervals of 10 ft (a depth-indexed log)"));
  EXPECT_THAT(run.out, HasSubstr("R ft/hr, W klbf"));
  EXPECT_THAT(run.out, HasSubstr("volve_well  10.22"));  // the R law itself is fitted
  EXPECT_THAT(run.out, HasSubstr("Wrote " + out + " with 1 rocks"));
  EXPECT_THAT(run.out, HasSubstr("penetration-rate law alone (rate_only"));
  const nlohmann::json model = nlohmann::json::parse(testing::ReadText(out));
  EXPECT_EQ(model["w_quantity"], "weight_on_bit");
  EXPECT_EQ(model["rocks"]["volve_well"]["rate_only"], true);
  EXPECT_FALSE(model["rocks"]["volve_well"].contains("disturbance_pressure"));
  run = RunDrillkit({"model", "check", out});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("not fitted (rate_only)"));
}

// The Volve USROP logs of F-7, F-9 and F-9A with the rig's hydraulics in the channel map
// (a K_p of 2.5 ft-lbf per psi, a feed area of 20 in^2: the user's reading of a top drive as
// the thesis's hydraulic rig). The torque is read as rotation pressure T / K_p (eq 4.12), the
// friction line comes from the base (a depth log has no state in air) and says so, P_dist is
// fitted, and the model written is complete: model check accepts it, and simulate runs it on
// a scenario in its one unit. The truth for the run is the model file's own weight-on-bit law
// evaluated at the simulated feed pressure through eq 4.9, W_bit = 0.02 W: the plant's R
// equals K (0.02 W)^x N^y to the CSV's 8 significant digits (1e-6 relative).
TEST(Fit, VolveLogsWithRigHydraulicsMakeModelsThatSimulate) {
  const testing::TempDir dir;
  nlohmann::json map = nlohmann::json::parse(
      testing::ReadText(SourcePath("tests/acquisition/maps/equinor-depth-log.channels.json")));
  map["rig"]["hydraulics"] = {{"feed_area_in2", 20.0}, {"torque_ft_lbf_per_psi", 2.5}};
  const std::string map_path = dir.Write("volve.channels.json", map.dump());
  const std::string scenario =
      dir.Write("volve.scenario.json",
                R"({"schema": "drillkit.scenario/1",
      "name": "volve", "strata": ")" +
                    SourcePath("tests/regression/maps/one-unit-well.strata.json") + R"(",
      "operator": {"rpm_setpoint": 100},
      "controller": {"period_s": 0.1, "rn_preset_in_per_rev": 0.2, "rn_hysteresis_in_per_rev": 0.05,
        "rot_max_psi": 3200, "rot_preset_psi": 2800, "feed_max_psi": 3000,
        "rn_loop": {"kp": 4000, "ki": 500, "kv": 50}, "rot_loop": {"kp": 0.05, "ki": 0.1, "kv": 0}},
      "start_depth_ft": 1000.0, "stop": {"depth_ft": 1001.0, "time_s": 120}})");
  for (const std::string well : {"USROP_A1_F-7", "USROP_A6_F-9", "USROP_A0_F-9A"}) {
    SCOPED_TRACE(well);
    const std::string out = (dir.path() / (well + ".json")).string();
    auto run = RunDrillkit(
        {"fit",
         std::string(DRILLKIT_SHARED_DIR) + "/data/public/volve-usrop/" + well + "_depth.csv",
         "--channels", map_path, "--strata",
         SourcePath("tests/regression/maps/one-unit-well.strata.json"), "--interval", "10", "ft",
         "--base", SourcePath("samples/models/delta-mine-1990.json"), "-o", out});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("Friction line from " +
                                   SourcePath("samples/models/delta-mine-1990.json") +
                                   " (none fitted from the logs: no time-indexed log"));
    EXPECT_THAT(run.out, HasSubstr("P_dist = a W^b (like table 5.4; P_dist psi, W klbf)"));
    EXPECT_THAT(run.out, HasSubstr("rig (its hydraulics from the channel map)"));
    EXPECT_THAT(run.out, ::testing::Not(HasSubstr("rate_only")));
    const model::DrillModel model = model::ReadModelFile(out);
    ASSERT_EQ(model.rocks.size(), 1u);
    const model::Rock& rock = model.rocks.at("volve_well");
    ASSERT_TRUE(rock.disturbance_pressure.has_value());
    ASSERT_TRUE(model.rig.hydraulics.has_value());
    EXPECT_EQ(model.rig.hydraulics->torque_ft_lbf_per_psi, 2.5);

    run = RunDrillkit({"model", "check", out});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("W is weight on bit (klbf)"));
    EXPECT_THAT(run.out, HasSubstr("W_bit = 0.02 klbf per psi of feed"));

    const std::string csv = (dir.path() / (well + ".csv")).string();
    run = RunDrillkit({"simulate", "--model", out, "--scenario", scenario, "-o", csv});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.err,
                HasSubstr("W is weight on bit; run as feed pressure through rig.hydraulics"));
    EXPECT_THAT(run.out, HasSubstr("volve: reached 1001."));
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line,
              "time_s,depth_ft,rock,rpm_setpoint,rpm,feed_demand_psi,feed_psi,rot_psi,"
              "dist_psi,rate_ft_per_hr,rn_in_per_rev,mode");
    int rows = 0;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream cells_in(line);
      for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 12u) << line;
      EXPECT_EQ(cells[2], "volve_well");
      const double rpm = std::stod(cells[4]);
      const double w_klbf = 0.02 * std::max(std::stod(cells[6]), 1.0);  // the 1 psi floor of 8.1
      const auto& law = rock.penetration_rate;
      const double rate = law.K * std::pow(w_klbf, law.x) * std::pow(rpm, law.y);
      ASSERT_NEAR(std::stod(cells[9]), rate, 1e-6 * rate + 1e-6) << line;
      const double dist = rock.disturbance_pressure->DistPsi(w_klbf);
      ASSERT_NEAR(std::stod(cells[8]), dist, 1e-6 * dist + 1e-6) << line;
      ++rows;
    }
    EXPECT_GT(rows, 10);
    // The margins linearise the same converted plant.
    run = RunDrillkit({"margins", "--model", out, "--scenario", scenario, "--rpm", "100"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("volve_well  100"));
  }
}

// Two depth logs whose maps give different rig hydraulics cannot make one model: refused,
// naming the second map, before anything is written.
TEST(Fit, LogsWithDifferentRigHydraulicsAreRefused) {
  const testing::TempDir dir;
  const std::string log =
      std::string(DRILLKIT_SHARED_DIR) + "/data/public/volve-usrop/USROP_A1_F-7_depth.csv";
  nlohmann::json map = nlohmann::json::parse(
      testing::ReadText(SourcePath("tests/acquisition/maps/equinor-depth-log.channels.json")));
  std::vector<std::string> logs;
  for (const double k_p : {2.5, 3.0}) {
    const std::string name = "f7-" + std::to_string(logs.size());
    std::filesystem::copy_file(log, dir.path() / (name + ".csv"));
    map["rig"]["hydraulics"] = {{"feed_area_in2", 20.0}, {"torque_ft_lbf_per_psi", k_p}};
    dir.Write(name + ".channels.json", map.dump());
    logs.push_back((dir.path() / (name + ".csv")).string());
  }
  const std::string out = (dir.path() / "m.json").string();
  const auto run =
      RunDrillkit({"fit", logs[0], logs[1], "--strata",
                   SourcePath("tests/regression/maps/one-unit-well.strata.json"), "--base",
                   SourcePath("samples/models/delta-mine-1990.json"), "-o", out});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("f7-1.channels.json: rig.hydraulics: expected the same "
                                 "hydraulics as the maps of the logs before it"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

// The CME 550X .guh logs (1 Hz, depth in m negative downward, hole depth and penetration-rate
// channels, no head position) as a new user meets them: drafted into a map, observed by
// 0.25 m intervals of a strata file in metres, fitted. The truth is the log itself, read here
// without drillkit: every 0.25 m interval holding a row with the auger turning (5 rev/min or
// more) is one observation, and no other. (B_8's 11.25-11.50 m has no row: the depth reading
// jumps across it.)
TEST(Fit, DiggsGuhLogsObservedByMetreIntervalsAndFitted) {
  const testing::TempDir dir;
  const std::string strata = dir.Write("soil.strata.json", R"({"schema": "drillkit.strata/1",
      "layers": [{"top_m": 0, "bottom_m": 20, "rock": "soil"}]})");
  for (const std::string name : {"BHID_B_8", "BHID_B-02"}) {
    SCOPED_TRACE(name);
    const std::string log =
        std::string(DRILLKIT_SHARED_DIR) + "/data/public/diggs-geotech-mwd/" + name + ".guh";
    const std::string map = (dir.path() / (name + ".channels.json")).string();
    ASSERT_EQ(RunDrillkit({"map", "draft", log, "-o", map}).exit_code, 0);
    std::set<long> turning;
    std::istringstream rows(testing::ReadText(log));
    bool data = false;
    for (std::string line; std::getline(rows, line);) {
      if (line.rfind("[DATA]", 0) == 0 || line.rfind("[FOOTER]", 0) == 0) {
        data = line[1] == 'D';
        continue;
      }
      std::vector<std::string> cells;
      std::istringstream row(line);
      for (std::string cell; std::getline(row, cell, ';');) cells.push_back(cell);
      if (!data || cells.size() < 5) continue;
      const double depth_m = -std::stod(cells[1]), tool_rpm = std::stod(cells[4]);
      if (tool_rpm >= 5.0 && depth_m >= 0.0) {
        turning.insert(static_cast<long>(std::floor(depth_m / 0.25 + 1e-9)));
      }
    }
    const std::string csv = (dir.path() / (name + ".csv")).string();
    auto run = RunDrillkit({"observe", log, "--channels", map, "--strata", strata, "--by", "depth",
                            "--interval", "0.25", "m", "-o", csv});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr(std::to_string(turning.size()) +
                                   " depth intervals of 0.25 m (on-bottom samples, depth from "
                                   "the logger's own depth"));
    std::set<long> observed;
    for (const auto& o : regression::ReadObservationsCsv(csv).rows) {
      observed.insert(std::lround(o.depth_from_ft * 0.3048 / 0.25));
      EXPECT_EQ(o.rock, "soil");
    }
    EXPECT_EQ(observed, turning);
    run = RunDrillkit(
        {"fit", log, "--channels", map, "--strata", strata, "--by", "depth", "--interval", "25cm"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    const std::size_t table = run.out.find("Penetration rate, R = K W^x N^y");
    ASSERT_NE(table, std::string::npos) << run.out;
    EXPECT_NE(run.out.find("\nsoil ", table), std::string::npos) << run.out;
  }
}

// Rock names as a strata file or a user's table gives them become valid model ids (the name
// kept for display), so a model fit writes is one model check accepts; a rock of the strata
// the logs never reached is named as not written, and the exit is 3. These logs have no state
// in air: the friction line is the base's, said so, and P_dist is fitted with it (the logs
// were made from the base's own laws, so b comes back to table 5.4's 0.664 within 0.002).
TEST(Fit, AwkwardRockNamesBecomeValidIdsAndNothingIsLostInSilence) {
  const testing::TempDir dir;
  nlohmann::json strata = nlohmann::json::parse(
      testing::ReadText(SourcePath("samples/strata/synthetic-test-bench.json")));
  strata["layers"][0]["rock"] = "Bankston Fork/LS-1";
  strata["layers"][1]["rock"] = "SWG/4";
  strata["layers"].push_back({{"top_ft", 125.0}, {"bottom_ft", 150.0}, {"rock", "granite"}});
  const std::string strata_path = dir.Write("strata.json", strata.dump());
  const std::string out = (dir.path() / "fitted.json").string();
  const std::vector<std::string> logs = {SourcePath("samples/logs/feed-steps-five-rocks.flac"),
                                         SourcePath("samples/logs/speed-steps-five-rocks.flac")};
  auto run = RunDrillkit({"fit", logs[0], logs[1], "--strata", strata_path, "--base",
                          SourcePath("samples/models/delta-mine-1990.json"), "-o", out});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_THAT(run.err, HasSubstr("fitted.json holds 7 rocks; not written: granite (no observation "
                                 "of it in the logs, none in the base)"));
  EXPECT_THAT(run.out,
              HasSubstr("Friction line from " + SourcePath("samples/models/delta-mine-1990.json") +
                        " (none fitted from the logs: the friction line needs at least "
                        "3 states with the bit turning in air; 0 found)"));
  const nlohmann::json model = nlohmann::json::parse(testing::ReadText(out));
  EXPECT_EQ(model["rocks"]["bankston_fork_ls_1"]["name"], "Bankston Fork/LS-1");
  EXPECT_EQ(model["rocks"]["swg_4"]["name"], "SWG/4");
  EXPECT_NEAR(model["rocks"]["swg_4"]["disturbance_pressure"]["b"].get<double>(), 0.664, 0.002);
  // Without a friction line (no log in air, no --model, no base) no P_dist is known: every
  // observation's P_dist discard is in the file with its row and depth.
  const std::string discards_path = (dir.path() / "discards.csv").string();
  run =
      RunDrillkit({"fit", logs[0], logs[1], "--strata", strata_path, "--discards", discards_path});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::string discards = testing::ReadText(discards_path);
  EXPECT_EQ(testing::LineCount(discards), 1 + 75);
  EXPECT_THAT(discards, HasSubstr("SWG/4,P_dist = a W^b,"));
  EXPECT_THAT(discards,
              HasSubstr(",not positive,\"not positive: P_dist unknown (no friction line"));
  EXPECT_THAT(discards, ::testing::Not(HasSubstr("nan")));
  run = RunDrillkit({"model", "check", out});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("SWG/4"));
}

TEST(Fit, BadInputIsOneLineAndNothingWritten) {
  const testing::TempDir dir;
  const std::string out = (dir.path() / "m.json").string();
  const std::string obs = dir.Write("few.csv", "name,WOB,RPM,ROP\nA,1000,60,10\nA,1200,60,11\n");
  const std::string columns = dir.Write("c.json", R"({"schema": "drillkit.observation-columns/1",
      "w": {"column": "WOB"}, "rpm": {"column": "RPM"}, "rate": {"column": "ROP"},
      "rock": "name"})");
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"fit", "-o", out}, 2, "expected logs or --observations FILE"},
      {{"fit", SourcePath("samples/logs/feed-steps-five-rocks.flac"), "-o", out},
       2,
       "expected --strata S with logs"},
      {{"fit", "--observations", obs, "--columns", columns, "-o", out},
       2,
       "--base: expected a base model"},
      {{"fit", "--observations", obs, "--columns", columns}, 3, "no fit could be made"},
      {{"fit", "--observations", columns}, 2, "c.json: line 2: expected 2 cells"},
      {{"fit", "--observations", obs, "--threads", "0"},
       2,
       "--threads: expected a positive number, not 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.says);
    const auto run = RunDrillkit(c.args);
    EXPECT_EQ(run.exit_code, c.exit_code) << run.err;
    EXPECT_EQ(testing::LineCount(run.err), 1) << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.says));
  }
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"c.json", "few.csv"}));
}

// --units si: an observation table written in SI (kPa, m, m/hr, mm/rev) reads back into the
// same fit as drillkit's own; the fit's tables in SI hold K_SI = 0.3048 K 6.894757^-x (R in
// m/hr, W in kPa: the law rewritten, closed form) and a_SI = 6.894757 a 6.894757^-b, to
// their 4 printed digits; an unknown system is refused.
TEST(Fit, SiUnitsRoundTripAndConvertTheLaws) {
  const testing::TempDir dir;
  const std::string strata = SourcePath("samples/strata/synthetic-test-bench.json");
  const std::string log = SourcePath("samples/logs/feed-steps-five-rocks.flac");
  const std::string own = (dir.path() / "own.csv").string();
  const std::string si = (dir.path() / "si.csv").string();
  const std::string model = SourcePath("samples/models/delta-mine-1990.json");
  ASSERT_EQ(
      RunDrillkit({"observe", log, "--strata", strata, "--model", model, "-o", own}).exit_code, 0);
  ASSERT_EQ(
      RunDrillkit({"observe", log, "--strata", strata, "--model", model, "-o", si, "--units", "si"})
          .exit_code,
      0);
  EXPECT_THAT(testing::ReadText(si), HasSubstr(",feed_kpa,feed_sd_kpa,rpm,"));
  const auto row_of = [](const std::string& out, const std::string& heading,
                         const std::string& rock) {
    const std::size_t table = out.find(heading);
    EXPECT_NE(table, std::string::npos) << out;
    const std::size_t at = out.find("\n" + rock + " ", table);
    std::istringstream row(out.substr(at + 1, out.find('\n', at + 1) - at - 1));
    std::vector<std::string> cells;
    for (std::string cell; row >> cell;) cells.push_back(cell);
    return cells;
  };
  const auto own_fit = RunDrillkit({"fit", "--observations", own});
  const auto si_read = RunDrillkit({"fit", "--observations", si});
  ASSERT_EQ(own_fit.exit_code, 0) << own_fit.err;
  ASSERT_EQ(si_read.exit_code, 0) << si_read.err;
  const std::string rate = "R = K W^x N^y (eqs";
  EXPECT_EQ(row_of(own_fit.out, rate, "sandy_shale"), row_of(si_read.out, rate, "sandy_shale"));
  const auto si_fit = RunDrillkit({"fit", "--observations", own, "--units", "si"});
  ASSERT_EQ(si_fit.exit_code, 0) << si_fit.err;
  EXPECT_THAT(si_fit.out, HasSubstr("R m/hr, W kPa, N rev/min"));
  EXPECT_THAT(si_fit.out, HasSubstr("P_dist = a W^b (like table 5.4; P_dist kPa, W kPa)"));
  const double kpa_per_psi = 6.894757293168361;
  const auto own_rate = row_of(own_fit.out, rate, "sandy_shale");
  const auto si_rate = row_of(si_fit.out, rate, "sandy_shale");
  const double k = std::stod(own_rate[1]), x = std::stod(own_rate[2]);
  EXPECT_NEAR(std::stod(si_rate[1]), 0.3048 * k * std::pow(kpa_per_psi, -x),
              1e-3 * 0.3048 * k * std::pow(kpa_per_psi, -x));
  EXPECT_EQ(si_rate[2], own_rate[2]);  // x, and its standard error, are the same in any units
  const std::string dist = "P_dist = a W^b (like";
  const auto own_dist = row_of(own_fit.out, dist, "sandy_shale");
  const auto si_dist = row_of(si_fit.out, dist, "sandy_shale");
  const double a = std::stod(own_dist[1]), b = std::stod(own_dist[2]);
  const double a_si = kpa_per_psi * a * std::pow(kpa_per_psi, -b);
  EXPECT_NEAR(std::stod(si_dist[1]), a_si, 1e-3 * a_si);
  const auto bad = RunDrillkit({"fit", "--observations", own, "--units", "metric"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--units: metric not in {drillkit,si}"));
}

// A weight-on-bit model without the rig's hydraulics is refused by the simulator, which
// drives feed pressure and cannot tell what W_bit a psi makes.
TEST(Fit, SimulatorRefusesAWeightOnBitModelWithoutHydraulics) {
  const testing::TempDir dir;
  std::ifstream in(SourcePath("samples/models/delta-mine-1990.json"));
  std::stringstream text;
  text << in.rdbuf();
  std::string json = text.str();
  json.insert(json.find('{') + 1, "\n  \"w_quantity\": \"weight_on_bit\",");
  const std::string model = dir.Write("wob.json", json);
  const auto run = RunDrillkit({"simulate", "--model", model, "--scenario",
                                SourcePath("samples/scenarios/fig8-3.json"), "-o",
                                (dir.path() / "run.csv").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("wob.json: rig.hydraulics: expected feed_area_in2 and "
                                 "torque_ft_lbf_per_psi for the simulator"));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"wob.json"});
}

// Channels are found by what they measure, never by their names (issue 17): with every
// channel of the speed-steps log renamed, observe finds the same states from the speed
// set-point and writes the same observations, and validate replays the same set-points.
TEST(Observe, AMapThatRenamesEveryChannelGivesTheSameResults) {
  const testing::TempDir dir;
  const std::string log = SourcePath("samples/logs/speed-steps-five-rocks.flac");
  std::ifstream in(SourcePath("samples/logs/speed-steps-five-rocks.channels.json"));
  nlohmann::json map = nlohmann::json::parse(in);
  int renamed = 0;
  for (auto& channel : map["channels"]) channel["name"] = "Channel " + std::to_string(renamed++);
  ASSERT_EQ(renamed, 8);
  const std::string renamed_map = dir.Write("renamed.channels.json", map.dump(2));
  const std::string strata = SourcePath("samples/strata/synthetic-test-bench.json");
  const auto observe = [&](const std::vector<std::string>& channels, const std::string& out) {
    std::vector<std::string> args = {"observe", log, "--strata", strata, "-o", out};
    args.insert(args.end(), channels.begin(), channels.end());
    return RunDrillkit(args);
  };
  const auto original_out = (dir.path() / "original.csv").string();
  const auto renamed_out = (dir.path() / "renamed.csv").string();
  const auto original = observe({}, original_out);
  const auto with_names = observe({"--channels", renamed_map}, renamed_out);
  ASSERT_EQ(original.exit_code, 0) << original.err;
  ASSERT_EQ(with_names.exit_code, 0) << with_names.err;
  EXPECT_THAT(with_names.out, HasSubstr("(from the speed set-point and"));
  EXPECT_EQ(testing::ReadText(renamed_out), testing::ReadText(original_out));
  const auto validate = [&](const std::vector<std::string>& channels, const std::string& dir_name) {
    std::vector<std::string> args = {
        "validate", log,    "--model",      SourcePath("samples/models/delta-mine-1990.json"),
        "--strata", strata, "--output-dir", (dir.path() / dir_name).string()};
    args.insert(args.end(), channels.begin(), channels.end());
    return RunDrillkit(args);
  };
  const auto replayed = validate({}, "a");
  const auto replayed_renamed = validate({"--channels", renamed_map}, "b");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.err;
  ASSERT_EQ(replayed_renamed.exit_code, 0) << replayed_renamed.err;
  const auto fit_lines = [](const std::string& out) {
    std::string kept;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
      if (line.find('%') != std::string::npos) kept += line + '\n';
    }
    return kept;
  };
  EXPECT_FALSE(fit_lines(replayed.out).empty());
  EXPECT_EQ(fit_lines(replayed_renamed.out), fit_lines(replayed.out));
}

}  // namespace
}  // namespace drillkit::cli

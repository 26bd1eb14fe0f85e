// The fleet store against what was put into it: a hole's rows read back exactly, a second
// write replacing the first whole, a write that fails leaving the hole as it was, refusals of
// files that are not a store (left untouched), and docs/store.md's schema and queries held to
// a real store through the sqlite3 shell.
#include "store/fleet_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "tests/test_support.h"

namespace drillkit::store {
namespace {

using ::testing::HasSubstr;
using testing::ReadText;
using testing::RunProgram;
using testing::SourcePath;

regression::Observation Row(const std::string& rock, double depth_ft, double rate_ft_per_hr) {
  regression::Observation o;
  o.state.stepped = "depth";
  o.depth_ft = depth_ft;
  o.depth_from_ft = depth_ft - 0.5;
  o.depth_to_ft = depth_ft + 0.5;
  o.rock = rock;
  o.w = 1200.0 + depth_ft;
  o.w_sd = 3.25;
  o.rpm = 80.0;
  o.rpm_setpoint = std::nan("");  // not recorded: NULL in the store
  o.rotation = 410.5;
  o.dist = 130.125;
  o.rate_ft_per_hr = rate_ft_per_hr;
  o.rn_in_per_rev = rate_ft_per_hr / 5.0 / 80.0;
  o.vibration_axial_rms_g = std::nan("");
  o.samples = 312;
  o.valid_fraction = 0.96875;
  return o;
}

HoleOutcome Hole(const std::string& id, int rows) {
  HoleOutcome h;
  h.hole.id = id;
  h.hole.log = "/logs/" + id + ".flac";
  h.hole.strata = "/strata.json";
  h.hole.rig = "D75K-1";
  h.hole.bit = "Q2J-7";
  h.hole.bench = "1040";
  h.hole.collar_east_ft = 1250.5;
  h.hole.collar_north_ft = -80.25;
  h.drilling_order = 4;
  h.steps = {{"observe", "ok", "no record of a run", 0, 0.125}};
  regression::ObservationTable table;
  for (int r = 0; r < rows; ++r) {
    table.logs.push_back(id + ".flac");
    table.rows.push_back(Row(r % 2 ? "lawson_shale" : "anvil_rock_sandstone", 1.5 + r, 150.0 + r));
  }
  h.observations = table;
  return h;
}

// Equal, NaN equal to NaN: what the store returns is what it was given, to the last bit.
void ExpectSameRows(const regression::ObservationTable& got,
                    const regression::ObservationTable& want) {
  ASSERT_EQ(got.rows.size(), want.rows.size());
  EXPECT_EQ(got.logs, want.logs);
  EXPECT_EQ(got.quantities, want.quantities);
  for (std::size_t r = 0; r < want.rows.size(); ++r) {
    EXPECT_EQ(got.rows[r].rock, want.rows[r].rock);
    EXPECT_EQ(got.rows[r].state.stepped, want.rows[r].state.stepped);
    for (const auto& c : regression::NumberColumns(want.quantities)) {
      const double a = c.get(got.rows[r]), b = c.get(want.rows[r]);
      if (std::isnan(b)) {
        EXPECT_TRUE(std::isnan(a)) << c.name << " row " << r;
      } else {
        EXPECT_EQ(a, b) << c.name << " row " << r;
      }
    }
  }
}

// `sqlite3 STORE SQL`: its standard output, and a test failure if it did not succeed.
std::string Query(const std::string& store, const std::string& sql) {
  const auto run = RunProgram("sqlite3", {"-batch", store, sql});
  EXPECT_EQ(run.exit_code, 0) << sql << "\n" << run.err;
  EXPECT_EQ(run.err, "") << sql;
  return run.out;
}

TEST(FleetStore, ReadsBackWhatWasPutAndASecondWriteReplacesTheFirstWhole) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "fleet.sqlite").string();
  const HoleOutcome first = Hole("h1", 5);
  {
    FleetStore store(path);
    store.PutHole(first);
    store.PutHole(Hole("h2", 2));
  }
  FleetStore store(path);  // opened again: what is kept is in the file
  const std::vector<StoredHole> holes = store.Holes();
  ASSERT_EQ(holes.size(), 2u);
  EXPECT_EQ(holes[0].hole.id, "h1");
  EXPECT_EQ(holes[0].hole.rig, "D75K-1");
  EXPECT_EQ(holes[0].hole.bench, "1040");
  EXPECT_EQ(holes[0].hole.collar_east_ft, 1250.5);
  EXPECT_EQ(holes[0].hole.collar_north_ft, -80.25);
  EXPECT_EQ(holes[0].status, "ok");
  ExpectSameRows(*store.Observations("h1"), *first.observations);

  HoleOutcome again = Hole("h1", 3);
  again.steps = {{"observe", "skipped", "", 0, 0.0}, {"fit", "partial", "no record", 3, 2.5}};
  model::DrillModel fitted;
  model::Rock rock;
  rock.penetration_rate = {0.0289, 1.12, 0.65, {0.97, 14, 0.0, 0.041}};
  rock.disturbance_pressure = model::DisturbancePressureLaw{0.5, 0.75, {}};
  fitted.rocks["anvil_rock_sandstone"] = rock;
  again.fitted = fitted;
  store.PutHole(again);
  ExpectSameRows(*store.Observations("h1"), *again.observations);
  EXPECT_EQ(store.Holes().size(), 2u);
  EXPECT_EQ(store.Holes()[0].status, "partial");
  EXPECT_EQ(Query(path,
                  "SELECT COUNT(*) FROM observations WHERE hole = 'h1';"
                  "SELECT step || ':' || status FROM steps WHERE hole = 'h1' ORDER BY step;"
                  "SELECT name || '=' || value FROM fit_coefficients ORDER BY law, name;"
                  "SELECT r2 || ',' || observations || ',' || residual_sd_ln FROM fits "
                  "WHERE law = 'penetration_rate';"
                  "SELECT COUNT(*) FROM fits WHERE law = 'disturbance_pressure' AND r2 IS NULL;"),
            "3\nfit:partial\nobserve:skipped\na=0.5\nb=0.75\nK=0.0289\nx=1.12\ny=0.65\n"
            "0.97,14,0.041\n1\n");
  EXPECT_EQ(Query(path, "SELECT COUNT(*) FROM observations WHERE rpm_setpoint IS NULL"), "5\n");
}

TEST(FleetStore, AWriteThatFailsLeavesTheHoleAsItWas) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "fleet.sqlite").string();
  FleetStore store(path);
  const HoleOutcome kept = Hole("h1", 4);
  store.PutHole(kept);
  HoleOutcome bad = Hole("h1", 9);
  // Written after the hole's row and before its observations: the schema refuses the status.
  bad.steps = {{"observe", "finished", "", 0, 0.0}};
  EXPECT_THROW(store.PutHole(bad), InputError);
  ExpectSameRows(*store.Observations("h1"), *kept.observations);
  EXPECT_EQ(Query(path, "SELECT status || ',' || (SELECT COUNT(*) FROM steps) FROM holes"),
            "ok,1\n");
  store.PutHole(Hole("h2", 1));  // the store is still usable
  EXPECT_EQ(store.Holes().size(), 2u);
}

TEST(FleetStore, RefusesFilesThatAreNotAStoreAndLeavesThemUntouched) {
  const testing::TempDir dir;
  const std::string text = dir.Write("notes.sqlite", "hole 1: anvil rock\n");
  const std::string other = (dir.path() / "other.sqlite").string();
  Query(other, "CREATE TABLE t (x); INSERT INTO t VALUES (1)");
  const std::string newer = (dir.path() / "newer.sqlite").string();
  { FleetStore made(newer); }
  Query(newer, "PRAGMA user_version = 2");
  const std::string damaged = (dir.path() / "damaged.sqlite").string();
  { FleetStore made(damaged); }
  Query(damaged, "DROP VIEW wear_alarms; DROP TABLE bench_map");
  const auto message = [](const std::string& path) {
    try {
      FleetStore store(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const auto& [path, expected] :
       {std::pair{text, "expected an SQLite database (a drillkit fleet store)"},
        std::pair{other, "got another SQLite database"},
        std::pair{newer, "user_version 2: expected a fleet store of version 1"},
        std::pair{damaged,
                  "tables: expected this drillkit's fleet store schema (docs/store.md), "
                  "without bench_map"},
        std::pair{dir.path().string(), "expected a fleet store file, got a folder"}}) {
    const std::string before = ReadText(path);
    EXPECT_THAT(message(path), HasSubstr(expected)) << path;
    EXPECT_EQ(ReadText(path), before) << path;
  }
  EXPECT_EQ(Query(other, "SELECT x FROM t"), "1\n");
}

// The ```sql block after `heading` in docs/store.md, each statement with comments dropped
// and its white space made single spaces.
std::vector<std::string> Statements(const std::string& text) {
  std::string plain = std::regex_replace(std::regex_replace(text, std::regex("/\\*[^*]*\\*/"), ""),
                                         std::regex("--[^\n]*"), "");
  plain = std::regex_replace(plain, std::regex("\\s+"), " ");
  std::vector<std::string> statements;
  std::stringstream split(plain);
  for (std::string s; std::getline(split, s, ';');) {
    s = std::regex_replace(s, std::regex("^ +| +$"), "");
    if (!s.empty()) statements.push_back(s);
  }
  return statements;
}

std::string DocBlock(const std::string& heading) {
  const std::string doc = ReadText(SourcePath("docs/store.md"));
  const auto at = doc.find("\n## " + heading + "\n");
  EXPECT_NE(at, std::string::npos) << heading;
  const auto open = doc.find("```sql\n", at);
  const auto close = doc.find("```", open + 7);
  return doc.substr(open + 7, close - open - 7);
}

TEST(FleetStore, SchemaIsTheOneDocsStoreMdShows) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "fleet.sqlite").string();
  { FleetStore made(path); }
  const std::vector<std::string> documented = Statements(DocBlock("The schema"));
  EXPECT_GE(documented.size(), 9u);
  EXPECT_EQ(Statements(Query(path, ".schema")), documented);
  EXPECT_EQ(Query(path, "PRAGMA application_id; PRAGMA user_version"), "1146244171\n1\n");
}

TEST(FleetStore, DocsStoreMdQueriesRunOnAStore) {
  const testing::TempDir dir;
  const std::string path = (dir.path() / "fleet.sqlite").string();
  FleetStore store(path);
  for (int h = 1; h <= 3; ++h) store.PutHole(Hole("h" + std::to_string(h), 4));
  pipeline::FleetTrack track;
  pipeline::RockTrack rock{"lawson_shale", {}, {"h3"}};
  for (int h = 1; h <= 3; ++h) {
    regression::TrackPoint p;
    p.hole = {"h" + std::to_string(h), std::log(0.33) - 0.05 * (h - 1), 0.01, 2};
    p.level = p.hole.ln_k;
    p.alarm = h == 3;
    rock.points.push_back(p);
  }
  track.bits.push_back({"D75K-1", "Q2J-7", {"h1", "h2", "h3"}, {rock}});
  track.skipped = {"rock granite: not in the model, not tracked"};
  track.benches = {
      {"1040",
       {{"h2", 40.0, 15.0, "lawson_shale", 0.75, 0.5}, {"h1", 20.0, 15.0, "", 0.0, std::nan("")}}}};
  store.PutTrack(track, regression::TrackSettings{}, "model.json");
  const std::vector<std::string> queries = Statements(DocBlock("Queries"));
  ASSERT_EQ(queries.size(), 6u);
  EXPECT_EQ(Query(path, queries[0]), "D75K-1|Q2J-7|3|0\n");
  // Rows 0 and 2 of each hole are anvil rock: R 150 and 152 ft/hr, W 1201.5 and 1203.5 psi.
  EXPECT_THAT(Query(path, queries[1]), HasSubstr("1040|anvil_rock_sandstone|151.0|1202.5"));
  EXPECT_EQ(Query(path, queries[2]), "");  // no fit step ran
  EXPECT_EQ(Query(path, queries[3]), "");
  // 0.33 exp(-0.1) = 0.2985963...
  const std::string alarms = Query(path, queries[4]);
  EXPECT_THAT(alarms, HasSubstr("D75K-1|Q2J-7|lawson_shale|h3|0.298596"));
  EXPECT_EQ(testing::LineCount(alarms), 1);
  EXPECT_EQ(Query(path, queries[5]), "1040|h1|20.0|15.0||\n1040|h2|40.0|15.0|lawson_shale|0.5\n");
  EXPECT_EQ(Query(path, "SELECT what FROM track_skipped"),
            "rock granite: not in the model, not tracked\n");
}

}  // namespace
}  // namespace drillkit::store

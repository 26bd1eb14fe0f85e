#include "store/fleet_store.h"

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "acquisition/quantity.h"
#include "core/error.h"

namespace drillkit::store {
namespace {

// "DRLK": the application id (PRAGMA application_id) that marks an SQLite file as a fleet
// store.
constexpr int kApplicationId = 0x44524C4B;

// The observations' number columns for every pairing of W and rotation quantities, each
// named once, in the CSV's order: a table of one fleet holds feed_psi for a rig's pressure
// logs and wob_klbf for a load cell's, each row filling its own.
std::vector<regression::ObservationNumberColumn> AllNumberColumns() {
  using acquisition::Quantity;
  std::vector<regression::ObservationNumberColumn> all;
  std::set<std::string> named;
  for (const Quantity w : {Quantity::kFeedPressure, Quantity::kWeightOnBit}) {
    for (const Quantity rotation : {Quantity::kRotationPressure, Quantity::kTorque}) {
      for (regression::ObservationNumberColumn& c : regression::NumberColumns({w, rotation})) {
        if (named.insert(c.name).second) all.push_back(std::move(c));
      }
    }
  }
  return all;
}

std::string Schema() {
  std::string observations =
      "CREATE TABLE observations (\n"
      "  hole TEXT NOT NULL REFERENCES holes (hole),\n"
      "  row INTEGER NOT NULL,\n"
      "  log TEXT NOT NULL,\n"
      "  test INTEGER NOT NULL,\n"
      "  stepped TEXT NOT NULL,\n"
      "  rock TEXT NOT NULL,\n";
  for (const regression::ObservationNumberColumn& c : AllNumberColumns()) {
    observations += "  " + c.name + (c.whole ? " INTEGER,\n" : " REAL,\n");
  }
  observations += "  PRIMARY KEY (hole, row)\n) STRICT;\n";
  return "CREATE TABLE holes (\n"
         "  hole TEXT PRIMARY KEY,\n"
         "  drilling_order INTEGER NOT NULL,\n"
         "  log TEXT NOT NULL,\n"
         "  channels TEXT NOT NULL,\n"
         "  strata TEXT NOT NULL,\n"
         "  rig TEXT NOT NULL,\n"
         "  bit TEXT NOT NULL,\n"
         "  bench TEXT NOT NULL,\n"
         "  collar_east_ft REAL,\n"
         "  collar_north_ft REAL,\n"
         "  status TEXT NOT NULL CHECK (status IN ('ok', 'partial', 'failed')),\n"
         "  w_quantity TEXT,\n"
         "  rotation_quantity TEXT,\n"
         "  stored_utc TEXT NOT NULL\n"
         ") STRICT;\n"
         "CREATE TABLE steps (\n"
         "  hole TEXT NOT NULL REFERENCES holes (hole),\n"
         "  step TEXT NOT NULL CHECK (step IN ('observe', 'fit', 'validate', 'recognize')),\n"
         "  status TEXT NOT NULL CHECK (status IN ('ok', 'skipped', 'partial', 'failed')),\n"
         "  reason TEXT NOT NULL,\n"
         "  exit_code INTEGER NOT NULL,\n"
         "  seconds REAL NOT NULL,\n"
         "  PRIMARY KEY (hole, step)\n"
         ") STRICT;\n" +
         observations +
         "CREATE TABLE fits (\n"
         "  hole TEXT NOT NULL REFERENCES holes (hole),\n"
         "  rock TEXT NOT NULL,\n"
         "  law TEXT NOT NULL CHECK (law IN ('penetration_rate', 'disturbance_pressure', "
         "'warren')),\n"
         "  r2 REAL,\n"
         "  observations INTEGER,\n"
         "  discarded_fraction REAL,\n"
         "  residual_sd_ln REAL,\n"
         "  PRIMARY KEY (hole, rock, law)\n"
         ") STRICT;\n"
         "CREATE TABLE fit_coefficients (\n"
         "  hole TEXT NOT NULL,\n"
         "  rock TEXT NOT NULL,\n"
         "  law TEXT NOT NULL,\n"
         "  name TEXT NOT NULL,\n"
         "  value REAL NOT NULL,\n"
         "  PRIMARY KEY (hole, rock, law, name),\n"
         "  FOREIGN KEY (hole, rock, law) REFERENCES fits (hole, rock, law)\n"
         ") STRICT;\n"
         "CREATE TABLE recognized_layers (\n"
         "  hole TEXT NOT NULL REFERENCES holes (hole),\n"
         "  layer INTEGER NOT NULL,\n"
         "  top_ft REAL NOT NULL,\n"
         "  bottom_ft REAL NOT NULL,\n"
         "  rock TEXT NOT NULL,\n"
         "  confidence REAL,\n"
         "  top_sd_ft REAL NOT NULL,\n"
         "  PRIMARY KEY (hole, layer)\n"
         ") STRICT;\n"
         "CREATE TABLE track_runs (\n"
         "  run INTEGER PRIMARY KEY,\n"
         "  stored_utc TEXT NOT NULL,\n"
         "  model TEXT NOT NULL,\n"
         "  process_sd_ln REAL NOT NULL,\n"
         "  hole_sd_ln REAL NOT NULL,\n"
         "  cusum_k REAL NOT NULL,\n"
         "  cusum_h REAL NOT NULL,\n"
         "  min_observations INTEGER NOT NULL\n"
         ") STRICT;\n"
         "CREATE TABLE track (\n"
         "  run INTEGER NOT NULL REFERENCES track_runs (run),\n"
         "  rig TEXT NOT NULL,\n"
         "  bit TEXT NOT NULL,\n"
         "  rock TEXT NOT NULL,\n"
         "  hole TEXT NOT NULL REFERENCES holes (hole),\n"
         "  place INTEGER NOT NULL,\n"
         "  observations INTEGER NOT NULL,\n"
         "  ln_k REAL NOT NULL,\n"
         "  se REAL NOT NULL,\n"
         "  level REAL NOT NULL,\n"
         "  level_sd REAL NOT NULL,\n"
         "  z REAL NOT NULL,\n"
         "  cusum REAL NOT NULL,\n"
         "  alarm INTEGER NOT NULL CHECK (alarm IN (0, 1)),\n"
         "  PRIMARY KEY (run, rig, bit, rock, hole)\n"
         ") STRICT;\n"
         "CREATE TABLE bench_map (\n"
         "  run INTEGER NOT NULL REFERENCES track_runs (run),\n"
         "  bench TEXT NOT NULL,\n"
         "  hole TEXT NOT NULL REFERENCES holes (hole),\n"
         "  collar_east_ft REAL NOT NULL,\n"
         "  collar_north_ft REAL NOT NULL,\n"
         "  rock TEXT NOT NULL,\n"
         "  rock_share REAL NOT NULL,\n"
         "  drillability_in_per_rev_per_kpsi REAL,\n"
         "  PRIMARY KEY (run, hole)\n"
         ") STRICT;\n"
         "CREATE TABLE track_skipped (\n"
         "  run INTEGER NOT NULL REFERENCES track_runs (run),\n"
         "  what TEXT NOT NULL\n"
         ") STRICT;\n"
         "CREATE VIEW wear_alarms AS\n"
         "  SELECT rig, bit, rock, hole, place, exp(ln_k) AS k, exp(level) AS k_level, cusum\n"
         "  FROM track WHERE alarm = 1 ORDER BY rig, bit, rock, place;\n";
}

// The tables a hole's rows are in, children before the parent.
constexpr const char* kHoleTables[] = {"fit_coefficients", "fits", "observations", "steps",
                                       "recognized_layers"};

std::string WorstStatus(const std::vector<StepOutcome>& steps) {
  std::string worst = "ok";
  for (const StepOutcome& s : steps) {
    if (s.status == "failed") return "failed";
    if (s.status == "partial") worst = "partial";
  }
  return worst;
}

}  // namespace

struct Connection {
  sqlite3* handle = nullptr;
  std::string path;

  ~Connection() { sqlite3_close_v2(handle); }

  [[noreturn]] void Fail(const std::string& doing) const {
    const int code = sqlite3_extended_errcode(handle);
    if ((code & 0xff) == SQLITE_NOTADB) {
      throw InputError(path, "", "expected an SQLite database (a drillkit fleet store)");
    }
    throw InputError(path, doing,
                     std::string("expected a fleet store it can ") +
                         (doing == "reading" ? "read" : "write") +
                         " (SQLite: " + sqlite3_errmsg(handle) + ")");
  }

  void Execute(const std::string& sql, const std::string& doing = "writing") {
    if (sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) Fail(doing);
  }
};

namespace {

// A prepared statement: bind from 1, step, read columns from 0.
class Statement {
 public:
  Statement(const Connection& db, const std::string& sql, const std::string& doing)
      : db_(db), doing_(doing) {
    if (sqlite3_prepare_v2(db_.handle, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) {
      db_.Fail(doing_);
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int at, const std::string& text) {
    return Check(sqlite3_bind_text(statement_, at, text.c_str(), static_cast<int>(text.size()),
                                   SQLITE_TRANSIENT));
  }
  Statement& Bind(int at, int value) { return Check(sqlite3_bind_int(statement_, at, value)); }
  // NaN (unknown) is NULL.
  Statement& Bind(int at, double value) {
    return Check(std::isfinite(value) ? sqlite3_bind_double(statement_, at, value)
                                      : sqlite3_bind_null(statement_, at));
  }
  Statement& Bind(int at, const std::optional<double>& value) {
    return Bind(at, value ? *value : std::nan(""));
  }
  Statement& Bind(int at, const std::optional<int>& value) {
    return value ? Bind(at, *value) : Check(sqlite3_bind_null(statement_, at));
  }
  Statement& Bind(int at, const std::optional<std::string>& text) {
    return text ? Bind(at, *text) : Check(sqlite3_bind_null(statement_, at));
  }
  // Each value to its place, from 1.
  template <typename... Values>
  Statement& BindAll(const Values&... values) {
    int at = 0;
    (Bind(++at, values), ...);
    return *this;
  }

  // Runs a statement that returns no rows, and makes it ready to run again.
  void Run() {
    if (sqlite3_step(statement_) != SQLITE_DONE) db_.Fail(doing_);
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  // The next row, false after the last.
  bool Next() {
    const int rc = sqlite3_step(statement_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) db_.Fail(doing_);
    return false;
  }

  bool IsNull(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }
  std::string Text(int column) const {
    const unsigned char* text = sqlite3_column_text(statement_, column);
    return text ? reinterpret_cast<const char*>(text) : "";
  }
  int Int(int column) const { return sqlite3_column_int(statement_, column); }
  // NULL (unknown) is NaN.
  double Real(int column) const {
    return IsNull(column) ? std::nan("") : sqlite3_column_double(statement_, column);
  }

 private:
  Statement& Check(int rc) {
    if (rc != SQLITE_OK) db_.Fail(doing_);
    return *this;
  }
  const Connection& db_;
  std::string doing_;
  sqlite3_stmt* statement_ = nullptr;
};

int IntPragma(const Connection& db, const std::string& name) {
  Statement pragma(db, "PRAGMA " + name, "reading");
  return pragma.Next() ? pragma.Int(0) : 0;
}

// BEGIN IMMEDIATE (a writer's; or `begin`) ... COMMIT, rolled back when left by an exception.
class Transaction {
 public:
  explicit Transaction(Connection& db, const std::string& begin = "BEGIN IMMEDIATE") : db_(db) {
    db_.Execute(begin);
  }
  ~Transaction() {
    if (!committed_) sqlite3_exec(db_.handle, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    db_.Execute("COMMIT");
    committed_ = true;
  }

 private:
  Connection& db_;
  bool committed_ = false;
};

void PutLaw(Connection& db,
            const std::string& hole,
            const std::string& rock,
            const std::string& law,
            const model::FitStats& fit,
            const std::vector<std::pair<std::string, double>>& coefficients) {
  Statement(db,
            "INSERT INTO fits (hole, rock, law, r2, observations, discarded_fraction, "
            "residual_sd_ln) VALUES (?, ?, ?, ?, ?, ?, ?)",
            "writing")
      .BindAll(hole, rock, law, fit.r2, fit.observations, fit.discarded_fraction,
               fit.residual_sd_ln)
      .Run();
  Statement insert(
      db, "INSERT INTO fit_coefficients (hole, rock, law, name, value) VALUES (?, ?, ?, ?, ?)",
      "writing");
  for (const auto& [name, value] : coefficients) {
    insert.BindAll(hole, rock, law, name, value).Run();
  }
}

}  // namespace

FleetStore::FleetStore(const std::string& path) : path_(path), db_(std::make_unique<Connection>()) {
  db_->path = path;
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(path, "", "expected a fleet store file, got a folder");
  }
  if (sqlite3_open_v2(path.c_str(), &db_->handle, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK) {
    db_->Fail("opening");
  }
  sqlite3_busy_timeout(db_->handle, 60000);
  db_->Execute("PRAGMA foreign_keys = ON", "opening");
  const auto check = [&] {
    const int application = IntPragma(*db_, "application_id");
    const int version = IntPragma(*db_, "user_version");
    if (application == kApplicationId) {
      if (version != kStoreVersion) {
        throw InputError(path, "user_version " + std::to_string(version),
                         "expected a fleet store of version " + std::to_string(kStoreVersion) +
                             " (this drillkit's)");
      }
      // Every table and view the schema makes, so that a damaged store is named here and
      // not by the first write that misses one.
      const std::string schema = Schema();
      const std::regex created("CREATE (TABLE|VIEW) (\\w+)");
      for (auto it = std::sregex_iterator(schema.begin(), schema.end(), created);
           it != std::sregex_iterator(); ++it) {
        Statement find(*db_, "SELECT 1 FROM sqlite_master WHERE name = ?", "reading");
        if (!find.BindAll((*it)[2].str()).Next()) {
          throw InputError(path, (*it)[1].str() == "TABLE" ? "tables" : "views",
                           "expected this drillkit's fleet store schema (docs/store.md), "
                           "without " +
                               (*it)[2].str());
        }
      }
      return true;
    }
    if (application != 0 || IntPragma(*db_, "schema_version") != 0) {
      throw InputError(path, "",
                       "expected a drillkit fleet store (or no file), got another SQLite database");
    }
    return false;
  };
  {
    // The header's fields read in one transaction: another process may be making the store.
    Transaction read(*db_, "BEGIN");
    const bool store = check();
    read.Commit();
    if (store) return;
  }
  // An empty database: make the tables, unless another process made them first.
  Transaction transaction(*db_);
  if (check()) return;
  db_->Execute(Schema());
  db_->Execute("PRAGMA application_id = " + std::to_string(kApplicationId));
  db_->Execute("PRAGMA user_version = " + std::to_string(kStoreVersion));
  transaction.Commit();
}

FleetStore::~FleetStore() = default;

void FleetStore::PutHole(const HoleOutcome& outcome) {
  const pipeline::Hole& h = outcome.hole;
  Transaction transaction(*db_);
  for (const char* table : kHoleTables) {
    Statement(*db_, std::string("DELETE FROM ") + table + " WHERE hole = ?", "writing")
        .BindAll(h.id)
        .Run();
  }
  Statement upsert(*db_,
                   "INSERT INTO holes (hole, drilling_order, log, channels, strata, rig, bit, "
                   "bench, collar_east_ft, collar_north_ft, status, w_quantity, "
                   "rotation_quantity, stored_utc) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                   "?, strftime('%Y-%m-%dT%H:%M:%fZ', 'now')) ON CONFLICT (hole) DO UPDATE SET "
                   "drilling_order = excluded.drilling_order, log = excluded.log, channels = "
                   "excluded.channels, strata = excluded.strata, rig = excluded.rig, bit = "
                   "excluded.bit, bench = excluded.bench, collar_east_ft = "
                   "excluded.collar_east_ft, collar_north_ft = excluded.collar_north_ft, status "
                   "= excluded.status, w_quantity = excluded.w_quantity, rotation_quantity = "
                   "excluded.rotation_quantity, stored_utc = excluded.stored_utc",
                   "writing");
  std::optional<std::string> w_quantity, rotation_quantity;
  if (outcome.observations) {
    w_quantity = acquisition::QuantityName(outcome.observations->quantities.w);
    rotation_quantity = acquisition::QuantityName(outcome.observations->quantities.rotation);
  }
  upsert
      .BindAll(h.id, outcome.drilling_order, h.log, h.channels, h.strata, h.rig, h.bit, h.bench,
               h.collar_east_ft, h.collar_north_ft, WorstStatus(outcome.steps), w_quantity,
               rotation_quantity)
      .Run();
  Statement step(*db_,
                 "INSERT INTO steps (hole, step, status, reason, exit_code, seconds) VALUES (?, "
                 "?, ?, ?, ?, ?)",
                 "writing");
  for (const StepOutcome& s : outcome.steps) {
    step.BindAll(h.id, s.step, s.status, s.reason, s.exit_code, s.seconds).Run();
  }
  if (outcome.observations) {
    const regression::ObservationTable& table = *outcome.observations;
    const std::vector<regression::ObservationNumberColumn> columns =
        regression::NumberColumns(table.quantities);
    std::string names = "hole, row, log, test, stepped, rock";
    std::string places = "?, ?, ?, ?, ?, ?";
    for (const regression::ObservationNumberColumn& c : columns) {
      names += ", " + c.name;
      places += ", ?";
    }
    Statement insert(*db_, "INSERT INTO observations (" + names + ") VALUES (" + places + ")",
                     "writing");
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const regression::Observation& o = table.rows[r];
      insert.BindAll(h.id, static_cast<int>(r), table.logs[r], o.state.test, o.state.stepped,
                     o.rock);
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const double v = columns[c].get(o);
        const int at = static_cast<int>(c) + 7;
        if (columns[c].whole) {
          insert.Bind(at, static_cast<int>(v));
        } else {
          insert.Bind(at, v);
        }
      }
      insert.Run();
    }
  }
  if (outcome.recognized) {
    Statement layer(*db_,
                    "INSERT INTO recognized_layers (hole, layer, top_ft, bottom_ft, rock, "
                    "confidence, top_sd_ft) VALUES (?, ?, ?, ?, ?, ?, ?)",
                    "writing");
    const std::vector<model::Layer>& layers = outcome.recognized->layers();
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const model::Layer& y = layers[l];
      layer
          .BindAll(h.id, static_cast<int>(l), y.top_ft, y.bottom_ft, y.rock_id, y.confidence,
                   y.top_sd_ft)
          .Run();
    }
  }
  if (outcome.fitted) {
    for (const auto& [id, rock] : outcome.fitted->rocks) {
      const model::PenetrationRateLaw& r = rock.penetration_rate;
      PutLaw(*db_, h.id, id, "penetration_rate", r.fit, {{"K", r.K}, {"x", r.x}, {"y", r.y}});
      if (const auto& d = rock.disturbance_pressure) {
        PutLaw(*db_, h.id, id, "disturbance_pressure", d->fit, {{"a", d->a}, {"b", d->b}});
      }
      if (const auto& w = rock.warren) {
        PutLaw(*db_, h.id, id, "warren", w->fit, {{"K1", w->K1}, {"K2", w->K2}});
      }
    }
  }
  transaction.Commit();
}

std::vector<StoredHole> FleetStore::Holes() const {
  Statement select(*db_,
                   "SELECT hole, drilling_order, log, channels, strata, rig, bit, bench, "
                   "collar_east_ft, collar_north_ft, status FROM holes ORDER BY drilling_order, "
                   "hole",
                   "reading");
  std::vector<StoredHole> holes;
  while (select.Next()) {
    StoredHole s;
    s.hole.id = select.Text(0);
    s.drilling_order = select.Int(1);
    s.hole.log = select.Text(2);
    s.hole.channels = select.Text(3);
    s.hole.strata = select.Text(4);
    s.hole.rig = select.Text(5);
    s.hole.bit = select.Text(6);
    s.hole.bench = select.Text(7);
    if (!select.IsNull(8)) s.hole.collar_east_ft = select.Real(8);
    if (!select.IsNull(9)) s.hole.collar_north_ft = select.Real(9);
    s.status = select.Text(10);
    holes.push_back(std::move(s));
  }
  return holes;
}

std::optional<regression::ObservationTable> FleetStore::Observations(
    const std::string& hole) const {
  Statement quantities(*db_, "SELECT w_quantity, rotation_quantity FROM holes WHERE hole = ?",
                       "reading");
  quantities.BindAll(hole);
  if (!quantities.Next() || quantities.IsNull(0)) return std::nullopt;
  regression::ObservationTable table;
  const auto quantity = [&](int column) {
    const auto q = acquisition::QuantityFromName(quantities.Text(column));
    if (!q) {
      throw InputError(path_, "holes." + hole,
                       "expected a quantity name, got \"" + quantities.Text(column) + "\"");
    }
    return *q;
  };
  table.quantities = {quantity(0), quantity(1)};
  const std::vector<regression::ObservationNumberColumn> columns =
      regression::NumberColumns(table.quantities);
  std::string names = "log, test, stepped, rock";
  for (const regression::ObservationNumberColumn& c : columns) names += ", " + c.name;
  Statement select(*db_, "SELECT " + names + " FROM observations WHERE hole = ? ORDER BY row",
                   "reading");
  select.BindAll(hole);
  while (select.Next()) {
    regression::Observation o;
    table.logs.push_back(select.Text(0));
    o.state.test = select.Int(1);
    o.state.stepped = select.Text(2);
    o.rock = select.Text(3);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      columns[c].set(o, select.Real(static_cast<int>(c) + 4));
    }
    table.rows.push_back(std::move(o));
  }
  return table;
}

std::optional<model::Strata> FleetStore::Recognized(const std::string& hole) const {
  Statement select(*db_,
                   "SELECT top_ft, bottom_ft, rock, confidence, top_sd_ft FROM recognized_layers "
                   "WHERE hole = ? ORDER BY layer",
                   "reading");
  select.BindAll(hole);
  std::vector<model::Layer> layers;
  while (select.Next()) {
    model::Layer layer;
    layer.top_ft = select.Real(0);
    layer.bottom_ft = select.Real(1);
    layer.rock_id = select.Text(2);
    if (!select.IsNull(3)) layer.confidence = select.Real(3);
    layer.top_sd_ft = select.Real(4);
    layers.push_back(std::move(layer));
  }
  if (layers.empty()) return std::nullopt;
  try {
    return model::Strata(std::move(layers));
  } catch (const Error& e) {
    throw InputError(path_, "recognized_layers of " + hole,
                     std::string("expected a rock column (") + e.what() + ")");
  }
}

void FleetStore::PutTrack(const pipeline::FleetTrack& track,
                          const regression::TrackSettings& settings,
                          const std::string& model_path) {
  Transaction transaction(*db_);
  db_->Execute(
      "DELETE FROM track; DELETE FROM bench_map; DELETE FROM track_skipped; DELETE FROM "
      "track_runs");
  Statement(*db_,
            "INSERT INTO track_runs (run, stored_utc, model, process_sd_ln, hole_sd_ln, cusum_k, "
            "cusum_h, min_observations) VALUES (1, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), ?, ?, "
            "?, ?, ?, ?)",
            "writing")
      .BindAll(model_path, settings.process_sd_ln, settings.hole_sd_ln, settings.cusum_k,
               settings.cusum_h, settings.min_observations)
      .Run();
  Statement point(*db_,
                  "INSERT INTO track (run, rig, bit, rock, hole, place, observations, ln_k, se, "
                  "level, level_sd, z, cusum, alarm) VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                  "?, ?)",
                  "writing");
  for (const pipeline::BitTrack& b : track.bits) {
    for (const pipeline::RockTrack& r : b.rocks) {
      for (std::size_t i = 0; i < r.points.size(); ++i) {
        const regression::TrackPoint& p = r.points[i];
        point
            .BindAll(b.rig, b.bit, r.rock, p.hole.hole, static_cast<int>(i) + 1,
                     p.hole.observations, p.hole.ln_k, p.hole.se, p.level, p.level_sd, p.z, p.cusum,
                     p.alarm ? 1 : 0)
            .Run();
      }
    }
  }
  Statement mapped(*db_,
                   "INSERT INTO bench_map (run, bench, hole, collar_east_ft, collar_north_ft, "
                   "rock, rock_share, drillability_in_per_rev_per_kpsi) VALUES (1, ?, ?, ?, ?, ?, "
                   "?, ?)",
                   "writing");
  for (const pipeline::BenchMap& b : track.benches) {
    for (const pipeline::MapHole& h : b.holes) {
      mapped
          .BindAll(b.bench, h.hole, h.east_ft, h.north_ft, h.rock, h.rock_share,
                   h.drillability_in_per_rev_per_kpsi)
          .Run();
    }
  }
  Statement skipped(*db_, "INSERT INTO track_skipped (run, what) VALUES (1, ?)", "writing");
  for (const std::string& what : track.skipped) skipped.Bind(1, what).Run();
  transaction.Commit();
}

}  // namespace drillkit::store

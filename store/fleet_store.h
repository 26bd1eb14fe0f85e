#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/drill_model.h"
#include "model/strata.h"
#include "pipeline/batch_manifest.h"
#include "pipeline/track_fleet.h"
#include "regression/observation_table.h"
#include "regression/track.h"

namespace drillkit::store {

// The fleet store: one SQLite file that holds a fleet's holes, what batch ran for each, their
// observations and fitted laws, and the latest track with its wear alarms, so that a fleet's
// history is queried with SQL (docs/store.md has the schema, which a test holds to the file).
// Every write is one transaction: a hole is in the store whole or not at all, whatever stops
// the process, and writing a hole again replaces it.
inline constexpr int kStoreVersion = 1;  // PRAGMA user_version of a drillkit fleet store

// What batch ran for a hole: a step's status (ok, skipped, partial, failed), why it ran, its
// exit code and wall time.
struct StepOutcome {
  std::string step, status, reason;
  int exit_code = 0;
  double seconds = 0.0;
};

// One hole as batch leaves it: its manifest entry and place in drilling order (from 0), its
// steps, and what they made (observations when observe ran, the laws when fit ran, the rock
// column when recognize ran).
struct HoleOutcome {
  pipeline::Hole hole;
  int drilling_order = 0;
  std::vector<StepOutcome> steps;
  std::optional<regression::ObservationTable> observations;
  std::optional<model::DrillModel> fitted;
  std::optional<model::Strata> recognized;
};

// A hole the store holds, with its status: ok, partial or failed (the worst of its steps).
struct StoredHole {
  pipeline::Hole hole;
  int drilling_order = 0;
  std::string status;
};

// The SQLite connection a store holds (fleet_store.cc).
struct Connection;

class FleetStore {
 public:
  // Opens the store at `path`, or makes one (with its tables) where no file is. Throws
  // drillkit::InputError naming `path` for a file that is not an SQLite database, a database
  // that is not a drillkit fleet store, a store of another version, or a store that cannot be
  // written. Writers in other processes are waited for (up to a minute).
  explicit FleetStore(const std::string& path);
  ~FleetStore();
  FleetStore(const FleetStore&) = delete;
  FleetStore& operator=(const FleetStore&) = delete;

  const std::string& path() const { return path_; }

  // One transaction: the hole's row, steps, observations and laws replace any the store held.
  void PutHole(const HoleOutcome& outcome);

  // The holes in drilling order (a hole written by two manifests: its latest place).
  std::vector<StoredHole> Holes() const;

  // The hole's observations, as batch read them from its observe step; none when the store
  // holds none for it.
  std::optional<regression::ObservationTable> Observations(const std::string& hole) const;

  // The rock column batch's recognize step found for the hole; none when the store holds none.
  std::optional<model::Strata> Recognized(const std::string& hole) const;

  // One transaction: the track, its settings and the model it held, replacing the last.
  void PutTrack(const pipeline::FleetTrack& track,
                const regression::TrackSettings& settings,
                const std::string& model_path);

 private:
  std::string path_;
  std::unique_ptr<Connection> db_;
};

}  // namespace drillkit::store

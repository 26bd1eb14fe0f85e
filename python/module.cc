// The `drillkit` Python module's compiled half: each function is one call into the library
// stages the CLI runs; arrays cross as NumPy arrays that own the library's vectors (no copy
// out), and columns come in as NumPy views where their layout allows. drillkit's errors
// arrive as drillkit.InputError, drillkit.NoResultError or drillkit.Error carrying the
// CLI's one-line message. python/drillkit/__init__.py makes DataFrames of the columns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "acquisition/channel_map.h"
#include "acquisition/recording.h"
#include "control/loop.h"
#include "core/error.h"
#include "core/number_format.h"
#include "core/version.h"
#include "model/model_file.h"
#include "model/strata.h"
#include "pipeline/actuators.h"
#include "pipeline/fitted_model.h"
#include "pipeline/observe_logs.h"
#include "regression/analysis_series.h"
#include "regression/observation_table.h"
#include "regression/rock_fits.h"
#include "sim/scenario_file.h"
#include "sim/simulation.h"

namespace py = pybind11;

namespace drillkit::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A NumPy array that owns `values` (moved, not copied).
py::array_t<double> Array(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), owner);
}

// Columns in order, as the DataFrame shows them: name to a NumPy array or a list of str.
using Columns = std::vector<std::pair<std::string, py::object>>;

nlohmann::json Json(const py::handle& object) {
  return nlohmann::json::parse(
      py::module_::import("json").attr("dumps")(object).cast<std::string>());
}

py::object Python(const nlohmann::json& document) {
  return py::module_::import("json").attr("loads")(document.dump());
}

// A str or an os.PathLike as a path; none for anything else.
std::optional<std::string> PathOf(const py::handle& object) {
  if (py::isinstance<py::str>(object)) return object.cast<std::string>();
  if (py::hasattr(object, "__fspath__")) {
    return py::module_::import("os").attr("fspath")(object).cast<std::string>();
  }
  return std::nullopt;
}

// A model given as a path or as a dict of the drillkit.model/1 document (validated alike).
model::DrillModel ModelOf(const py::handle& model) {
  if (const auto path = PathOf(model)) return model::ReadModelFile(*path);
  return model::ModelFromJson(Json(model), "model");
}

std::string Where(const py::handle& model) {
  return PathOf(model).value_or("model");
}

py::dict ReadRecording(const std::string& path, const std::string& map_path, bool watch_health) {
  const std::string map_file = acquisition::ResolveChannelMap(path, map_path);
  acquisition::ReaderOptions options;
  options.watch_health = watch_health;
  acquisition::RecordingReader reader(path, acquisition::ReadChannelMap(map_file), map_file, {},
                                      "read_recording", options);
  const std::size_t channels = reader.channels().size();
  std::vector<double> index;
  std::vector<std::vector<double>> values(channels);
  std::vector<double> bit_depth, hole_depth, on_bottom;
  acquisition::Block block;
  while (reader.Next(block)) {
    index.insert(index.end(), block.index.begin(), block.index.end());
    for (std::size_t c = 0; c < channels; ++c) {
      values[c].insert(values[c].end(), block.channels[c].begin(), block.channels[c].end());
    }
    if (reader.has_depth()) {
      bit_depth.insert(bit_depth.end(), block.bit_depth_ft.begin(), block.bit_depth_ft.end());
      hole_depth.insert(hole_depth.end(), block.hole_depth_ft.begin(), block.hole_depth_ft.end());
      for (const bool b : block.on_bottom) on_bottom.push_back(b ? 1.0 : 0.0);
    }
  }
  py::list channel_list;
  for (std::size_t c = 0; c < channels; ++c) {
    const acquisition::OutputChannel& out = reader.channels()[c];
    py::list spans;
    for (const acquisition::InvalidSpan& s : reader.health()[c].spans()) {
      spans.append(py::make_tuple(s.start_s, s.end_s));
    }
    channel_list.append(py::dict(
        py::arg("name") = out.name, py::arg("quantity") = std::string(QuantityName(out.quantity)),
        py::arg("unit") = out.unit, py::arg("values") = Array(std::move(values[c])),
        py::arg("invalid_spans") = spans));
  }
  py::dict result;
  result["path"] = path;
  result["format"] = reader.info().format;
  result["sample_rate_hz"] = reader.info().sample_rate_hz;
  result["index_name"] = reader.info().depth_indexed ? "depth_ft" : "time_s";
  result["index"] = Array(std::move(index));
  result["channels"] = channel_list;
  result["warnings"] = reader.warnings();
  if (reader.has_depth()) {
    result["depth_source"] = acquisition::DepthSourceText(reader.depth_source());
    result["bit_depth_ft"] = Array(std::move(bit_depth));
    result["hole_depth_ft"] = Array(std::move(hole_depth));
    result["on_bottom"] = Array(std::move(on_bottom));
  }
  return result;
}

py::dict Derive(const std::string& path, const std::string& map_path, const py::object& model) {
  regression::SeriesSettings settings;
  if (!model.is_none()) settings.friction = ModelOf(model).rotation_friction;
  const regression::AnalysisSeries s = regression::DeriveSeriesOfFile(path, map_path, settings);
  const std::size_t n = s.rows.size();
  using Row = regression::SeriesRow;
  const auto column = [&](double Row::*field) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = s.rows[i].*field;
    return Array(std::move(v));
  };
  Columns columns = {{"time_s", column(&Row::time_s)},
                     {"depth_ft", column(&Row::depth_ft)},
                     {"hole_depth_ft", column(&Row::hole_depth_ft)},
                     {"feed_psi", column(&Row::feed_psi)},
                     {"rpm", column(&Row::rpm)},
                     {"rot_psi", column(&Row::rot_psi)},
                     {"dist_psi", column(&Row::dist_psi)},
                     {"rate_ft_per_hr", column(&Row::rate_ft_per_hr)},
                     {"rn_in_per_rev", column(&Row::rn_in_per_rev)}};
  std::vector<double> on_bottom(n);
  for (std::size_t i = 0; i < n; ++i) on_bottom[i] = s.rows[i].on_bottom ? 1.0 : 0.0;
  columns.emplace_back("on_bottom", Array(std::move(on_bottom)));
  for (std::size_t c = 0; c < s.other_names.size(); ++c) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = s.Other(i, static_cast<int>(c));
    columns.emplace_back(s.other_names[c], Array(std::move(v)));
  }
  py::dict result;
  result["columns"] = columns;
  result["rate_hz"] = s.rate_hz;
  result["depth_source"] = acquisition::DepthSourceText(s.depth_source);
  result["anti_alias_minus3db_hz"] = s.anti_alias_minus3db_hz;
  result["depth_fir_minus3db_hz"] = s.depth_fir_minus3db_hz;
  result["warnings"] = s.warnings;
  return result;
}

// The table's columns as the observations CSV names them, in its order.
Columns TableColumns(const regression::ObservationTable& table) {
  const std::vector<regression::ObservationNumberColumn> numbers =
      regression::NumberColumns(table.quantities);
  std::vector<std::string> rocks, stepped;
  std::vector<double> tests;
  for (const regression::Observation& o : table.rows) {
    rocks.push_back(o.rock);
    stepped.push_back(o.state.stepped);
    tests.push_back(o.state.test);
  }
  Columns columns = {{"log", py::cast(table.logs)},
                     {"test", Array(std::move(tests))},
                     {"stepped", py::cast(stepped)}};
  for (std::size_t c = 0; c < numbers.size(); ++c) {
    if (c == regression::kNumberColumnsBeforeRock) columns.emplace_back("rock", py::cast(rocks));
    std::vector<double> v(table.rows.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = numbers[c].get(table.rows[i]);
    columns.emplace_back(numbers[c].name, Array(std::move(v)));
  }
  return columns;
}

// A text column: a list or a NumPy object array of str, walked as one C array of objects;
// each distinct object is converted once (a rock's name repeats down its column). A missing
// value (None, NaN) is empty, as an empty CSV cell is.
std::vector<std::string> Texts(const py::handle& column, const std::string& name) {
  const py::object fast =
      py::reinterpret_steal<py::object>(PySequence_Fast(column.ptr(), "expected a column of text"));
  if (!fast) {
    PyErr_Clear();
    throw InputError("observations", "column " + name, "expected a column of text");
  }
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(fast.ptr());
  PyObject** items = PySequence_Fast_ITEMS(fast.ptr());
  std::vector<std::string> out(static_cast<std::size_t>(n));
  std::unordered_map<PyObject*, std::string> seen;
  PyObject* last = nullptr;
  const std::string* last_text = nullptr;
  for (Py_ssize_t i = 0; i < n; ++i) {
    PyObject* item = items[i];
    if (item != last) {
      auto [it, added] = seen.try_emplace(item);
      if (added && PyUnicode_Check(item)) {
        Py_ssize_t size = 0;
        const char* text = PyUnicode_AsUTF8AndSize(item, &size);
        if (text == nullptr) throw py::error_already_set();
        it->second.assign(text, static_cast<std::size_t>(size));
      } else if (added && item != Py_None &&
                 !(PyFloat_Check(item) && std::isnan(PyFloat_AS_DOUBLE(item)))) {
        it->second = py::str(item).cast<std::string>();
      }
      last = item;
      last_text = &it->second;
    }
    out[static_cast<std::size_t>(i)] = *last_text;
  }
  return out;
}

// A table from columns named as the CSV names them (a DataFrame's): W as feed_psi or
// wob_klbf, the rotation load as rot_psi or torque_ft_lbf. Number columns are read through
// NumPy views where they are float64 and contiguous; a column not given is unknown (NaN).
regression::ObservationTable TableOf(const py::dict& columns) {
  regression::ObservationTable table;
  if (columns.contains("wob_klbf")) table.quantities.w = acquisition::Quantity::kWeightOnBit;
  if (columns.contains("torque_ft_lbf")) table.quantities.rotation = acquisition::Quantity::kTorque;
  if (!columns.contains("rock")) {
    throw InputError("observations", "columns", "expected a column named \"rock\"");
  }
  std::vector<std::string> rocks = Texts(columns["rock"], "rock");
  const std::size_t n = rocks.size();
  const auto texts = [&](const char* name) {
    std::vector<std::string> v =
        columns.contains(name) ? Texts(columns[name], name) : std::vector<std::string>(n);
    if (v.size() != n) {
      throw InputError("observations", std::string("column ") + name,
                       "expected " + std::to_string(n) + " cells, one a row");
    }
    return v;
  };
  table.logs = texts("log");
  std::vector<std::string> stepped = texts("stepped");
  const std::vector<regression::ObservationNumberColumn> numbers =
      regression::NumberColumns(table.quantities);
  regression::Observation unknown;
  for (const regression::ObservationNumberColumn& c : numbers) c.set(unknown, kNaN);
  table.rows.assign(n, unknown);
  using Numbers = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const auto values_of = [&](const std::string& name) {
    const Numbers values = Numbers::ensure(columns[py::str(name)]);
    if (!values || values.ndim() != 1 || static_cast<std::size_t>(values.shape(0)) != n) {
      PyErr_Clear();
      throw InputError("observations", "column " + name,
                       "expected " + std::to_string(n) + " numbers, one a row");
    }
    return values;
  };
  for (const regression::ObservationNumberColumn& c : numbers) {
    if (!columns.contains(c.name)) continue;
    const Numbers values = values_of(c.name);
    const double* v = values.data();
    for (std::size_t i = 0; i < n; ++i) c.set(table.rows[i], v[i]);
  }
  if (columns.contains("test")) {
    const Numbers tests = values_of("test");
    for (std::size_t i = 0; i < n; ++i) {
      const double t = tests.data()[i];
      table.rows[i].state.test = std::isfinite(t) ? static_cast<int>(t) : 0;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    table.rows[i].rock = std::move(rocks[i]);
    table.rows[i].state.stepped = std::move(stepped[i]);
  }
  return table;
}

py::object FrictionDict(const std::optional<model::RotationFriction>& line) {
  if (!line) return py::none();
  return py::dict(py::arg("offset_psi") = line->offset_psi,
                  py::arg("per_rpm_psi") = line->per_rpm_psi);
}

pipeline::ObservedLogs Observe(const std::vector<std::string>& logs,
                               const std::string& strata_path,
                               const std::string& map_path,
                               const std::string& by,
                               double interval_ft,
                               const py::object& model,
                               const py::object& fallback_model) {
  if (by != "state" && by != "depth") {
    throw InputError("observe", "by", "expected \"state\" or \"depth\", not \"" + by + "\"");
  }
  pipeline::ObserveRequest request;
  request.logs = logs;
  request.map_path = map_path;
  request.observing = {by == "depth", interval_ft, Significant(interval_ft) + " ft"};
  if (!model.is_none()) {
    request.friction = pipeline::KnownFriction{ModelOf(model).rotation_friction, Where(model)};
  }
  if (!fallback_model.is_none()) {
    request.fallback_friction =
        pipeline::KnownFriction{ModelOf(fallback_model).rotation_friction, Where(fallback_model)};
  }
  return pipeline::ObserveLogs(request, model::ReadStrataFile(strata_path));
}

regression::FitSettings FitSettingsOf(const py::object& base,
                                      double outlier_sigma,
                                      bool discard_buried_inserts) {
  regression::FitSettings settings;
  settings.outlier_sigma = outlier_sigma;
  settings.discard_buried_inserts = discard_buried_inserts;
  if (!base.is_none()) settings.longest_insert_in = ModelOf(base).rig.longest_insert_in;
  return settings;
}

py::dict Simulate(const py::object& model_object,
                  const std::string& scenario_path,
                  const py::object& plant_object,
                  const std::optional<double>& rpm) {
  const model::DrillModel model =
      model::InFeedPressure(ModelOf(model_object), Where(model_object), "the simulator");
  sim::Scenario scenario = sim::ReadScenarioForModel(scenario_path, model);
  if (rpm) scenario.schedule = sim::OperatorSchedule(*rpm);
  const model::DrillModel plant =
      plant_object.is_none()
          ? model
          : model::InFeedPressure(ModelOf(plant_object), Where(plant_object), "the simulator");
  const sim::SimulationResult result = sim::Simulate(plant, model, scenario);
  const std::size_t n = result.samples.size();
  using Sample = sim::Sample;
  const auto column = [&](double Sample::*field) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = result.samples[i].*field;
    return Array(std::move(v));
  };
  std::vector<std::string> rocks, modes;
  for (const Sample& s : result.samples) {
    rocks.push_back(scenario.strata.layers()[s.layer].rock_id);
    modes.push_back(sim::ModeName(s.mode));
  }
  py::dict out;
  out["columns"] = Columns{{"time_s", column(&Sample::time_s)},
                           {"depth_ft", column(&Sample::depth_ft)},
                           {"rock", py::cast(rocks)},
                           {"rpm_setpoint", column(&Sample::rpm_setpoint)},
                           {"rpm", column(&Sample::rpm)},
                           {"feed_demand_psi", column(&Sample::feed_demand_psi)},
                           {"feed_psi", column(&Sample::feed_psi)},
                           {"rot_psi", column(&Sample::rot_psi)},
                           {"dist_psi", column(&Sample::dist_psi)},
                           {"rate_ft_per_hr", column(&Sample::rate_ft_per_hr)},
                           {"rn_in_per_rev", column(&Sample::rn_in_per_rev)},
                           {"mode", py::cast(modes)}};
  out["scenario"] = scenario.name;
  return out;
}

py::dict Margins(const py::object& model_object,
                 const std::string& scenario_path,
                 const std::vector<double>& speeds_rpm) {
  const model::DrillModel model =
      model::InFeedPressure(ModelOf(model_object), Where(model_object), "the margins");
  const sim::Scenario scenario = sim::ReadScenarioForModel(scenario_path, model);
  const std::vector<control::MarginsCase> cases = control::MarginsGrid(
      model, scenario.strata.RockIds(), speeds_rpm, scenario.controller, scenario.plant);
  std::vector<std::string> rocks, modes;
  std::vector<double> v[13];
  for (const control::MarginsCase& c : cases) {
    const control::OperatingPoint& p = c.point;
    const control::Margins& m = c.margins;
    rocks.push_back(p.rock_id);
    modes.push_back(control::OperatingModeName(p.mode));
    const double values[13] = {p.rpm_setpoint,       p.feed_psi,         p.speed_rpm,
                               p.rn_in_per_rev,      p.rot_psi,          p.gain_scale,
                               m.stable ? 1.0 : 0.0, m.spectral_radius,  m.gain_margin_db,
                               m.phase_crossover_hz, m.phase_margin_deg, m.gain_crossover_hz,
                               m.delay_margin_s};
    for (int k = 0; k < 13; ++k) v[k].push_back(values[k]);
  }
  const char* names[13] = {
      "rpm_setpoint",   "feed_psi",           "speed_rpm",        "rn_in_per_rev",
      "rot_psi",        "gain_scale",         "stable",           "spectral_radius",
      "gain_margin_db", "phase_crossover_hz", "phase_margin_deg", "gain_crossover_hz",
      "delay_margin_s"};
  Columns columns = {{"rock", py::cast(rocks)}};
  for (int k = 0; k < 13; ++k) {
    columns.emplace_back(names[k], Array(std::move(v[k])));
    if (k == 0) columns.emplace_back("mode", py::cast(modes));
  }
  py::dict out;
  out["columns"] = columns;
  out["scenario"] = scenario.name;
  out["controller"] = sim::ControllerKindName(scenario.controller.kind);
  return out;
}

// A fit's estimate by the name its table prints (Python's way in: fit["x"]); KeyError when
// the fit has none.
template <typename Fit>
fitting::Estimate Named(const Fit& fit, const std::string& name) {
  const std::optional<fitting::Estimate> e = fit.Find(name);
  if (!e) throw py::key_error(name);
  return *e;
}

void BindFits(py::module_& m) {
  py::class_<regression::Estimate>(m, "Estimate",
                                   "One parameter: value, standard error, 95 % interval")
      .def_readonly("name", &regression::Estimate::name)
      .def_readonly("value", &regression::Estimate::value)
      .def_readonly("se", &regression::Estimate::se)
      .def_readonly("low95", &regression::Estimate::low95)
      .def_readonly("high95", &regression::Estimate::high95)
      .def("__repr__", [](const regression::Estimate& e) {
        return "<Estimate " + e.name + " " + Significant(e.value) + " +- " + Significant(e.se, 2) +
               ">";
      });
  py::class_<regression::Discarded>(m, "Discarded")
      .def_readonly("row", &regression::Discarded::row)
      .def_readonly("reason", &regression::Discarded::reason)
      .def_property_readonly("kind", &regression::Discarded::Kind);
  py::class_<regression::LawFit>(m, "LawFit", "One law fitted to one rock's observations")
      .def_readonly("form", &regression::LawFit::form)
      .def_readonly("skipped", &regression::LawFit::skipped)
      .def_readonly("parameters", &regression::LawFit::parameters)
      .def_readonly("r2", &regression::LawFit::r2)
      .def_readonly("r2_linear", &regression::LawFit::r2_linear)
      .def_readonly("aic", &regression::LawFit::aic)
      .def_readonly("smearing", &regression::LawFit::smearing)
      .def_readonly("max_leverage", &regression::LawFit::max_leverage)
      .def_readonly("observations", &regression::LawFit::observations)
      .def_readonly("discarded", &regression::LawFit::discarded)
      .def_readonly("discarded_fraction", &regression::LawFit::discarded_fraction)
      .def_readonly("notes", &regression::LawFit::notes)
      .def_property_readonly("ok", &regression::LawFit::ok)
      .def(
          "value",
          [](const regression::LawFit& f, const std::string& name) { return Named(f, name).value; },
          py::arg("name"))
      .def("__getitem__", &Named<regression::LawFit>)
      .def("__repr__", [](const regression::LawFit& f) {
        return "<LawFit " + f.form + (f.ok() ? "" : " skipped: " + f.skipped) + ">";
      });
  py::class_<regression::RockFits>(m, "RockFits", "Every law of one rock")
      .def_readonly("rock", &regression::RockFits::rock)
      .def_readonly("rows", &regression::RockFits::rows)
      .def_readonly("rate", &regression::RockFits::rate)
      .def_readonly("rate_linear", &regression::RockFits::rate_linear)
      .def_readonly("alternatives", &regression::RockFits::alternatives)
      .def_readonly("best_form", &regression::RockFits::best_form)
      .def_readonly("disturbance", &regression::RockFits::disturbance)
      .def_readonly("warren_torque", &regression::RockFits::warren_torque)
      .def(
          "k", [](const regression::RockFits& r, bool smearing) { return RateK(r.rate, smearing); },
          py::arg("smearing") = false, "K of eq 5.2 (ft/hr), as fit writes it to the model");
  py::class_<regression::SteadyStateFits>(m, "Fits", "The steady-state fits of chapter 5")
      .def_readonly("rocks", &regression::SteadyStateFits::rocks)
      .def_readonly("droop", &regression::SteadyStateFits::droop)
      .def("__getitem__", [](const regression::SteadyStateFits& f, const std::string& rock) {
        for (const regression::RockFits& r : f.rocks) {
          if (r.rock == rock) return r;
        }
        throw py::key_error(rock);
      });
  py::class_<identification::ActuatorFit>(m, "ActuatorFit", "An actuator fitted to step tests")
      .def_readonly("model", &identification::ActuatorFit::model)
      .def_readonly("parameters", &identification::ActuatorFit::parameters)
      .def_readonly("steps", &identification::ActuatorFit::steps)
      .def_readonly("fit_percent", &identification::ActuatorFit::fit_percent)
      .def_readonly("delay_assumed", &identification::ActuatorFit::delay_assumed)
      .def_readonly("notes", &identification::ActuatorFit::notes)
      .def(
          "value",
          [](const identification::ActuatorFit& f, const std::string& name) {
            return Named(f, name).value;
          },
          py::arg("name"))
      .def("__getitem__", &Named<identification::ActuatorFit>);
  py::class_<pipeline::IdentifiedActuators>(m, "Actuators")
      .def_readonly("rotary", &pipeline::IdentifiedActuators::rotary)
      .def_readonly("feed", &pipeline::IdentifiedActuators::feed)
      .def_readonly("messages", &pipeline::IdentifiedActuators::messages);
  py::class_<pipeline::ObservedLogs>(m, "ObservedLogs", "The observations of logs")
      .def_readonly("messages", &pipeline::ObservedLogs::messages)
      .def_property_readonly(
          "friction", [](const pipeline::ObservedLogs& o) { return FrictionDict(o.friction); })
      .def_property_readonly(
          "friction_fitted",
          [](const pipeline::ObservedLogs& o) { return o.friction_fit.has_value(); })
      .def("columns", [](const pipeline::ObservedLogs& o) { return TableColumns(o.table); });
}

}  // namespace
}  // namespace drillkit::python

PYBIND11_MODULE(_drillkit, m) {
  using namespace drillkit;
  using namespace drillkit::python;
  m.doc() = "drillkit's library stages (see docs/python.md)";
  m.attr("__version__") = kVersion;
  static py::exception<Error> error(m, "Error");
  static py::exception<InputError> input_error(m, "InputError", error.ptr());
  static py::exception<NoResultError> no_result_error(m, "NoResultError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const NoResultError& e) {
      no_result_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });
  BindFits(m);
  m.def("read_recording", &ReadRecording, py::arg("path"), py::arg("channels") = "",
        py::arg("watch_health") = true);
  m.def("derive", &Derive, py::arg("path"), py::arg("channels") = "",
        py::arg("model") = py::none());
  m.def("observe", &Observe, py::arg("logs"), py::arg("strata"), py::arg("channels") = "",
        py::arg("by") = "state", py::arg("interval_ft") = 1.0, py::arg("model") = py::none(),
        py::arg("fallback_model") = py::none());
  m.def("observed_from_columns", [](const py::dict& columns) {
    pipeline::ObservedLogs o;
    o.table = TableOf(columns);
    return o;
  });
  m.def(
      "read_observations",
      [](const std::string& path, const std::string& columns_path) {
        pipeline::ObservedLogs o;
        o.table = columns_path.empty()
                      ? regression::ReadObservationsCsv(path)
                      : regression::ReadObservationsCsv(
                            path, regression::ReadObservationColumnMap(columns_path));
        return o;
      },
      py::arg("path"), py::arg("columns") = "");
  m.def(
      "fit",
      [](const pipeline::ObservedLogs& observed, const py::object& base, double outlier_sigma,
         bool discard_buried_inserts, int threads) {
        const regression::FitSettings settings =
            FitSettingsOf(base, outlier_sigma, discard_buried_inserts);
        py::gil_scoped_release unlocked;
        return regression::FitSteadyState(observed.table, settings, threads);
      },
      py::arg("observed"), py::arg("base") = py::none(), py::arg("outlier_sigma") = 3.0,
      py::arg("discard_buried_inserts") = false, py::arg("threads") = 1);
  m.def(
      "identify_actuators",
      [](const std::vector<std::string>& logs, const std::string& map_path, double delay_s) {
        return pipeline::IdentifyActuators(pipeline::DeriveDynamics(logs, map_path), delay_s);
      },
      py::arg("logs"), py::arg("channels") = "", py::arg("assumed_feed_delay_s") = kNaN);
  m.def(
      "fitted_model",
      [](const std::string& base_path, const regression::SteadyStateFits& fits,
         const pipeline::ObservedLogs& observed, const pipeline::IdentifiedActuators& actuators,
         bool smearing, double outlier_sigma, bool discard_buried_inserts,
         const std::vector<std::string>& strata_rocks) {
        pipeline::ModelBuildSettings s;
        s.smearing = smearing;
        s.outlier_sigma = outlier_sigma;
        s.discard_buried_inserts = discard_buried_inserts;
        s.base_path = base_path;
        s.output_path = "the model";
        s.strata_rocks = {strata_rocks.begin(), strata_rocks.end()};
        const pipeline::FittedModel built =
            pipeline::BuildModel(model::ReadModelFile(base_path), fits, observed, actuators, s);
        py::dict out;
        out["model"] = Python(model::ModelToJson(built.model));
        out["from_base"] = built.from_base;
        out["rate_only"] = built.rate_only;
        out["not_written"] = built.not_written;
        return out;
      },
      py::arg("base"), py::arg("fits"), py::arg("observed"), py::arg("actuators"),
      py::arg("smearing") = false, py::arg("outlier_sigma") = 3.0,
      py::arg("discard_buried_inserts") = false,
      py::arg("strata_rocks") = std::vector<std::string>{});
  m.def("strata_rocks",
        [](const std::string& path) { return model::ReadStrataFile(path).RockIds(); });
  m.def("load_model",
        [](const py::object& path) { return Python(model::ModelToJson(ModelOf(path))); });
  m.def("check_model",
        [](const py::object& model) { return Python(model::ModelToJson(ModelOf(model))); });
  m.def("save_model", [](const py::object& model, const py::object& path) {
    const std::optional<std::string> file = PathOf(path);
    if (!file) throw py::type_error("save_model: expected a path to write");
    model::WriteModelFile(*file, ModelOf(model));
  });
  m.def("simulate", &Simulate, py::arg("model"), py::arg("scenario"), py::arg("plant") = py::none(),
        py::arg("rpm") = std::optional<double>());
  m.def("margins", &Margins, py::arg("model"), py::arg("scenario"), py::arg("rpm"));
}

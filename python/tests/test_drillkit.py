"""The Python module held to the CLI it shares the library with: the same fits to the last
digit, the same simulation to the CSV's printed digits, the same one-line errors."""
import csv
import json
import math
import pathlib
import re

import numpy as np
import pandas as pd
import pytest

import drillkit

LOGS = ("actuator-steps", "feed-steps-five-rocks", "speed-steps-five-rocks")


def sample_logs(samples):
    return [samples / "logs" / f"{name}.flac" for name in LOGS]


def without_provenance(model):
    return {key: value for key, value in model.items() if key != "provenance"}


def test_the_fitted_model_equals_drillkit_fit_to_the_last_digit(samples, run_cli, tmp_path):
    base = samples / "models" / "delta-mine-1990.json"
    strata = samples / "strata" / "synthetic-test-bench.json"
    logs = sample_logs(samples)
    cli = run_cli("fit", *logs, "--strata", strata, "--base", base, "-o", tmp_path / "cli.json")
    assert cli.returncode == 0, cli.stderr

    observed = drillkit.observe(logs, strata, fallback_model=str(base))
    fits = drillkit.fit(observed, base=str(base))
    actuators = drillkit.identify_actuators(logs, assumed_feed_delay_s=0.2)
    built = drillkit.fitted_model(base, fits, observed, actuators, strata=strata)

    expected = json.loads((tmp_path / "cli.json").read_text())
    assert without_provenance(built["model"]) == without_provenance(expected)
    # What fit printed as it went is what the stages returned.
    for message in observed.messages + list(actuators.messages):
        assert message in cli.stdout
    assert "from the base model: " + ", ".join(built["from_base"]) in cli.stdout


def test_a_dataframe_fits_as_the_table_it_came_from(samples):
    strata = samples / "strata" / "synthetic-test-bench.json"
    observed = drillkit.observe(sample_logs(samples), strata)
    from_table = drillkit.fit(observed)
    from_frame = drillkit.fit(observed.frame.copy())
    on_two_threads = drillkit.fit(observed, threads=2)  # the same fits, to the bit
    for other in (from_frame, on_two_threads):
        for a, b in zip(from_table.rocks, other.rocks):
            assert a.rock == b.rock
            for law in ("rate", "disturbance", "warren_torque"):
                fa, fb = getattr(a, law), getattr(b, law)
                assert [(e.name, e.value, e.se) for e in fa.parameters] == [
                    (e.name, e.value, e.se) for e in fb.parameters]
    # The typed fit: Sandy Shale's x of eq 5.2 with its interval, near the generating 0.4889.
    x = from_table["sandy_shale"].rate["x"]
    assert x.low95 < x.value < x.high95
    assert abs(x.value - 0.4889) < 0.02


def test_the_observations_frame_equals_drillkit_observe_csv(samples, run_cli, tmp_path):
    strata = samples / "strata" / "synthetic-test-bench.json"
    logs = sample_logs(samples)
    cli = run_cli("observe", *logs, "--strata", strata, "-o", tmp_path / "obs.csv")
    assert cli.returncode == 0, cli.stderr
    written = pd.read_csv(tmp_path / "obs.csv", keep_default_na=False, na_values=[""])
    frame = drillkit.observe(logs, strata).frame
    assert [c for c in written.columns if c != "state"] == list(frame.columns)
    for column in frame.columns:
        if frame[column].dtype == object:
            assert list(frame[column]) == [str(v) for v in written[column]]
        else:  # the CSV prints 10 significant digits
            np.testing.assert_allclose(frame[column], written[column], rtol=1e-9, atol=1e-12)


def test_simulate_equals_drillkit_simulate_csv_to_its_printed_digits(samples, run_cli, tmp_path):
    model = samples / "models" / "delta-mine-1990.json"
    scenario = samples / "scenarios" / "fig8-3.json"
    cli = run_cli("simulate", "--model", model, "--scenario", scenario, "-o", tmp_path / "run.csv")
    assert cli.returncode == 0, cli.stderr
    with open(tmp_path / "run.csv", newline="") as f:
        rows = list(csv.reader(f))
    frame = drillkit.simulate(str(model), scenario)
    assert rows[0] == list(frame.columns)
    assert len(rows) - 1 == len(frame)
    # The CLI writes each number as C++ streams do at precision 8: printf's %.8g.
    printed = [[f"{v:.8g}" if isinstance(v, float) else str(v) for v in row]
               for row in frame.itertuples(index=False)]
    assert printed == rows[1:]


def test_margins_equal_drillkit_margins_csv(samples, run_cli, tmp_path):
    model = samples / "models" / "delta-mine-1990.json"
    scenario = samples / "scenarios" / "fig8-3-scheduled.json"
    cli = run_cli("margins", "--model", model, "--scenario", scenario, "--rpm", "40,100",
                  "-o", tmp_path / "margins.csv")
    assert cli.returncode == 0, cli.stderr
    written = pd.read_csv(tmp_path / "margins.csv")
    frame = drillkit.margins(str(model), scenario, rpm=[40, 100])
    assert list(written.columns) == list(frame.columns)
    assert list(written["rock"]) == list(frame["rock"])
    numbers = [c for c in frame.columns if frame[c].dtype != object]
    # The CSV prints 6 significant digits (the stream's default).
    np.testing.assert_allclose(frame[numbers].to_numpy(dtype=float),
                               written[numbers].to_numpy(dtype=float), rtol=5e-6)


def test_read_recording_gives_calibrated_arrays_with_units(samples):
    truth = json.loads((samples / "logs" / "actuator-steps.truth.json").read_text())
    recording = drillkit.read_recording(samples / "logs" / "actuator-steps.flac")
    assert recording.sample_rate_hz == truth["sample_rate_hz"]
    assert len(recording.index) == round(truth["duration_s"] * truth["sample_rate_hz"]) + 1 or \
        len(recording.index) == round(truth["duration_s"] * truth["sample_rate_hz"])
    assert recording.units["feed_pressure"] == "psi"
    assert recording.quantities["rotary_speed"] == "rotary_speed"
    np.testing.assert_allclose(np.diff(recording.index[:3]), 1.0 / truth["sample_rate_hz"])
    frame = recording.to_dataframe()
    assert frame.index.name == "time_s" and "hole_depth_ft" in frame.columns


def test_derive_gives_the_analysis_series_with_dist_from_the_model(samples):
    model = drillkit.load_model(samples / "models" / "delta-mine-1990.json")
    series = drillkit.derive(samples / "logs" / "feed-steps-five-rocks.flac", model=model)
    assert series.attrs["rate_hz"] == 10.0
    line = model["rotation_friction"]
    expected = series["rot_psi"] - (line["offset_psi"] + line["per_rpm_psi"] * series["rpm"])
    np.testing.assert_allclose(series["dist_psi"], expected, rtol=0, atol=1e-9)  # eq 5.9
    assert math.isnan(drillkit.derive(samples / "logs" / "feed-steps-five-rocks.flac")
                      ["dist_psi"].iloc[0])


def test_a_model_is_loaded_edited_and_saved(samples, tmp_path):
    model = drillkit.load_model(samples / "models" / "delta-mine-1990.json")
    model["rocks"]["sandy_shale"]["penetration_rate"]["K"] *= 2.0
    drillkit.save_model(model, str(tmp_path / "edited.json"))
    again = drillkit.load_model(str(tmp_path / "edited.json"))
    assert again["rocks"]["sandy_shale"]["penetration_rate"]["K"] == \
        model["rocks"]["sandy_shale"]["penetration_rate"]["K"]
    fast = drillkit.simulate(again, samples / "scenarios" / "fig8-3.json")
    assert len(fast) > 0


@pytest.mark.parametrize("edit, cli_args", [
    ("K", ["simulate", "--scenario", "SCENARIO", "--model", "MODEL"]),
])
def test_bad_input_raises_with_the_clis_message(samples, run_cli, tmp_path, edit, cli_args):
    model = json.loads((samples / "models" / "delta-mine-1990.json").read_text())
    model["rocks"]["sandy_shale"]["penetration_rate"][edit] = -1.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(model))
    scenario = samples / "scenarios" / "fig8-3.json"
    args = [str(scenario) if a == "SCENARIO" else str(bad) if a == "MODEL" else a
            for a in cli_args]
    cli = run_cli(*args)
    assert cli.returncode == 2
    with pytest.raises(drillkit.InputError) as raised:
        drillkit.simulate(str(bad), scenario)
    assert cli.stderr == f"drillkit: {raised.value}\n"
    with pytest.raises(drillkit.InputError) as loaded:
        drillkit.load_model(str(bad))
    assert str(loaded.value) == str(raised.value)


def test_bad_logs_and_tables_raise_with_the_clis_message(samples, run_cli, tmp_path):
    strata = samples / "strata" / "synthetic-test-bench.json"
    missing = tmp_path / "missing.flac"
    cli = run_cli("observe", missing, "--strata", strata, "-o", tmp_path / "o.csv")
    assert cli.returncode == 2
    with pytest.raises(drillkit.InputError) as raised:
        drillkit.observe([missing], strata)
    assert cli.stderr == f"drillkit: {raised.value}\n"
    table = tmp_path / "obs.csv"
    table.write_text("log,state,test,stepped,rock\nx,1,1,feed,sandy_shale\n")
    cli = run_cli("fit", "--observations", table)
    with pytest.raises(drillkit.InputError) as raised:
        drillkit.read_observations(table)
    assert cli.stderr == f"drillkit: {raised.value}\n"
    words = pd.DataFrame({"rock": ["a", "b"], "feed_psi": ["high", "low"]})
    with pytest.raises(drillkit.InputError) as raised:
        drillkit.fit(words)
    assert str(raised.value) == "observations: column feed_psi: expected 2 numbers, one a row"
    with pytest.raises(drillkit.InputError, match="expected a column named \"rock\""):
        drillkit.fit(pd.DataFrame({"feed_psi": [1.0]}))


def test_a_fit_that_cannot_be_made_says_why(samples):
    frame = pd.DataFrame({"rock": ["a"], "feed_psi": [1000.0], "rpm": [60.0],
                          "rate_ft_per_hr": [30.0]})
    fits = drillkit.fit(frame)
    assert not fits["a"].rate.ok
    assert re.search("observations", fits["a"].rate.skipped)


def test_docs_python_md_runs(tmp_path, monkeypatch):
    doc = pathlib.Path(__file__).parents[2] / "docs" / "python.md"
    code = "\n".join(re.findall(r"```python\n(.*?)```", doc.read_text(), flags=re.S))
    assert "drillkit.fit" in code and "drillkit.simulate" in code
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("DRILLKIT_SAMPLES", str(pathlib.Path(__file__).parents[2] / "samples"))
    exec(compile(code, str(doc), "exec"), {"__name__": "docs_python_md"})
    assert (tmp_path / "rate-against-w.png").stat().st_size > 10_000


def test_a_missing_rock_is_left_out_as_an_empty_cell_is():
    frame = pd.DataFrame({"rock": ["a", None, "a", np.nan, "a", "a"],
                          "feed_psi": [1000.0, 1200.0, 1400.0, 1600.0, 1800.0, 2000.0],
                          "rpm": [60.0, 70.0, 80.0, 60.0, 70.0, 80.0],
                          "rate_ft_per_hr": [30.0, 36.0, 44.0, 45.0, 50.0, 58.0]})
    fits = drillkit.fit(frame)
    assert [r.rock for r in fits.rocks] == ["a"]
    assert fits["a"].rows == 4


def test_the_rate_forms_equal_numpy_and_scipy_on_the_same_numbers():
    """The rate fit and chapter 3's forms against numpy.linalg.lstsq and
    scipy.optimize.least_squares on 3000 observations of a power law with a deterministic 5 %
    scatter (each program forms the designs itself). The scatter stays inside the Huber
    rule's 6 % floor, so every observation is kept by both. The log fit is linear: its
    parameters agree to 1e-9 of themselves. The R-space forms are run to their optimum on
    both sides (SciPy's trust region on 3-point differences at tolerances of 1e-15): the
    parameters agree to 1e-6 of their standard errors (the differences' own accuracy leaves
    SciPy 2e-9 off along Warren's flat valley), drillkit's sum of squares is no larger than
    SciPy's, and the standard errors, sqrt(diag((J^T J)^-1) RSS / (n - p)), agree to 1e-6."""
    from scipy.optimize import least_squares

    i = np.arange(3000)
    w = 500.0 + (i * 7919 % 2000)
    n = 30.0 + (i * 104729 % 90)
    r = 0.01 * w**0.8 * n**1.1 * np.exp(0.05 * np.sin(0.7 * i))
    rock = drillkit.fit(pd.DataFrame({"rock": "a", "feed_psi": w, "rpm": n,
                                      "rate_ft_per_hr": r}))["a"]
    assert rock.rate.observations == len(r)

    def values(law):
        return {e.name: e.value for e in law.parameters}

    def errors(law):
        return {e.name: e.se for e in law.parameters}

    def close(got, want, tolerance):
        assert abs(got - want) <= tolerance * abs(want), (got, want)

    design = np.column_stack([np.ones_like(w), np.log(w), np.log(n)])
    log_fit = np.linalg.lstsq(design, np.log(r), rcond=None)[0]
    for name, want in zip(("ln_K", "x", "y"), log_fit):
        close(values(rock.rate)[name], want, 1e-9)

    tight = dict(method="trf", jac="3-point", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    forms = {
        "R = K W^x N^y (R space)": (rock.rate_linear, ("ln_K", "x", "y"),
                                    lambda q: np.exp(q[0] + q[1] * np.log(w) + q[2] * np.log(n)),
                                    log_fit),
        "R = c W^x N (Cunningham)": (None, ("ln_c", "x"),
                                     lambda q: np.exp(q[0] + q[1] * np.log(w)) * n,
                                     log_fit[:2]),
        "R = (a / (N^b W^2) + c / N)^-1 (Warren)": (
            None, ("ln_a", "b", "ln_c"),
            lambda q: 1 / (np.exp(q[0]) / (n**q[1] * w * w) + np.exp(q[2]) / n),
            [13.0, 1.0, 2.0]),
    }
    by_form = {law.form: law for law in rock.alternatives}
    for form, (law, names, model, start) in forms.items():
        law = law if law is not None else by_form[form]
        assert law.form == form
        solution = least_squares(lambda q: r - model(q), start, **tight)
        jacobian = solution.jac
        rss = float(solution.fun @ solution.fun)
        se = np.sqrt(np.diag(np.linalg.inv(jacobian.T @ jacobian)) * rss / (len(r) - len(names)))
        ours = np.array([values(law)[name] for name in names])
        assert float(((r - model(ours)) ** 2).sum()) <= rss * (1 + 1e-13), form
        for k, name in enumerate(names):
            assert abs(ours[k] - solution.x[k]) <= 1e-6 * se[k], (form, name, ours[k], solution.x[k])
            close(errors(law)[name], se[k], 1e-6)
    maurer = by_form["R = k W^2 N (Maurer, perfect cleaning)"]
    f = w * w * n
    close(values(maurer)["k"], f @ r / (f @ f), 1e-12)

"""The Snakemake study as users run it: smoke study end to end, no-op rerun, partial reruns, bad config.

Runs ``snakemake -s <repo>/Snakefile --configfile config/test/smoke.yaml --directory <tmp>``
(the CI smoke workflow): 16 + 1 runs on a short, coarse track.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from snakemake_jobs import REPO, SMOKE, copy_study, study

pytestmark = pytest.mark.skipif(importlib.util.find_spec("snakemake") is None, reason="snakemake not installed")


def snakemake(workdir, *args, configfile=SMOKE):
    """``snakemake`` on the smoke study (or ``configfile``); ``result.jobs``: the job counts Snakemake planned."""
    return study(workdir, configfile, options=args)


@pytest.fixture
def smoke_study(smoke_run):
    """The session's smoke study (conftest.py), read only."""
    return smoke_run[0]


def test_every_solver_job_writes_a_benchmark(smoke_study):
    tsv = sorted((smoke_study / "logs" / "benchmarks" / "simulate").glob("*.tsv"))
    assert [p.stem for p in tsv] == sorted(pd.read_csv(smoke_study / "results" / "design" / "design.csv")["run"])
    bench = pd.read_csv(tsv[0], sep="\t")
    assert {"s", "max_rss"} <= set(bench.columns) and 0 < bench["s"].iloc[0] < 600


@pytest.mark.verifies(
    section="output",
    claim="the smoke study end to end: every output, plausible maxima",
    reference="plausibility ranges",
    tolerance="σC 10–150 MPa, F within 30 % of F₀",
)
def test_smoke_outputs_exist_and_make_sense(smoke_study):
    r = smoke_study / "results"
    design = pd.read_csv(r / "design" / "design.csv", index_col="run")
    assert len(design) == 17 and list(design.index[-1:]) == ["c1"]
    aliases = pd.read_csv(r / "design" / "aliases.csv")
    assert "resolution" in set(aliases["item"])
    resp = pd.read_csv(r / "responses.csv", index_col="run")
    assert set(resp.index) == set(design.index)
    # stresses are tensile and of the expected order for a 99 kN wheel (MPa for the sleeper, tens of MPa for the rail)
    assert (resp.sigma_rail_seat.between(0.3e6, 20e6)).all()
    assert (resp.sigma_rail.between(10e6, 150e6)).all()
    # smooth rail: the contact force stays within +-30 % of F0 = 99 kN
    assert (resp.contact_force.between(0.7 * 99e3, 1.3 * 99e3)).all()
    effects = pd.read_csv(r / "effects.csv")
    assert {"A", "B", "H"} <= set(effects.term)
    assert set(effects.response) >= {"sigma_rail_seat", "sigma_sleeper_centre", "sigma_rail"}
    optimum = pd.read_csv(r / "optimum.csv")
    row = optimum.set_index("criterion").loc["max_normalised"]
    # the confirmation run of the best levels went through the solver
    assert np.isfinite(row["simulated_sigma_rail"]) and row["simulated_sigma_rail"] > 0
    for f in (
        "stress_histories",
        "wheel_histories",
        "main_effects",
        "half_normal",
        "interaction",
        "predicted_vs_simulated",
    ):
        png = r / "figures" / f"{f}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the findings page comes from these tables: the centre run's sigma_C as written in responses.csv
    findings = (r / "findings.md").read_text()
    assert f"| σC | {resp.loc['c1', 'sigma_rail'] * 1e-6:.4g} | MPa |" in findings
    n_flagged = int((~resp["steady"].astype(bool)).sum())
    assert f"{n_flagged} of {len(resp)} runs flagged" in findings
    # the comparison table of two studies (here the study against itself: every difference 0)
    from railtrack.study.findings import study_findings

    both = study_findings(r, paper_directory=r)
    assert "The paper's method against the default" in both and both.count("+0.00 %") == 4
    with_bogie = study_findings(r, bogie_directory=r)
    assert "The M62 bogie against the single wheel" in with_bogie and "| M62 bogie |" in with_bogie
    with xr.open_dataset(r / "runs" / "c1.nc") as ds:
        assert ds.sigma_rail.attrs["units"] == "Pa"
        assert float(ds.max_sigma_rail) == pytest.approx(resp.loc["c1", "sigma_rail"])
    # each run's model file repeats the run by hand
    model = yaml.safe_load((r / "runs" / "c1.yaml").read_text())
    assert model["track"]["rail"]["section"] == {"between": ["R65", "R75"], "fraction": 0.5}


@pytest.mark.verifies(
    section="output", claim="a second run does nothing", reference="Snakemake's plan", tolerance="exact"
)
def test_second_run_does_nothing(smoke_copy):
    res = snakemake(smoke_copy, "-n")
    assert res.returncode == 0
    assert "Nothing to be done" in res.stdout + res.stderr


@pytest.mark.verifies(
    section="output",
    claim="an edit to the solver's code reruns every run, and no job lists the package's files",
    reference="Snakemake's plan",
    tolerance="exact",
)
def test_an_edit_to_the_solver_code_reruns_the_runs(smoke_copy, tmp_path):
    # an edited copy of the package, imported first: the solver's fingerprint changes, the others do not
    package = tmp_path / "edited" / "railtrack"
    shutil.copytree(REPO / "src" / "railtrack", package, ignore=shutil.ignore_patterns("__pycache__"))
    with open(package / "dynamics" / "solvers.py", "a") as fh:
        fh.write("# an edit\n")
    env = {**os.environ, "PYTHONPATH": str(package.parent)}
    res = study(smoke_copy, options=["-n", "-p"], env=env)
    assert res.returncode == 0, res.stderr[-2000:]
    runs = len(pd.read_csv(smoke_copy / "results" / "design" / "design.csv"))
    assert res.jobs.get("simulate") == runs, res.jobs
    assert "design" not in res.jobs, res.jobs  # its code (doe, the study models) is unchanged
    inputs = [line for line in res.stdout.splitlines() if line.strip().startswith("input:")]
    assert inputs and not [line for line in inputs if "/railtrack/" in line]  # fingerprints, no package files


@pytest.mark.verifies(
    section="output",
    claim="one changed factor level reruns only its runs and the analysis",
    reference="job counts",
    tolerance="exact",
)
def test_one_factor_level_reruns_only_its_runs(smoke_copy, tmp_path):
    cfg = yaml.safe_load(SMOKE.read_text())
    default = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["factors"] = default["factors"]
    cfg["factors"]["D"]["high"] = 2.5e8  # k_pad high level: 8 of the 16 runs and the centre run change
    changed = tmp_path / "changed.yaml"
    changed.write_text(yaml.safe_dump(cfg))
    res = snakemake(smoke_copy, "-n", configfile=changed)
    assert res.returncode == 0, res.stderr[-2000:]
    counts = res.jobs
    assert counts.get("simulate") == 9, counts
    assert counts.get("analyse") == 1 and "responses" not in counts  # the analysis collects the maxima itself


def test_a_railtrack_from_elsewhere_is_named_with_the_fix(tmp_path, smoke_run):
    """The rules run the installed railtrack (no PYTHONPATH injection, so `--sdm conda` can run its own):
    when that is not this checkout's src/, the workflow says which one runs and how to install this one;
    with this checkout's (the session's smoke study, same config) it says nothing."""
    shadow = tmp_path / "shadow"
    shutil.copytree(REPO / "src" / "railtrack", shadow / "railtrack")
    env = {**os.environ, "PYTHONPATH": str(shadow)}
    res = study(tmp_path / "work", options=["-n"], env=env)
    assert res.returncode == 0, res.stderr[-2000:]
    said = res.stdout + res.stderr
    assert f"from {shadow / 'railtrack'}, not this checkout's" in said and "pip install -e" in said
    plain = smoke_run[1]
    assert "not this checkout's" not in plain.stdout + plain.stderr


def test_a_configfile_overriding_one_factor_reruns_only_its_runs(smoke_copy, tmp_path):
    """Only the changed level in the extra --configfile: Snakemake's merge moves factor D to the front of
    the factors, which must not reorder the design (the runs would get other factors' levels)."""
    partial = tmp_path / "partial.yaml"
    partial.write_text(yaml.safe_dump({"factors": {"D": {"high": 2.5e8}}}))
    res = study(smoke_copy, SMOKE, partial, options=["-n"])
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.jobs.get("simulate") == 9, res.jobs  # 8 of the 16 runs at D high, and the centre run


@pytest.mark.parametrize(
    "patch, message",
    [
        ({"factors": {"D": {"low": -1.0e8}}}, "factors.D.low = -100000000.0: track.pad.stiffness must be > 0"),
        ({"factors": {"C": {"high": "R99"}}}, "factors.C.high = 'R99': unknown rail 'R99'"),
        ({"base_model": {"wheel": {"speed": "fast"}}}, "wheel.speed"),
        ({"load_case": {"speed_kmh": 100.0}}, "load_case.speed_kmh -> base_model.wheel.speed [m/s]"),
        ({"base_model": {"track": {"n_baays": 25}}}, "n_baays"),
        ({"design": {"generators": ["F=ABC", "G=ABD", "H=BCDE"], "resolution": 5}}, "resolution V (5)"),
        ({"design": {"generators": ["F=ABC", "G=ABC"]}}, "inconsistent generators"),
        # options of the opt-in targets, refused before any job runs (railtrack.study.config_checks)
        ({"solver_check": {"time_step": 1.0e-12}}, "solver_check.time_step = 1e-12 s: the direct run r01"),
        ({"followup": {"grid": 100000}}, "followup.grid = 100000: the optimum search over 3 factors"),
        ({"speed_sweep": {"max_time_step": 1.0}}, "speed_sweep.max_time_step = 1 s: a sweep step that long"),
        (
            {"base_model": {"irregularity": {"kind": "profile", "file": "/nonexistent/p.csv"}}},
            "base_model.irregularity.file '/nonexistent/p.csv' does not exist",
        ),
    ],
)
def test_bad_config_stops_with_the_key(tmp_path, patch, message):
    cfg = yaml.safe_load(SMOKE.read_text())

    def merge(a, b):
        for k, v in b.items():
            if isinstance(v, dict) and isinstance(a.get(k), dict):
                merge(a[k], v)
            else:
                a[k] = v

    if "factors" in patch:
        cfg["factors"] = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["factors"]
    merge(cfg, patch)
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    res = snakemake(tmp_path / "work", "-n", configfile=bad)
    assert res.returncode != 0
    assert message in res.stdout + res.stderr
    assert "Traceback" not in res.stdout + res.stderr and 'File "' not in res.stdout + res.stderr
    assert not (tmp_path / "work" / "results").exists()


@pytest.fixture(scope="module")
def reported_study(smoke_run, tmp_path_factory):
    """A copy of the smoke study with its Snakemake report, results/report.html (made once for both report
    tests)."""
    work = copy_study(smoke_run[0], tmp_path_factory.mktemp("report") / "smoke")
    res = snakemake(work, "--report", "results/report.html")
    assert res.returncode == 0, res.stderr[-2000:]
    return work


def test_report_shows_the_figures_with_captions(reported_study):
    html = (reported_study / "results" / "report.html").read_text(errors="replace")
    assert "stress_histories.png" in html and "Half-normal plots" in html


BROWSER = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)), None)
# Appended to a copy of the report: show every embedded figure as an <img>, as the report's own pages do,
# and write name and decoded pixel size of each into the page, for --dump-dom to return.
FIGURE_PROBE = """<script>
(() => {
  const box = document.createElement("div");
  box.id = "figure-box";
  for (const [path, r] of Object.entries(results)) {
    if (!(r.mime_type || "").startsWith("image/")) continue;
    const img = new Image();
    img.dataset.path = path;
    img.src = r.data_uri;  // an image in the document holds the load event until it is decoded
    box.appendChild(img);
  }
  document.body.appendChild(box);
  window.addEventListener("load", () => {
    const out = document.createElement("pre");
    out.id = "figure-probe";
    out.textContent = [...box.querySelectorAll("img")].map(
      (img) => img.dataset.path + " " + (img.complete ? img.naturalWidth + "x" + img.naturalHeight : "unloaded")).join("\\n");
    document.body.appendChild(out);
  });
})();
</script>"""


@pytest.mark.skipif(BROWSER is None, reason="no chromium/chrome browser installed")
def test_report_opens_in_a_headless_browser_with_every_figure(reported_study, tmp_path):
    html = (reported_study / "results" / "report.html").read_text(errors="replace")
    cut = html.rindex("</body>")
    probe = tmp_path / "report.html"
    probe.write_text(html[:cut] + FIGURE_PROBE + html[cut:])
    res = subprocess.run(
        [
            BROWSER,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-dev-shm-usage",
            "--no-first-run",
            "--virtual-time-budget=20000",
            "--dump-dom",
            probe.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    dom = res.stdout
    m = re.search(r'<pre id="figure-probe">(.*?)</pre>', dom, re.S)
    assert m, f"the report did not load in {BROWSER}: {res.stderr[-2000:]}"
    shown = dict(line.rsplit(" ", 1) for line in m.group(1).splitlines())
    figures = sorted(str(p.relative_to(reported_study)) for p in (reported_study / "results" / "figures").glob("*.png"))
    assert sorted(shown) == figures and len(figures) == 6
    for path, size in shown.items():
        w, h = (int(v) for v in size.split("x"))  # "unreadable" fails here
        assert w > 200 and h > 200, (path, size)
    # the report's own page was built by its scripts: navigation with the categories, including the
    # verification summary
    text = re.sub(r"<[^>]+>", " ", re.sub(r"<script.*?</script>", "", dom, flags=re.S))
    for category in ("Figures", "Analysis", "Verification"):
        assert category in text, category

"""examples/notebook.ipynb run headless (nbconvert, Debian's ipykernel and matplotlib): every cell
runs without an error, it draws its two figures, and the numbers it prints are the command line's
for the same gaits, to the last digit."""
import json
import os
import subprocess
import tempfile

from support import SOURCE, cli_json

NOTEBOOK = os.path.join(SOURCE, "examples", "notebook.ipynb")


def run_notebook():
    out = tempfile.mkdtemp(prefix="bopbop-notebook-")
    done = subprocess.run(["/usr/bin/python3", "-m", "nbconvert", "--to", "notebook", "--execute", NOTEBOOK,
                           "--output-dir", out, "--output", "executed", "--ExecutePreprocessor.timeout=600"],
                          capture_output=True, text=True, env=dict(os.environ, PYDEVD_DISABLE_FILE_VALIDATION="1"))
    assert done.returncode == 0, done.stderr
    with open(os.path.join(out, "executed.ipynb")) as f:
        return json.load(f)


def test_the_notebook_draws_figure_5_and_the_map_with_the_cli_numbers():
    cells = [c for c in run_notebook()["cells"] if c["cell_type"] == "code"]
    outputs = [o for c in cells for o in c["outputs"]]
    assert all(c["execution_count"] for c in cells)
    assert not [o for o in outputs if o["output_type"] == "error"]
    assert len([o for o in outputs if "image/png" in o.get("data", {})]) == 2
    printed = "".join(o["text"] if isinstance(o["text"], str) else "".join(o["text"])
                      for o in outputs if o.get("name") == "stdout")
    found = json.loads(printed.strip().splitlines()[-1])

    assert found["reference_mean_power"] == cli_json("solve")["summary"]["mean_power"]
    by_period = [r["summary"]["energy_per_metre"] for r in cli_json("sweep", "--period", "0.5:1.2:0.025")["results"]]
    assert found["period_energy"] == by_period
    periods = [r["gait"]["step_period"] for r in cli_json("sweep", "--period", "0.5:1.2:0.025")["results"]]
    assert found["cheapest_period"] == periods[by_period.index(min(by_period))]
    grid = cli_json("sweep", "--period", "0.5:1.2:0.05", "--length", "0.10:0.34:0.02")["results"]
    assert found["map_shape"] == [15, 13]
    assert [e for row in found["map_energy"] for e in row] == [r["summary"]["energy_per_metre"] for r in grid]

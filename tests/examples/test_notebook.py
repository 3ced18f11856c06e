"""The example notebook runs from top to bottom and draws its figure (at tiny sizes)."""

import pytest

from .conftest import ROOT

NOTEBOOK = ROOT / "examples" / "notebooks" / "first-run.ipynb"


@pytest.mark.slow
def test_the_first_run_notebook_executes_and_draws_a_figure(monkeypatch, tmp_path):
    import nbformat
    from nbclient import NotebookClient

    for name, value in (("ITERATIONS", "6"), ("BATCH", "8"), ("EPISODE_STEPS", "10")):
        monkeypatch.setenv(f"AURORA_NOTEBOOK_{name}", value)
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(
        notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert any("policies; coverage:" in o.get("text", "") for o in outputs)


@pytest.mark.slow
def test_the_own_components_notebook_evolves_an_encoder_and_a_task_written_in_cells(monkeypatch, tmp_path):
    import nbformat
    from nbclient import NotebookClient

    for name, value in (("ITERATIONS", "12"), ("BATCH", "8"), ("EPISODE_STEPS", "10")):
        monkeypatch.setenv(f"AURORA_NOTEBOOK_{name}", value)
    notebook = nbformat.read(ROOT / "examples" / "notebooks" / "own-components.ipynb", as_version=4)
    NotebookClient(
        notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"], [o for o in outputs if o.output_type == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    assert any("distance cells covered:" in o.get("text", "") for o in outputs)

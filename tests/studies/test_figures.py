"""The paper-budget figure, drawn from committed files alone."""

from pathlib import Path

import numpy as np

from aurora_studies import figures
from tests.helpers import planted_paper_run_and_long_study


def test_the_paper_budget_figure_draws_every_paper_record_and_each_studys_median(tmp_path):
    folder, _, study = str(planted_paper_run_and_long_study(tmp_path, [10, 20])).partition("#")
    out = tmp_path / "figure.png"
    drawn = figures.paper_budget_figure(Path(folder), [Path(folder).parent / study], out)
    assert out.read_bytes().startswith(b"\x89PNG")
    assert drawn["coverage"]["AURORA-roll, paper run"] == ([256, 384, 512], [10, 20, 30])
    assert drawn["coverage"]["AURORA-roll, long (1)"] == ([384.0], [20.0])
    assert drawn["coverage"]["HC-nav, long (3)"] == ([384.0], [float(np.median([40, 50, 90]))])
    assert drawn["half_rolls"]["HC-nav, long (3)"] == ([384.0], [2.0])
    assert "HC-nav, paper run" not in drawn["coverage"]  # no paper run of HC-nav yet


def test_the_figure_command_names_its_arguments_when_they_are_wrong(capsys):
    assert figures.main(["only-one"]) == 2
    assert "usage: python -m aurora_studies.figures PAPER_FOLDER STUDY[,STUDY] OUT.png" in capsys.readouterr().err

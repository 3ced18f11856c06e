"""Reporters: what a run writes and shows as it goes."""

from aurora_core import hookimpl


@hookimpl
def register_reporter(registry):
    registry.add(
        "run-directory",
        "aurora_plugins.reporters.run_directory:RunDirectoryReporter",
        summary="config.json, metrics.jsonl and archive.npz (docs/run-directory.md)",
    )
    registry.add(
        "tensorboard",
        "aurora_plugins.reporters.tensorboard:TensorBoardReporter",
        summary="TensorBoard scalars and archive pictures under tb/ (tensorboardX)",
    )
    registry.add(
        "progress",
        "aurora_plugins.reporters.progress:ProgressReporter",
        summary="A progress bar and a summary line on stderr (rich)",
    )

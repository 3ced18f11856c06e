# The gates CI runs before the tests (.ci/gates), on every commit, with the tools the
# README's test command installs into .venv: `.venv/bin/pre-commit install` once.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff
        entry: .venv/bin/ruff check
        language: system
        types: [python]
        files: ^(aurora_core|plugins|tasks|aurora_studies|cli|examples|tests|benchmarks)/
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --check
        language: system
        types: [python]
        files: ^(aurora_core|plugins|tasks|aurora_studies|cli|examples|tests|benchmarks)/
      - id: pyright
        name: pyright
        entry: .venv/bin/pyright
        language: system
        types: [python]
        pass_filenames: false
      - id: import-contracts
        name: import contracts
        entry: .venv/bin/lint-imports
        language: system
        types: [python]
        pass_filenames: false

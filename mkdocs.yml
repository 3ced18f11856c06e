site_name: aurora
site_description: Unsupervised quality-diversity (AURORA) in JAX, with plugins.
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            show_root_heading: true
            members_order: source
            docstring_style: google
            show_signature_annotations: true
            separate_signature: true
nav:
  - Home: index.md
  - Quickstart: quickstart.md
  - Python API: python-api.md
  - Command line: cli.md
  - Plugins: plugins.md
  - Reference:
      - The Python API: reference/api.md
      - Protocols: reference/protocols.md
      - Records: reference/records.md
      - Result and metrics: reference/result.md
      - Conformance kit: reference/testing.md
      - Errors: reference/errors.md
  - Architecture: architecture.md
  - Re-evaluation: reevaluation.md
  - Reproduction: reproduction.md
  - "Reproduction: the studies":
      - "quick, original, the rerun": studies/quick-original-rerun.md
      - "quick, original, 10 seeds": studies/quick-original-10.md
      - "quick, full, 10 seeds": studies/quick-full-10.md
      - "long, original, 3 seeds": studies/long-original.md
      - "long, full, 3 seeds": studies/long-full.md
      - "long, original, 10 seeds (under way)": studies/long-original-10.md
  - "Reproduction: the first quick studies": reproduction-history.md
  - Pre-registrations: preregistrations.md
  - Experiments: experiments.md
  - Explorer: explore.md
  - Run directory: run-directory.md
  - Resume: resume.md
  - Robot: robot.md
  - Your own robot: robots.md
  - Simulators: simulators.md
  - Scale: scale.md
  - Benchmarks: benchmarks.md
  - Deviations: deviations.md
  - The original: original.md
  - Maze example: maze.md
  - The jax hang: hang.md
  - Development: development.md
not_in_nav: |
  experiments/*
  reproduction/*
# Pages link up out of docs/ to the repository's files (CHANGELOG.md, examples/),
# which GitHub resolves and the site does not hold; tests/docs/test_reference.py
# checks that every relative link resolves to a file of the repository.
validation:
  links:
    not_found: info
    unrecognized_links: ignore
    absolute_links: ignore

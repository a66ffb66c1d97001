# The documentation site: `make docs` builds it strictly into site/ (any warning fails).
# docs/reference/config.md and docs/reference/cli.md are written by scripts/ (the hook below
# runs them before each build); docs/reference/api/ pages are drawn from the docstrings by
# mkdocstrings.
site_name: dronesearch
site_description: Decentralized multi-agent RL for multi-target search by a team of drones
docs_dir: docs
site_dir: site
strict: true
# writes docs/reference/config.md and cli.md (when they changed) before each build
hooks:
  - scripts/docs_hooks.py

extra_css:
  - stylesheets/extra.css

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - navigation.footer
    - navigation.tracking
    - toc.follow
    - search.suggest
    - search.highlight
    - content.code.copy
  palette:
    - media: "(prefers-color-scheme: light)"
      scheme: default
      toggle:
        icon: material/brightness-7
        name: Switch to dark mode
    - media: "(prefers-color-scheme: dark)"
      scheme: slate
      toggle:
        icon: material/brightness-4
        name: Switch to light mode

# Strict: a page left out of the nav, a nav entry or a link to a missing file, a link to a
# missing anchor, an absolute link or one mkdocs cannot resolve is a warning, and
# `strict: true` (or `mkdocs build --strict`) turns every warning into an error.
validation:
  omitted_files: warn
  not_found: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # dronesearch/ at the repository root: its subpackages are links to envs/, agents/ ...
          paths: [.]
          options:
            # the env classes' tables are filled in at import time (envs.faces.fill_shared_docs)
            extensions:
              - scripts/griffe_shared_docs.py:SharedDocs
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            # a separate signature is formatted by a `ruff format` subprocess per signature
            # (seconds of the build); the parameter tables give the types instead
            separate_signature: false
            show_signature_annotations: false
            show_symbol_type_heading: true
            show_symbol_type_toc: true
            summary: true

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight:
      anchor_linenums: true
  - pymdownx.inlinehilite
  - pymdownx.superfences
  # docs/changelog.md includes the repository's CHANGELOG.md (one file, two places)
  - pymdownx.snippets:
      base_path: [.]
      check_paths: true

nav:
  - Home: index.md
  - Guide:
      - Architecture: ARCHITECTURE.md
      - Simulator: SIMULATOR.md
      - Lockstep training: LOCKSTEP.md
      - Sweeps and studies: SWEEPS.md
      - Reliability: RELIABILITY.md
      - Ecosystem: ECOSYSTEM.md
  - Results:
      - Overview: results/index.md
      - "Fig. 5: training": results/fig5-training.md
      - "Fig. 6: evaluation": results/fig6-evaluation.md
      - "Fig. 7: team size": results/fig7-team-size.md
      - "Fig. 8: targets": results/fig8-targets.md
      - Table I settings: results/table1-settings.md
      - What makes it learn: results/what-makes-it-learn.md
      - Observation features: results/observation-features.md
      - Parameter sharing: results/parameter-sharing.md
      - Hyperparameter study: results/hyperparameter-study.md
      - Uncertain worlds: results/uncertain-worlds.md
      - Differences from the paper: results/differences-from-paper.md
  - Reference:
      - Config files: reference/config.md
      - Command line: reference/cli.md
      - API:
          - envs: reference/api/envs.md
          - agents: reference/api/agents.md
          - experiment: reference/api/experiment.md
          - train: reference/api/train.md
          - eval: reference/api/eval.md
          - bench: reference/api/bench.md
          - sweeps: reference/api/sweeps.md
          - cli: reference/api/cli.md
  - Changelog: changelog.md

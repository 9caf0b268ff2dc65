site_name: swarm_abm
site_description: >-
  A Mesa 3 agent-based model of a robot swarm tracking a fast target, after Kwa, Philippot
  and Bouffanais, "Effect of Swarm Density on Collective Tracking Performance" (arXiv 2301.10692).
docs_dir: docs
site_dir: site
# The site builds and is browsed offline: no web fonts, no external assets, plain file links.
use_directory_urls: false
exclude_docs: |
  *.sqlite
  hooks.py
  fidelity/*.py
  fidelity/*.patch
theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
extra:
  # The offline plugin's search worker shim for pages opened from the file system: the
  # package iframe-worker 1.0.4 (MIT, docs/assets/vendor/iframe-worker/LICENSE), shipped
  # here; without this line the plugin would add it from a CDN.
  polyfills:
    - assets/vendor/iframe-worker/shim.js
extra_css:
  - assets/site.css
hooks:
  - docs/hooks.py
plugins:
  - search
  - offline
  - mkdocs-jupyter:
      execute: false
      include_source: true
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            # A constant's value longer than a line is "...": its docstring says what it is.
            extensions:
              - docs/hooks.py:ShortValues
            # [`name`][] in a docstring is found from where the docstring is.
            scoped_crossrefs: true
            relative_crossrefs: true
            # numba's functions take untyped arrays by design: no warning for a missing type.
            docstring_options:
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            members_order: source
            heading_level: 2
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Getting started: index.md
  - Tutorial (notebook): tutorial.ipynb
  - The model: model.md
  - "The model in ODD": odd.md
  - Fidelity to the paper: fidelity.md
  - Reproducing the paper:
      - reproducing.md
      - "Report: the whole paper": paper/report.md
      - "Report: the published curves": reproduction/report.md
  - Sweeps, stores and clusters: sweeps.md
  - The dashboard and teaching:
      - dashboard.md
      - Teaching with the dashboard: teaching.md
  - Beyond the paper:
      - beyond.md
      - "The k-rho landscape": landscape.md
      - "Report: the landscape": landscape/report.md
      - "Report: learning adaptive k": adaptive_k/search/report.md
      - "Report: learned on two sizes at once": adaptive_k/across/report.md
      - "Report: N = 100 and 150, never fitted on": landscape_unfitted/report.md
      - "Report: N = 70, a fit size": landscape_fit/report.md
      - "Report: N = 200, held out": landscape_heldout/report.md
      - "Report: the law on every size": law/report.md
      - "Report: both density drops": drops/report.md
      - "The rules on paired seeds": decide/index.md
      - "Report: the rules on paired seeds": decide/report.md
      - "Report: the rules after the drops, paired": drops/decide/report.md
  - Performance: performance.md
  - API reference:
      - api/index.md
      - The model: api/model.md
      - Algorithms and the fast engine: api/algorithms.md
      - The paper and sweeps: api/sweeps.md
      - The dashboard: api/dashboard.md
  - Development:
      - development.md
      - Contributing: contributing.md

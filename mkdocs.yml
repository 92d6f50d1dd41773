# The documentation site: `pip install -e ".[docs]" && mkdocs build --strict` (site/),
# `mkdocs serve -a 127.0.0.1:8000` to read it locally. docs/index.md says why MkDocs.
site_name: landsafe
site_description: Touchdown dynamics, terrain-related failure probability and landing-site safety of legged planetary landers
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

nav:
  - Home: index.md
  - Tutorials:
      - tutorials/index.md
      - "1. The default case study": tutorials/default-case-study.md
      - "2. Your own DTM and landing zone": tutorials/own-dtm.md
      - "3. A GNC dispersion change": tutorials/gnc-change.md
      - "4. On a SLURM cluster": tutorials/slurm.md
  - Figures: figures.md
  - Stages:
      - Architecture: architecture.md
      - Lander model: lander.md
      - Touchdown dynamics: touchdown.md
      - Campaigns: campaigns.md
      - Statistics: statistics.md
      - Terrain: terrain.md
      - Dispersion and HDA: dispersion.md
      - Assessment: assessment.md
      - Open readings: open-readings.md
  - Operations:
      - SLURM cluster: cluster.md
      - Testing: testing.md
  - Reference:
      - Configuration: configuration.md
      - API:
          - api/index.md
          - Configuration models: api/config.md
          - Lander: api/lander.md
          - Touchdown: api/touchdown.md
          - Campaigns: api/campaigns.md
          - Statistics: api/stats.md
          - Terrain and rasters: api/terrain.md
          - Dispersion: api/dispersion.md
          - Assessment: api/assessment.md
          - Files, paths, provenance: api/conventions.md

hooks:
  - docs/hooks/config_reference.py
  - docs/hooks/sphinx_roles.py

exclude_docs: |
  hooks/
  scripts/

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            show_signature_annotations: true
            members_order: source
            heading_level: 2
            merge_init_into_class: true

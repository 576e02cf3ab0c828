site_name: vpocket-crb
site_description: Planar multibody model (Exudyn) of a high-speed cylindrical roller bearing with V-shaped cage pockets
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - search.suggest
    - content.code.copy

nav:
  - Home: index.md
  - Model: model.md
  - Parameters: parameters.md
  - Cross-check: cross_check.md
  - Planar-joint variant: planar_joint_variant.md
  - Results: results.md
  - Uncertainty: uncertainty.md
  - Thermal network: thermal.md
  - Input checks: input_checks.md
  - Exudyn notes: exudyn_notes.md
  - Test quality: test_quality.md
  - Architecture: architecture.md
  - Tutorial:
      - The steps: tutorial.md
      - "Notebook 1: one roller": notebooks/step1_one_roller.py
      - "Notebook 2: traction": notebooks/step2_traction.py
      - "Notebook 3: all rollers": notebooks/step3_all_rollers.py
      - "Notebook 3b: one pocket wall": notebooks/step3b_pocket_wall.py
      - "Notebook 4: cage pockets": notebooks/step4_cage_pockets.py
      - "Notebook 5: guide land": notebooks/step5_guide_land.py
      - "Notebook 6: power loss": notebooks/step6_power_loss.py
  - API reference: api.md

validation:
  links:
    anchors: warn
    unrecognized_links: warn

markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
  - attr_list
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - pymdownx.highlight

extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js

hooks:
  - scripts/mkdocs_hooks.py

plugins:
  - search
  - mkdocs-jupyter:
      include: ["*/notebooks/step*.py"]
      execute: false
      include_source: true
      cache: false
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            heading_level: 2

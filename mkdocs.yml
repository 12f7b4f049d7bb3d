site_name: semiactive
site_description: Damping control in semi-active car suspensions
docs_dir: docs
strict: true
nav:
  - Getting started: index.md
  - Guides:
      - Scenario files: scenarios.md
      - Half car and full car: cars.md
      - Sweeps, resumable and distributed: sweeps.md
      - Optimising comfort and road holding: optimize.md
      - How to choose a control law: choosing_a_law.md
      - The engine, and extending it: engine.md
      - The engine's speed, session by session: speed_log.md
      - Inputs, errors and warnings: inputs.md
      - Ride indicators: indicators.md
      - Every control law compared: compare.md
      - Control timing: control_timing.md
  - Glossary: glossary.md
  - API reference: api.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: null
            show_source: false
            members_order: source
            show_root_heading: true

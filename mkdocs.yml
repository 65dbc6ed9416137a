# The user guide: `pip install ".[docs]"`, then `mkdocs serve` (http://127.0.0.1:8000)
# or `mkdocs build --strict --site-dir DIR`. Pages are in guide/; docs/ holds the
# experiment's generated tables (phfast paper), which the pages name by path.
site_name: phfast user guide
site_description: Rust-accelerated Pythagorean-hodograph path planning for UAVs
docs_dir: guide
theme:
  name: mkdocs
  navigation_depth: 3
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code
nav:
  - Home: index.md
  - Tour: tour.md
  - Scenario files: scenarios.md
  - Command line: cli.md
  - "Flight and export": flight.md
  - "3-D flight and export": flight3.md
  - API reference:
      - phfast: api/index.md
      - phfast._core (Rust extension): api/core.md
      - Obstacles, cases, errors: api/geometry.md
      - phfast.planning: api/planning.md
      - phfast.swarm: api/swarm.md
      - phfast.flight: api/flight.md
      - Scenario files (phfast.scenario, phfast.swarm_io): api/scenario.md
      - phfast.experiments: api/experiments.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          # The compiled extension is documented from its stub, python/phfast/_core.pyi:
          # griffe reads sources and stubs only, it never imports phfast.
          options:
            allow_inspection: false
            # Stub-only overloads (phfast._core.separation_matrix) become members too.
            extensions:
              - guide_tools/stub_overloads.py:StubOverloads
            docstring_style: null
            show_root_heading: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_[^_]"]
            show_if_no_docstring: true
            heading_level: 2

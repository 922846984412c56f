# The documentation site: `mkdocs build --strict` (ctest docs_site) builds it into site/.
site_name: quadmc
site_description: Monte Carlo robustness studies of quadrotor trajectory-tracking controllers
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false
theme:
  name: mkdocs
markdown_extensions:
  - tables
  - fenced_code
  - toc:
      permalink: true
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Guides:
      - Running quadmc: guide/running.md
      - Studies: guide/studies.md
      - The config file: guide/config.md
      - Output files: guide/output-files.md
  - How-to:
      - Sweeps and margins: howto/sweeps-margins.md
      - Sensitivity indices: howto/sensitivity.md
      - Rare failures and worst cases: howto/rare-events.md
      - Python: howto/python.md
      - Criteria for CI: howto/ci.md
      - A cluster: howto/cluster.md
      - Figures and reports: howto/figures.md
      - Your own controller: howto/own-controller.md
  - Reference:
      - Commands: reference/cli.md
      - Config keys: reference/config.md
      - Exit codes: reference/exit-codes.md
      - HDF5 layout: reference/output.md
      - Plug-in ABI: plugins.md
  - Explanation:
      - Plants and controllers: explanation/controllers.md
      - What is simulated: explanation/model.md
      - What the studies show: explanation/findings.md
      - Every claim checked: claims.md
      - Design: design.md
      - Performance: performance.md
      - For developers: development.md

# pip install -e '.[docs]' && mkdocs build --strict: the report and the docs pages as a site (plain
# MkDocs theme; pymdown-extensions' arithmatex marks the captions' $...$ for MathJax, loaded by the page)
site_name: ctlrl
docs_dir: docs
site_dir: build/site
strict: true
nav:
  - Home: index.md
  - Report: report/index.md
  - Chapters:
      - Chapter 3: report/chapter3.md
      - Chapter 4: report/chapter4.md
      - Chapter 5: report/chapter5.md
      - Chapter 6: report/chapter6.md
  - Claims: claims.md
  - Experiments: experiments.md
  - Choices: choices.md
  - Reproducibility: reproducibility.md
  - Results database: store.md
  - Speed: speed.md
  - Ray cluster: cluster.md
  - Extending: extending.md
  - Layout: layout.md
  - Architecture: architecture.md
  - Status: status.md
markdown_extensions:
  - pymdownx.arithmatex:
      generic: true
extra_css:
  - css/verdicts.css
extra_javascript:
  - js/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js
not_in_nav: |
  readings/*.md
  journal/*.md
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

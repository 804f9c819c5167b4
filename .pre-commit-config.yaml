# pre-commit install: ruff lints and formats each commit as CI checks it (pyproject.toml [tool.ruff])
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff
      - id: ruff-format

"""Bundled study files (docs/studies.md): ``paper_study.toml``, the paper's Sec. IV example."""

"""Studies as files: a TOML study (`schema`), run case by case (`run`) into one results file.

docs/studies.md describes the study file, every key, and the results file's layout.
"""

from flexloads.study.run import open_results, run_case, run_study, study_dataset, write_results
from flexloads.study.schema import Case, Study, StudyFile, load_study, parse_study

__all__ = [
    "Case",
    "Study",
    "StudyFile",
    "load_study",
    "open_results",
    "parse_study",
    "run_case",
    "run_study",
    "study_dataset",
    "write_results",
]

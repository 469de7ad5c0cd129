"""docs/studies.md's study-file reference is the one generated from the reader's own field table
and the metric library, and the bundled example study is valid against the bundled vehicle."""

from pathlib import Path

import offhighway as oh
from offhighway.study.checks import check_spec
from offhighway.study.evaluate import StudyContext
from offhighway.study.spec import reference_markdown

ROOT = Path(__file__).resolve().parents[2]


def test_reference_is_current():
    text = (ROOT / "docs" / "studies.md").read_text()
    a = text.index("<!-- BEGIN GENERATED REFERENCE -->") + len("<!-- BEGIN GENERATED REFERENCE -->")
    b = text.index("<!-- END GENERATED REFERENCE -->")
    assert text[a:b].strip() == reference_markdown().strip(), (
        "regenerate the block from offhighway.study.spec.reference_markdown()"
    )


def test_example_study_is_valid():
    st = oh.study.load(ROOT / "examples" / "front_axle_comfort.toml")
    check_spec(st.spec, StudyContext(st.spec))
    assert len(st.spec.load_cases) == 3 and len(st.spec.objectives) == 2

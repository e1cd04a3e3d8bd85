"""The package can be cited and depended on: LICENSE, CITATION.cff, pyproject's metadata, --version.

One version (``twoport.__version__``, read by pyproject as its dynamic version and written in
CITATION.cff), one licence (MIT: the SPDX expression, the LICENSE file's text, CITATION.cff), and
the paper's reference equal to the book's bibliography entry.
"""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import yaml

import twoport

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
CFF = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))

#: The MIT licence's operative sentences (https://opensource.org/license/mit), whitespace folded.
MIT = (
    "Permission is hereby granted, free of charge, to any person obtaining a copy of this "
    "software and associated documentation files (the \"Software\"), to deal in the Software "
    "without restriction, including without limitation the rights to use, copy, modify, merge, "
    "publish, distribute, sublicense, and/or sell copies of the Software, and to permit persons "
    "to whom the Software is furnished to do so, subject to the following conditions:",
    "THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,",
)


def _fold(text):
    return " ".join(text.split())


def test_the_licence_is_mit_everywhere():
    assert PROJECT["license"] == "MIT"  # an SPDX expression (PEP 639), not the old table
    assert PROJECT["license-files"] == ["LICENSE"]
    text = _fold((ROOT / "LICENSE").read_text(encoding="utf-8"))
    assert text.startswith("MIT License Copyright (c) 2026 ")
    for sentence in MIT:
        assert sentence in text
    assert CFF["license"] == "MIT"
    # with an SPDX expression a License :: classifier is an error for setuptools >= 77
    assert not [c for c in PROJECT["classifiers"] if c.startswith("License ::")]


def test_one_version():
    assert PROJECT["dynamic"] == ["version"] and "version" not in PROJECT
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert pyproject["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "twoport.__version__"}
    assert re.fullmatch(r"[0-9]+\.[0-9]+\.[0-9]+", twoport.__version__)
    assert CFF["version"] == twoport.__version__


def test_python_m_twoport_version():
    r = subprocess.run(
        [sys.executable, "-m", "twoport", "--version"], capture_output=True, text=True
    )
    assert (r.returncode, r.stdout, r.stderr) == (0, f"twoport {twoport.__version__}\n", "")


def test_the_metadata_names_no_made_up_address():
    # the repository address is not published yet (_config.yml): no project URL, no DOI
    assert "urls" not in PROJECT
    assert not {"url", "repository-code", "doi"} & set(CFF)
    assert PROJECT["keywords"] and PROJECT["classifiers"]
    assert "Typing :: Typed" in PROJECT["classifiers"]
    assert (ROOT / "pkg" / "twoport" / "py.typed").exists()


def _bib_entry(key):
    bib = (ROOT / "book" / "references.bib").read_text(encoding="utf-8")
    body = re.search(r"@\w+\{" + key + r",(.*?)\n\}", bib, re.S).group(1)
    return {k: v for k, v in re.findall(r"(\w+)\s*=\s*\{(.*)\},?\s*$", body, re.M)}


def test_the_paper_is_cited_as_the_book_cites_it():
    assert CFF["cff-version"] == "1.2.0" and CFF["type"] == "software"
    (paper,) = CFF["references"]
    bib = _bib_entry("adams1998")
    assert paper["type"] == "conference-paper"
    assert paper["title"] == bib["title"]
    names = [f"{a['family-names']}, {a['given-names']}" for a in paper["authors"]]
    assert " and ".join(names) == bib["author"]
    assert paper["collection-title"] == bib["booktitle"]
    assert str(paper["year"]) == bib["year"]
    assert f"{paper['start']}--{paper['end']}" == bib["pages"]

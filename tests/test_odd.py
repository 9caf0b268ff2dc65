"""docs/odd.md, the model in the ODD protocol: in the protocol's order, tied to the code.

Its tables are written from the code (scripts/odd.py); its process overview is the order in
which the compiled step calls its parts; every name of the code it links to exists.
"""

import ast
import importlib
import importlib.util
import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from conftest import script

from swarm_abm import kernel, params

ROOT = Path(__file__).resolve().parent.parent
ODD = ROOT / "docs" / "odd.md"

ELEMENTS = [
    "Purpose and patterns",
    "Entities, state variables, and scales",
    "Process overview and scheduling",
    "Design concepts",
    "Initialization",
    "Input data",
    "Submodels",
]
"""The protocol's seven elements, in its order (Grimm et al. 2020)."""
DESIGN_CONCEPTS = [
    "Basic principles",
    "Emergence",
    "Adaptation",
    "Objectives",
    "Learning",
    "Prediction",
    "Sensing",
    "Interaction",
    "Stochasticity",
    "Collectives",
    "Observation",
]
"""Its design concepts, in its order."""

API_LINK = re.compile(r"\]\(api/\w+\.md#(swarm_abm[\w.]*)\)")


def writer():
    """scripts/odd.py, imported from its file."""
    return script("scripts/odd.py", "odd_tables")


def sections(text: str, level: str) -> dict[str, str]:
    """The text under each heading of ``level`` (``##``), by its title."""
    parts = re.split(rf"^{level} (.+)$", text, flags=re.MULTILINE)
    return dict(zip(parts[1::2], parts[2::2], strict=True))


def resolve(name: str):
    """The object of the package a dotted name names (its longest importable module first)."""
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            found = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attribute in parts[cut:]:
            found = getattr(found, attribute)
        return found
    raise ModuleNotFoundError(name)


def test_the_tables_are_the_codes():
    # In a process of its own: the package's strategies, not those a plugin of this
    # session may have added (docs/contributing.md adds one so, and every test passes).
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "odd.py"), "--check"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr + "(run .venv/bin/python scripts/odd.py)"


def test_a_changed_parameter_or_strategy_would_show_as_a_stale_table(monkeypatch):
    odd, text = writer(), ODD.read_text()
    spec = params.PARAMETERS["k"]
    monkeypatch.setitem(params.PARAMETERS, "k", spec._replace(meaning="something else"))
    assert "| `k` | something else |" in odd.written(text)
    monkeypatch.undo()
    adaptive = params.STRATEGY["adaptive"]
    monkeypatch.setitem(params.STRATEGY, "adaptive", adaptive.__class__("adaptive", "changed"))
    assert "| `adaptive` | changed |" in odd.written(text)


def test_the_elements_and_design_concepts_are_the_protocols_in_its_order():
    text = ODD.read_text()
    elements = list(sections(text, "##"))
    numbered = [f"{n}. {name}" for n, name in enumerate(ELEMENTS, 1)]
    assert [e for e in elements if re.match(r"\d\. ", e)] == numbered
    concepts = sections(sections(text, "##")["4. Design concepts"], "###")
    assert list(concepts) == DESIGN_CONCEPTS


def test_each_element_and_concept_points_to_the_code_that_does_it():
    text = ODD.read_text()
    parts = {**sections(text, "##"), **sections(sections(text, "##")["4. Design concepts"], "###")}
    for title in [f"{n}. {name}" for n, name in enumerate(ELEMENTS, 1)] + DESIGN_CONCEPTS:
        body = parts[title]
        if title == "4. Design concepts":
            continue  # its concepts point, each
        assert API_LINK.search(body) or "swarm_abm/" in body, f"{title}: no pointer to the code"


def test_every_name_of_the_code_it_gives_exists():
    text = ODD.read_text()
    named = set(API_LINK.findall(text)) | set(re.findall(r"`(swarm_abm/[\w/]+\.\w+)`", text))
    assert len(named) > 30
    for name in named:
        if "/" in name:
            assert (ROOT / name).is_file(), name
        else:
            resolve(name)  # raises for a name that is not there
    for name in re.findall(r"`((?:batch|scripts)/\w+\.py)`", text):
        assert (ROOT / name).is_file(), name


def calls_of_the_step() -> list:
    """What the compiled step calls in each step, in order (``swarm_abm.kernel.run``'s loop)."""
    tree = ast.parse(inspect.getsource(kernel))
    (run,) = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "run"]
    (loop,) = [n for n in run.body if isinstance(n, ast.For)]
    calls = sorted(
        (n for n in ast.walk(loop) if isinstance(n, ast.Call)),
        key=lambda n: (n.lineno, n.col_offset),
    )
    found = []
    for call in calls:
        source = ast.unparse(call.func)  # alg.sense, coverage, range
        head, *rest = source.split(".")
        target = vars(kernel).get(head)
        for attribute in rest:
            target = getattr(target, attribute, None)
        if target is not None and getattr(target, "__module__", "").startswith("swarm_abm"):
            found.append(target)
    return found


def test_the_process_overview_is_the_order_the_step_calls_its_parts():
    overview = sections(ODD.read_text(), "##")["3. Process overview and scheduling"]
    items = re.findall(r"^\d+\. \[[^\]]*\]\(api/\w+\.md#(swarm_abm[\w.]+)\)", overview, re.M)
    assert len(items) >= 7
    assert [resolve(name) for name in items] == calls_of_the_step()


def test_the_page_is_in_the_sites_nav():
    class Loader(yaml.SafeLoader):
        pass

    Loader.add_multi_constructor("", lambda loader, suffix, node: None)  # !relative etc.
    config = yaml.load((ROOT / "mkdocs.yml").read_text(), Loader=Loader)

    def pages(entry):
        if isinstance(entry, str):
            yield entry
        elif isinstance(entry, dict):
            for value in entry.values():
                yield from pages(value)
        elif isinstance(entry, list):
            for value in entry:
                yield from pages(value)

    assert "odd.md" in set(pages(config["nav"]))


@pytest.mark.parametrize("name", ["Swarm", "TargetState"])
def test_every_state_variable_is_described_where_it_is_declared(name):
    cls = resolve(f"swarm_abm.algorithms.{name}")
    assert set(writer().attributes(cls)) == set(cls._fields)


def test_the_readme_and_the_odd_cite_as_citation_cff_does():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert f'version = "{cff["version"]}"' in pyproject
    paper = cff["preferred-citation"]
    arxiv = next(i["value"] for i in paper["identifiers"] if i["value"].startswith("arXiv:"))
    assert paper["doi"] in {i["value"] for i in paper["identifiers"] if i["type"] == "doi"}
    readme = (ROOT / "README.md").read_text().split("## Citing", 1)[1]
    odd = ODD.read_text().split("## Citing", 1)[1]
    for text in (readme, odd):
        text = " ".join(text.split())
        assert f"doi:{paper['doi']}" in text and arxiv.replace(":", " ") in text
        assert f"{paper['year']}" in text and f"swarm_abm* {cff['version']}" in text
        for author in paper["authors"]:
            assert f"{author['given-names'][0]}. " in text and author["family-names"] in text
        assert paper["title"].lower() in text.lower()


def test_the_model_pages_table_of_parameters_names_every_parameter():
    # docs/model.md's own table (with the paper's values) beside the ODD's written one.
    text = (ROOT / "docs" / "model.md").read_text()
    table = sections(text, "##")["Parameters"]
    named = re.findall(r"`(\w+)`", " ".join(re.findall(r"^\| ([^|]+) \|", table, re.M)))
    assert sorted(named) == sorted(params.PARAMETERS)

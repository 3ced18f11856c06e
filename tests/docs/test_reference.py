"""The reference site: it lists every public name, and every relative link of the
docs resolves. `mkdocs build --strict` itself runs in .ci/gates."""

import re
from pathlib import Path

import aurora_core

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "docs" / "reference"
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def reference_text() -> str:
    return "\n".join(path.read_text() for path in sorted(REFERENCE.glob("*.md")))


def test_the_reference_lists_every_public_name():
    text = reference_text()
    whole_modules = set(re.findall(r"^::: (aurora_core\.\w+)$", text, re.M))
    for name in aurora_core.__all__:
        value = getattr(aurora_core, name)
        module = getattr(value, "__module__", None)
        listed = re.search(rf"^::: aurora_core\.[\w.]*\b{re.escape(name)}$", text, re.M)
        assert listed or module in whole_modules, f"{name} is in no reference page"


def test_the_reference_documents_the_plugin_api_modules_whole():
    text = reference_text()
    for module in ("aurora_core.protocols", "aurora_core.records", "aurora_core.testing", "aurora_core.errors"):
        assert re.search(rf"^::: {re.escape(module)}$", text, re.M), module


def test_every_page_of_the_site_is_in_its_nav():
    nav = (ROOT / "mkdocs.yml").read_text()
    pages = [*(ROOT / "docs").glob("*.md"), *(ROOT / "docs" / "studies").glob("*.md"), *REFERENCE.glob("*.md")]
    for page in sorted(pages):
        assert str(page.relative_to(ROOT / "docs")) in nav, page


def test_every_relative_link_of_the_docs_and_the_readme_resolves():
    broken = []
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        for target in LINK.findall(page.read_text()):
            if "://" in target or target.startswith("mailto:"):
                continue
            if not (page.parent / target).exists():
                broken.append(f"{page.relative_to(ROOT)} -> {target}")
    assert not broken, broken

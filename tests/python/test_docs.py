"""The user guide and the API reference say what the package does: api.md is generated from the
docstrings and up to date, names every public name, and the guide's links and commands exist."""

import re
import subprocess
import sys

import brachiate
from brachiate.cli import build_parser


def test_api_reference_is_up_to_date(source_dir):
    r = subprocess.run([sys.executable, str(source_dir / "docs" / "generate_api.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr


def test_api_reference_has_a_section_for_every_public_name(source_dir):
    text = (source_dir / "docs" / "api.md").read_text()
    headings = set(re.findall(r"^### `([\w.]+)`", text, flags=re.M))
    missing = [n for n in brachiate.__all__ if n not in headings]
    assert not missing, missing
    for n in ("Scene", "plan", "animate", "export", "PhysicsSettings", "BlendSolver"):
        section = text.split(f"### `{n}`", 1)[1].split("\n### ", 1)[0]
        assert len(section.strip()) > 40, f"{n} has no documentation"


def test_guide_links_resolve_and_its_commands_exist(source_dir):
    guide = (source_dir / "docs" / "guide.md").read_text()
    for title in ("Quick start", "The desktop editor", "Command line", "Scripting", "File formats", "Parameters",
                  "Troubleshooting"):
        assert re.search(rf"^## {title}", guide, flags=re.M), title
    for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", guide):
        if "://" not in target:
            assert (source_dir / "docs" / target).resolve().exists(), target
    for word in ("xvfb-run", "no path", "missed handhold", "parameters.md"):
        assert word in guide
    commands = set(re.findall(r"^\| `(\w+)[ `]", guide.split("## Command line", 1)[1].split("\n## ", 1)[0], flags=re.M))
    sub = next(a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction")
    assert commands == set(sub.choices), (commands, set(sub.choices))


def test_readme_links_to_the_docs(source_dir):
    readme = (source_dir / "README.md").read_text()
    assert "docs/guide.md" in readme and "docs/api.md" in readme
    assert "pip install ." in readme

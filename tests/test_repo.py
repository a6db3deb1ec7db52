"""The repository keeps its promises: CI runs the README's test command; layout."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- commands -->\s*```sh\n(.*?)```", text, re.S)
    assert block, "README lost its commands block"
    return [line for line in block.group(1).splitlines() if line and not line.startswith("#")]


def test_ci_runs_exactly_the_readme_test_command():
    commands = readme_commands()
    assert len(commands) == 2
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    test_cmd = commands[1]
    setup, _, run_tests = test_cmd.partition(" && ")
    assert setup in ci and run_tests in ci, (setup, run_tests, ci)


def test_layout():
    for name in ("pyproject.toml", "README.md", "bumpdemo", "shaders", "assets", "tests",
                 "tools", "benchmarks", ".ci/run"):
        assert (ROOT / name).exists(), name


#: What the repository's top level may hold (tracked files only: build products and
#: virtual environments are not the repository's).
TOP_LEVEL = frozenset({"pyproject.toml", "README.md", "LICENSE", ".gitignore", "bumpdemo",
                       "shaders", "assets", "tests", "tools", ".ci", "docs", "benchmarks"})


def test_no_unexpected_files_at_the_top_level():
    """A stray file at the root (a screenshot, a scratch script) fails here, not in review."""
    import shutil
    import subprocess

    import pytest

    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout (an sdist or wheel has no git ls-files)")
    tracked = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True,
                             check=True).stdout.decode().split("\0")
    top = {path.split("/", 1)[0] for path in tracked if path}
    assert top <= TOP_LEVEL, f"unexpected at the top level: {sorted(top - TOP_LEVEL)}"


def test_readme_api_example_runs(renderer):
    """The README's five-line API example works as written (it renders real frames)."""
    import numpy as np

    text = (ROOT / "README.md").read_text()
    block = re.search(r"## API in five lines\s*```python\n(.*?)```", text, re.S)
    assert block, "README lost its API example"
    namespace: dict = {}
    exec(compile(block.group(1), "README.md", "exec"), namespace)  # noqa: S102
    image, frames, mesh = namespace["image"], namespace["frames"], namespace["mesh"]
    assert image.shape == (512, 512, 3) and image.dtype == np.uint8 and image.std() > 5
    assert len(frames) == 12 and not np.array_equal(frames[0], frames[3])
    assert mesh.position.shape == (65 * 33, 3)


def test_package_metadata_is_ready_to_publish():
    import tomllib

    import bumpdemo

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "version" not in project and project["dynamic"] == ["version"]  # defined once
    assert re.fullmatch(r"\d+\.\d+\.\d+", bumpdemo.__version__)
    license_text = (ROOT / "LICENSE").read_text()
    assert license_text.startswith("MIT License") and project["license"] == {"text": "MIT"}
    assert "License :: OSI Approved :: MIT License" in project["classifiers"]
    assert "urls" not in project  # no made-up homepage
    assert any(d.startswith("matplotlib") for d in project["optional-dependencies"]["test"])
    assert any(d.startswith("tomli") and "python_version < '3.11'" in d
               for d in project["dependencies"])


def test_bootstrap_installs_python3_venv_where_venv_is_missing(tmp_path):
    """tools/bootstrap.sh against stubs of dpkg-query, apt-get, sudo and a python whose
    venv module cannot bootstrap pip (Debian without python3-venv)."""
    import os
    import shutil
    import subprocess

    (tmp_path / "tools").mkdir()
    shutil.copy(ROOT / "tools" / "bootstrap.sh", tmp_path / "tools")
    bin_dir, log = tmp_path / "bin", tmp_path / "log"
    bin_dir.mkdir()
    stubs = {
        "dpkg-query": 'case "${@: -1}" in *-venv) exit 1;; *) echo "install ok installed";; esac',
        "apt-get": 'echo "apt-get $*" >> "$LOG"',
        "sudo": '"$@"',
        "python3": 'case "$*" in *ensurepip*) exit 1;; *version_info*) echo 3.11;;'
                   ' --version) echo Python 3.11;; "-m venv .venv") mkdir -p .venv/bin &&'
                   ' cp "$0" .venv/bin/python;; *"-m pip"*) echo "pip $*" >> "$LOG";; esac',
    }
    for name, body in stubs.items():
        (bin_dir / name).write_text(f"#!/bin/bash\n{body}\n")
        (bin_dir / name).chmod(0o755)
    env = dict(os.environ, PATH=f"{bin_dir}:/usr/bin:/bin", LOG=str(log))
    proc = subprocess.run(["bash", "tools/bootstrap.sh"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    calls = log.read_text().splitlines()
    assert any(c.startswith("apt-get install") and c.endswith(" python3.11-venv")
               for c in calls), calls
    assert any("pip install" in c and "-e .[test]" in c for c in calls), calls
    said = [line for line in proc.stderr.splitlines() if line.startswith("bootstrap: ")]
    assert any("installing system packages: python3.11-venv" in s for s in said), said
    assert any("creating the virtual environment" in s for s in said), said


def test_readme_stays_short_and_links_what_moved_to_docs():
    """A newcomer reads the README to the end (issue 21): under 250 lines, the details in
    docs/, each linked and there."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(text.splitlines()) < 250
    for doc in ("usage", "scene", "techniques", "combiners", "speed", "promises", "limits",
                "architecture", "layout"):
        assert f"](docs/{doc}.md)" in text, doc
        assert (ROOT / "docs" / f"{doc}.md").is_file(), doc


def test_test_modules_share_helpers_through_helpers_and_conftest_only():
    """What several test modules use lives in tests/helpers.py (functions) or
    conftest.py (fixtures): a test module imported by another would run its module
    fixtures and hide where a helper is defined."""
    pattern = re.compile(r"^\s*(from\s+(\.|tests\.)(extremes\.)?test_\w+\s+import|"
                         r"import\s+tests\.(extremes\.)?test_)", re.MULTILINE)
    offenders = [str(p.relative_to(ROOT)) for p in sorted((ROOT / "tests").rglob("*.py"))
                 if pattern.search(p.read_text(encoding="utf-8"))]
    assert offenders == []

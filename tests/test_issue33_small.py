"""Issue 33's smaller things: ``help`` and ``-V``, ``view --backend``/``-v``, Enter's
shortest light values, the default scene's highlight, README's exponent, the viewer's
keys in ``list`` order and ``tools/bootstrap.sh --no-system``."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from bumpdemo import __version__, cli
from bumpdemo.scene import Scene, field
from bumpdemo.scene_text import shortest_decimals, shot_command
from bumpdemo.techniques.reference.technique import FP64_EXTENSION
from bumpdemo.viewer.app import shortest_light
from tests.helpers import ViewerProcess, assert_one_line_error
from tests.helpers import run_bumpdemo as run_cli

ROOT = Path(__file__).resolve().parents[1]


def test_help_is_the_top_level_help() -> None:
    proc, expected = run_cli("help"), run_cli("--help")
    assert proc.returncode == 0 and proc.stdout == expected.stdout
    assert "help COMMAND" in proc.stdout


@pytest.mark.parametrize("name", ["shot", "view", "cache"])
def test_help_command_is_the_command_help(name: str) -> None:
    proc, expected = run_cli("help", name), run_cli(name, "--help")
    assert proc.returncode == 0 and proc.stdout == expected.stdout
    assert proc.stdout.startswith(f"usage: bumpdemo {name}")


def test_help_of_an_unknown_command_is_one_line() -> None:
    assert_one_line_error(run_cli("help", "shoot"), "did you mean 'shot'?")
    assert_one_line_error(run_cli("help", "shot", "view"), "at most one command")


def test_help_is_not_a_command_of_the_table() -> None:
    assert "help" not in cli.SUBCOMMANDS  # README's list and --help stay the table's


@pytest.mark.parametrize("flag", ["-V", "--version"])
def test_version(flag: str) -> None:
    proc = run_cli(flag)
    assert proc.returncode == 0 and proc.stdout == f"bumpdemo {__version__}\n"


# ---- view --backend and -v, like every other rendering command ----
def test_view_takes_backend_and_verbose() -> None:
    args = cli.build_parser(["view"]).parse_args(["view", "--backend", "glfw", "-v"])
    assert (args.backend, args.verbose) == ("glfw", True)
    args = cli.build_parser(["view"]).parse_args(["view"])
    assert (args.backend, args.verbose) == ("auto", False)


@pytest.mark.parametrize("backend", ["egl", "osmesa", "native"])
def test_view_refuses_a_headless_backend_in_one_line(backend: str) -> None:
    assert_one_line_error(run_cli("view", "--backend", backend),
                          f"`bumpdemo shot --backend {backend}`")


def test_view_verbose_names_the_window_context(display: str, tmp_path: Path) -> None:
    viewer = ViewerProcess(display, tmp_path, "--size", "64x48", "--paused", "-v",
                           "--backend", "glfw")
    try:
        viewer.quit()
        code, _out, err = viewer.finish()
    finally:
        viewer.kill()
    assert code == 0, err
    said = [line for line in err.splitlines() if line.startswith("bumpdemo: backend ")]
    assert len(said) == 1 and "renderer" in said[0] and "OpenGL" in said[0], err


# ---- Enter's light: the shortest decimals that remake the frame byte for byte ----
def _printed_light(scene: Scene, technique: str) -> tuple[float, ...]:
    """The light that Enter's command sets, read back as `shot` reads it."""
    words = shlex.split(shot_command(scene, technique, (64, 48)))
    (item,) = [w for w in words if w.startswith("light=")]
    assert all(len(x.lstrip("-").replace(".", "").lstrip("0")) <= 10
               for x in item.removeprefix("light=").split(",")) or technique == "reference", item
    return field("light").parse(item.removeprefix("light="))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_enters_short_light_remakes_the_frame_byte_for_byte(renderer, seed: int) -> None:
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=3)
    light = tuple(float(x) for x in direction / np.linalg.norm(direction) * rng.uniform(1.5, 6))
    scene = Scene(light=light, model_rotation=tuple(float(x) for x in rng.uniform(-40, 40, 3)))
    fp64 = np.float64 if FP64_EXTENSION in renderer.ctx.extensions else np.float32
    for technique in ("dot3", "emboss", "perpixel", "textured", "reference"):
        short = shortest_light(scene, fp64 if technique == "reference" else None)
        printed = scene.replace(light=_printed_light(short, technique))
        original = renderer.render(scene, technique, (64, 48))
        assert np.array_equal(renderer.render(printed, technique, (64, 48)), original), technique
    short = shortest_light(scene)
    assert len(",".join(map(repr, short.light))) < len(",".join(map(repr, scene.light)))


def test_shortest_decimals_cuts_each_number_while_the_test_holds() -> None:
    assert shortest_decimals((0.9773899927994198, 2.0), lambda v: True) == (1.0, 2.0)
    assert shortest_decimals((0.9773899927994198,), lambda v: False) == (0.9773899927994198,)
    same32 = np.float32(0.9773899927994198)
    assert shortest_decimals((0.9773899927994198,), lambda v: np.float32(v[0]) == same32
                             ) == (0.97739,)


# ---- the default scene's specular highlight reads ----
#: At 256×256, specular on minus off, in the brightest channel, on the torus' pixels: more
#: than HIGHLIGHT_LEVELS on at least HIGHLIGHT_SHARE of them, and a peak of HIGHLIGHT_PEAK.
#: The light of before (1.2, 2.2, 3.4), near the camera, lit the highlight's bricks fully
#: already: 0% above 32 levels, peak 24 (dot3) to 26 (perpixel). Now: dot3 4.2%, peak 73;
#: perpixel 4.8%, 72; reference 4.8%, 72.
HIGHLIGHT_LEVELS, HIGHLIGHT_SHARE, HIGHLIGHT_PEAK = 32, 0.035, 64


@pytest.mark.parametrize("technique", ["dot3", "perpixel", "reference"])
def test_the_default_scenes_specular_highlight_reads(renderer, technique: str) -> None:
    """The highlight adds to the picture (never takes away) and clearly: the light sits
    beside and above the torus, so the bricks facing the half-angle vector are lit
    only part way and the specular term has room below the clamp at 1."""
    scene = Scene()
    on = renderer.render(scene, technique, (256, 256)).astype(int)
    covered = renderer.target.read_coverage()
    off = renderer.render(scene.replace(specular=False), technique, (256, 256)).astype(int)
    added = (on - off).max(axis=-1)[covered]
    assert covered.mean() > 0.3 and (on - off)[covered].min() >= 0
    share = float((added > HIGHLIGHT_LEVELS).mean())
    assert share >= HIGHLIGHT_SHARE and added.max() >= HIGHLIGHT_PEAK, (share, added.max())


# ---- README's exponent: the one the default scene draws ----
@pytest.mark.parametrize("doc", ["README.md", "docs/techniques.md"])
def test_the_profiles_specular_exponents_are_the_default_scenes(doc: str) -> None:
    """README and docs/techniques.md name each profile's specular `(N'·H)^k` with k
    the power the default shininess is drawn with (GeForce3 32, not its maximum 64)."""
    from bumpdemo.techniques.dot3.exponent import specular_power

    text = " ".join((ROOT / doc).read_text(encoding="utf-8").split())
    for profile, label in (("geforce3", "GeForce3"), ("geforce256", "GeForce 256")):
        found = re.search(rf"\*\*{label}\*\* \([^)]*?specular `\(N'·H\)\^(\d+)`", text)
        assert found, (doc, label)
        assert int(found.group(1)) == specular_power(Scene(profile=profile)), (doc, label)


# ---- the viewer's number keys in `bumpdemo list` order ----
def test_the_number_keys_follow_bumpdemo_lists_order() -> None:
    from bumpdemo.viewer.controls import digit_techniques, help_text

    listing = run_cli("list").stdout.split("\n\n")[0].splitlines()[1:]
    listed = [line.split()[0] for line in listing]
    assert listed == list(digit_techniques()[:len(listed)])
    assert f"1 .. {len(listed)}" in help_text()


# ---- tools/bootstrap.sh --no-system, and never a prompt ----
FAKE_TOOL = """#!/bin/bash
printf '%s %s|%s\\n' "$(basename "$0")" "$*" "${DEBIAN_FRONTEND:-}" >> "$FAKE_LOG"
case "$(basename "$0") $*" in
  "id -u") echo 1000 ;;
  "dpkg-query "*) exit 1 ;;
  "sudo -n "*) shift; exec "$@" ;;
  "sudo "*) echo "sudo would ask a password" >&2; exit 1 ;;
  *" -m venv .venv") mkdir -p .venv/bin && cp "$0" .venv/bin/python ;;
  *" --version") echo "Python 3.fake" ;;
esac
"""


def _bootstrap(tmp_path: Path, *args: str) -> tuple[subprocess.CompletedProcess, list[str]]:
    """tools/bootstrap.sh run in a copy of the project folder, with apt-get, dpkg-query,
    sudo, id and Python faked (each call logged): nothing is installed."""
    (tmp_path / "tools").mkdir(parents=True)
    shutil.copy(ROOT / "tools" / "bootstrap.sh", tmp_path / "tools")
    fakes = tmp_path / "fakes"
    fakes.mkdir()
    for tool in ("apt-get", "dpkg-query", "sudo", "id", "python-fake"):
        (fakes / tool).write_text(FAKE_TOOL)
        (fakes / tool).chmod(0o755)
    log = tmp_path / "calls.log"
    log.touch()
    env = {**os.environ, "PATH": f"{fakes}:{os.environ['PATH']}", "FAKE_LOG": str(log),
           "PYTHON": str(fakes / "python-fake")}
    env.pop("DEBIAN_FRONTEND", None)
    proc = subprocess.run(["bash", str(tmp_path / "tools" / "bootstrap.sh"), *args],
                          env=env, capture_output=True, text=True, timeout=60,
                          stdin=subprocess.DEVNULL)
    return proc, log.read_text().splitlines()


def test_bootstrap_no_system_calls_no_apt_get(tmp_path: Path) -> None:
    proc, calls = _bootstrap(tmp_path, "--no-system")
    assert proc.returncode == 0, proc.stderr
    tools = {call.split()[0] for call in calls}
    assert not tools & {"apt-get", "dpkg-query", "sudo"}, calls
    assert any(c.startswith("python -m pip install") for c in calls), calls
    assert "--no-system: system packages skipped" in proc.stderr


def test_bootstrap_never_prompts_for_sudo_or_apt(tmp_path: Path) -> None:
    """Not root: apt-get runs through ``sudo -n`` (no password prompt), with -y and
    DEBIAN_FRONTEND=noninteractive reaching apt-get itself (sudo drops the variable
    otherwise)."""
    proc, calls = _bootstrap(tmp_path)
    assert proc.returncode == 0, proc.stderr
    sudo = [c for c in calls if c.startswith("sudo ")]
    apt = [c for c in calls if c.startswith("apt-get ")]
    assert sudo and all(c.startswith("sudo -n ") for c in sudo), calls
    assert len(apt) == 2 and all(c.endswith("|noninteractive") for c in apt), calls
    assert " -y " in apt[1], apt


def test_bootstrap_options(tmp_path: Path) -> None:
    shown, calls = _bootstrap(tmp_path / "a", "--help")
    assert shown.returncode == 0 and "--no-system" in shown.stdout and not calls
    wrong, calls = _bootstrap(tmp_path / "b", "--bogus")
    assert wrong.returncode == 2 and len(wrong.stderr.splitlines()) == 1, wrong.stderr
    assert "--no-system" in wrong.stderr and not calls


@pytest.mark.parametrize(("argv", "expected"), [
    (["cache", "purge"], "invalid choice 'purge'; choose info or clear"),
    (["cache", "infoo"], "invalid choice 'infoo' (did you mean 'info'?); choose info or clear"),
    (["shot", "--backend", "osmes", "-o", "x.png"],
     "invalid choice 'osmes' (did you mean 'osmesa'?); choose auto, egl, osmesa, native"),
])
def test_a_wrong_choice_is_said_plainly_with_the_close_ones(argv, expected):
    proc = run_cli(*argv)
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1, proc.stderr
    assert expected in proc.stderr and "(choose from" not in proc.stderr, proc.stderr


def test_an_unknown_extension_names_the_common_formats_only(tmp_path):
    proc = run_cli("shot", "-o", tmp_path / "x.mp4")
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1, proc.stderr
    assert ".png, .jpg" in proc.stderr and ".grib" not in proc.stderr, proc.stderr
    assert len(proc.stderr) < 250, proc.stderr

"""A recipe of docs/architecture.md whose registration step was forgotten leaves an
orphan: a technique folder, a shader folder, a command module or a hardware profile
that nothing names. Each is found here, by name, without GL."""

from __future__ import annotations

import ast
from pathlib import Path

from bumpdemo import cli
from bumpdemo.combiners import profiles
from bumpdemo.techniques import registry

ROOT = Path(__file__).resolve().parent.parent
#: shaders/ folders that are no technique's (docs/architecture.md's layout).
OTHER_SHADERS = {"common", "combiner_setup", "hud", "diffview", "report"}


def test_every_technique_folder_is_registered() -> None:
    modules = {info.implementation.partition(":")[0] for info in registry().values()}
    for path in sorted((ROOT / "bumpdemo/techniques").glob("*/technique.py")):
        module = f"bumpdemo.techniques.{path.parent.name}.technique"
        assert module in modules, (
            f"{path.relative_to(ROOT)} is no registered technique's implementation: add "
            f"register_technique(TechniqueInfo('{path.parent.name}', ...)) to "
            "bumpdemo/techniques/__init__.py")


def test_every_shader_folder_belongs_to_a_technique() -> None:
    for path in sorted(p for p in (ROOT / "shaders").iterdir() if p.is_dir()):
        assert path.name in registry() or path.name in OTHER_SHADERS, (
            f"shaders/{path.name}/ belongs to no registered technique: register "
            f"'{path.name}' in bumpdemo/techniques/__init__.py")


def test_every_command_module_is_in_the_table() -> None:
    listed = {spec.partition(":")[0] for spec in cli.SUBCOMMANDS.values()}
    for path in sorted((ROOT / "bumpdemo/cli").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        if any(isinstance(node, ast.FunctionDef) and node.name == "add_parser"
               for node in tree.body):
            module = f"bumpdemo.cli.{path.stem}"
            assert module in listed, (
                f"{path.relative_to(ROOT)} defines add_parser but bumpdemo.cli.SUBCOMMANDS "
                f"has no line for it: add '{path.stem}': '{module}:run'")


def test_every_hardware_profile_has_a_name() -> None:
    named = list(profiles.PROFILES_BY_NAME.values())
    for attr, value in vars(profiles).items():
        if isinstance(value, profiles.HardwareProfile):
            assert value in named, (
                f"combiners/profiles.py defines {attr} ({value.name}), but PROFILES_BY_NAME "
                "has no name for it: add one (it is then a --profile and profile= name)")
            assert value in profiles.PROFILES, f"combiners/profiles.py: add {attr} to PROFILES"


def test_every_technique_names_its_goldens() -> None:
    for name, info in registry().items():
        assert info.goldens, (
            f"{name} has no golden images: give its entry in bumpdemo/techniques/__init__.py "
            f"goldens={{'{name}': {{}}}}, then run pytest tests/test_goldens.py -k {name} "
            "--update-goldens and look at the pictures")
        for golden in info.goldens:
            assert (ROOT / "tests/golden" / f"{golden}.png").is_file(), (
                f"{name}'s golden {golden!r} has no tests/golden/{golden}.png: run pytest "
                f"tests/test_goldens.py -k {golden} --update-goldens and look at it")

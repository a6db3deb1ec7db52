"""``bumpdemo completion bash|zsh|fish``: a shell completion script, generated from the
argparse parser itself, so that it completes exactly the commands and options there are.

Written here rather than taken from ``shtab`` or ``argcomplete``: the parser is small
and regular (one level of subcommands, ``cache`` with its actions), so walking it takes
a page; ``argcomplete`` would run Python on every Tab press (slow on this start-up), and
``shtab`` is a dependency for what this page does. What each script completes:

* the subcommands (and ``--help``, ``--version``) after ``bumpdemo``;
* each subcommand's options, short and long;
* the values of options with choices (``--orbit``, ``--backend``, ``--print``), of
  ``--technique``/``-t`` (the technique names, and ``all`` where it is allowed) and of
  the image options (``--heightfield``, ``--texture``: the shipped assets, and files);
* files for paths (``--out``, ``--scene``, positional files).

zsh runs the bash script through its ``bashcompinit`` (the same completions, one
generator to keep right); fish gets its own ``complete`` lines, with descriptions.
"""

from __future__ import annotations

import argparse
import shlex
from collections.abc import Callable
from dataclasses import dataclass, field

from ..files.outputs import write_text
from ..maps.assets import asset_names
from ..techniques import technique_names
from .common import PROG, heightfield_argument, technique_name, technique_or_all

SHELLS = ("bash", "zsh", "fish")


@dataclass
class Option:
    """One option of a command: its spellings, whether it takes a value, the words that
    value can be (empty: none known), and whether the value is a file."""

    strings: list[str]
    takes_value: bool
    words: list[str] = field(default_factory=list)
    files: bool = False
    help: str = ""


@dataclass
class Command:
    """A subcommand: its options, the words its positionals can be, whether they are
    files."""

    name: str
    help: str
    options: list[Option] = field(default_factory=list)
    words: list[str] = field(default_factory=list)
    files: bool = False


def _value_words(action: argparse.Action) -> tuple[list[str], bool]:
    """(the words a value of ``action`` can be, whether it is a file)."""
    if action.choices is not None and not isinstance(action, argparse._SubParsersAction):
        return [str(c) for c in action.choices], False
    kind: Callable[..., object] | None = action.type  # type: ignore[assignment]
    if kind is technique_name:
        return list(technique_names()), False
    if kind is technique_or_all or action.dest == "technique":
        return [*technique_names(), "all"], False
    if kind is heightfield_argument:
        return list(asset_names()), True
    metavar = str(action.metavar or action.dest).upper()
    return [], any(w in metavar for w in ("PATH", "FILE", "DIR", "OUT", ".PNG", "HEIGHT",
                                          "EXPECTED", "ACTUAL"))


def commands(parser: argparse.ArgumentParser) -> list[Command]:
    """Every subcommand of ``parser`` with what completes after it."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    helps = {a.dest: a.help or "" for a in sub._choices_actions}
    found = []
    for name, p in sub.choices.items():
        command = Command(name, helps.get(name, ""))
        for action in p._actions:
            if action.option_strings:
                words, files = _value_words(action)
                command.options.append(Option(list(action.option_strings), action.nargs != 0,
                                              words, files, action.help or ""))
            elif isinstance(action, argparse._SubParsersAction):
                command.words += list(action.choices)
            else:
                words, files = _value_words(action)
                command.words += words
                command.files = command.files or files
        found.append(command)
    return found


def _words(items: list[str]) -> str:
    return shlex.quote(" ".join(items))


def bash_script(parser: argparse.ArgumentParser) -> str:
    """The bash completion function ``_bumpdemo`` and its ``complete`` line."""
    cmds = commands(parser)
    values, options, positionals = [], [], []
    for c in cmds:
        for o in c.options:
            if o.takes_value and o.words:
                pattern = "|".join(f'"{c.name} {s}"' for s in o.strings)
                values.append(f"        {pattern}) COMPREPLY=($(compgen -W {_words(o.words)}"
                              f' -- "$cur")); return ;;')
            elif o.takes_value:  # a value with no list: files (-o default), or nothing
                pattern = "|".join(f'"{c.name} {s}"' for s in o.strings)
                values.append(f"        {pattern}) COMPREPLY=(); return ;;")
        flat = [s for o in c.options for s in o.strings]
        options.append(f"        {c.name}) opts={_words(flat)} ;;")
        positionals.append(f"        {c.name}) words={_words(c.words)} ;;")
    top = _words([c.name for c in cmds] + ["--help", "--version"])
    nl = "\n"
    return f"""# bash completion for {PROG} (generated by `{PROG} completion bash`)
# use: source <({PROG} completion bash), or save it as
# ~/.local/share/bash-completion/completions/{PROG}
_{PROG}() {{
    local cur prev cmd i opts words
    cur="${{COMP_WORDS[COMP_CWORD]}}"
    prev="${{COMP_WORDS[COMP_CWORD-1]}}"
    cmd=""
    for ((i = 1; i < COMP_CWORD; i++)); do
        case "${{COMP_WORDS[i]}}" in
            -*) ;;
            *) cmd="${{COMP_WORDS[i]}}"; break ;;
        esac
    done
    if [[ -z "$cmd" ]]; then
        COMPREPLY=($(compgen -W {top} -- "$cur"))
        return
    fi
    case "$cmd $prev" in
{nl.join(values)}
    esac
    opts=""
    words=""
    case "$cmd" in
{nl.join(options)}
    esac
    case "$cmd" in
{nl.join(positionals)}
    esac
    if [[ "$cur" == -* ]]; then
        COMPREPLY=($(compgen -W "$opts" -- "$cur"))
    else
        COMPREPLY=($(compgen -W "$words" -- "$cur"))
    fi
}}
complete -o default -F _{PROG} {PROG}
"""


def zsh_script(parser: argparse.ArgumentParser) -> str:
    """zsh: the bash script, run by zsh's ``bashcompinit``."""
    return (f"#compdef {PROG}\n# zsh completion for {PROG} (generated by `{PROG} completion "
            f"zsh`)\n# use: source <({PROG} completion zsh) in ~/.zshrc, after compinit\n"
            "autoload -U +X bashcompinit && bashcompinit\n" + bash_script(parser))


def _fish_quote(text: str) -> str:
    return "'" + text.replace("\\", "\\\\").replace("'", "\\'") + "'"


def fish_script(parser: argparse.ArgumentParser) -> str:
    """fish: one ``complete`` line per command and option, with descriptions."""
    cmds = commands(parser)
    lines = [f"# fish completion for {PROG} (generated by `{PROG} completion fish`)",
             f"# use: {PROG} completion fish > ~/.config/fish/completions/{PROG}.fish",
             f"complete -c {PROG} -f"]
    for c in cmds:
        lines.append(f"complete -c {PROG} -n __fish_use_subcommand -a {c.name} "
                     f"-d {_fish_quote(c.help)}")
    for c in cmds:
        when = f"-n {_fish_quote(f'__fish_seen_subcommand_from {c.name}')}"
        for o in c.options:
            spell = " ".join(f"-l {s[2:]}" if s.startswith("--") else f"-s {s[1:]}"
                             for s in o.strings)
            value = ""
            if o.takes_value:
                value = " -r" + (f" -a {_fish_quote(' '.join(o.words))}" if o.words else "") \
                    + (" -F" if o.files else "")
            lines.append(f"complete -c {PROG} {when} {spell}{value} "
                         f"-d {_fish_quote(o.help.split(';')[0][:60])}")
        if c.words:
            lines.append(f"complete -c {PROG} {when} -a {_fish_quote(' '.join(c.words))}")
        if c.files:
            lines.append(f"complete -c {PROG} {when} -F")
    return "\n".join(lines) + "\n"


SCRIPTS = {"bash": bash_script, "zsh": zsh_script, "fish": fish_script}


def run(args: argparse.Namespace) -> int:
    """Print the script for ``args.shell``, made from the whole parser."""
    write_text(SCRIPTS[args.shell](args.build_parser()), end="")
    return 0


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    """Register ``completion``."""
    p = subparsers.add_parser(
        "completion", help="print a shell completion script (bash, zsh, fish)",
        description="Print a completion script for SHELL, generated from bumpdemo's own "
                    "options. bash: source <(bumpdemo completion bash); zsh: the same in "
                    "~/.zshrc after compinit; fish: bumpdemo completion fish > "
                    "~/.config/fish/completions/bumpdemo.fish")
    p.add_argument("shell", choices=SHELLS, metavar="SHELL", help="bash, zsh or fish")

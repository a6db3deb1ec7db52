#!/usr/bin/env bash
# Set up bumpdemo on a fresh Debian/Ubuntu machine: the system libraries for headless
# GL (EGL, OSMesa) and the real-window tests (Xvfb, xdotool), Python's venv module
# (python3-venv) where it is missing, then a virtual environment in .venv with the
# project and its test extra. Safe to run again; says what it does on stderr. It never
# prompts (CI runs it without a terminal): apt-get -y, and sudo -n where not root.
# --no-system skips the system packages (no dpkg-query, apt-get or sudo).
# Elsewhere (another Linux, macOS, Windows): python3 -m venv .venv && .venv/bin/pip
# install -e '.[test]' — bumpdemo then renders through the native or glfw context.
set -euo pipefail
cd "$(dirname "$0")/.."
say() { echo "bootstrap: $*" >&2; }

system=1
for arg in "$@"; do
    case $arg in
        --no-system) system=0 ;;
        -h|--help) echo "usage: tools/bootstrap.sh [--no-system]  (--no-system: no apt-get," \
                        "only the virtual environment .venv)"; exit 0 ;;
        *) say "error: unknown option '$arg'; the only option is --no-system"; exit 2 ;;
    esac
done

python=${PYTHON:-python3}
packages=(libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0 libosmesa6 xvfb xdotool
          gcc libc6-dev libgl-dev)  # the last three: tests compile the printed C
if [ ! -x .venv/bin/python ] && ! "$python" -c "import ensurepip, venv" 2>/dev/null; then
    # Debian splits venv's pip bootstrap into python3-venv (or python3.X-venv).
    version=$("$python" -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
    packages+=("python${version}-venv")
fi
if ((!system)); then
    say "--no-system: system packages skipped (${packages[*]})"
elif command -v dpkg-query >/dev/null; then
    missing=()
    for p in "${packages[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
            || missing+=("$p")
    done
    if ((${#missing[@]})); then
        sudo=(); [ "$(id -u)" -eq 0 ] || sudo=(sudo -n)  # -n: fail, never ask a password
        say "installing system packages: ${missing[*]} (apt-get${sudo:+, with sudo -n})"
        apt=("${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get)
        if ! "${apt[@]}" update -qq \
                || ! "${apt[@]}" install -y -qq --no-install-recommends "${missing[@]}" \
                    </dev/null >/dev/null; then
            say "error: apt-get failed${sudo:+ (sudo -n: root rights without a password" \
                "are needed)}; install ${missing[*]} yourself, then run" \
                "tools/bootstrap.sh --no-system"
            exit 2
        fi
    else
        say "system packages present: ${packages[*]}"
    fi
else
    say "no dpkg here: install Mesa's EGL or OSMesa (or run an X server) and Xvfb yourself"
fi

if [ -x .venv/bin/python ]; then
    say "using the existing virtual environment .venv"
else
    say "creating the virtual environment .venv with $("$python" --version 2>&1)"
    "$python" -m venv .venv
fi
say "installing bumpdemo (editable) with its test extra into .venv"
.venv/bin/python -m pip install -q --disable-pip-version-check -e '.[test]'
say "done: .venv/bin/bumpdemo --help, .venv/bin/python -m pytest -q"

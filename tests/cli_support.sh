# tests/cli_support.sh: what the CLI test scripts share. Source it: . "$(dirname "$0")/cli_support.sh"

# fresh_workdir DIR: DIR emptied and made anew; $work is its absolute path.
fresh_workdir() {
    rm -rf "$1"
    mkdir -p "$1"
    work=$(cd "$1" && pwd)
}

# fail MESSAGE: the test fails with MESSAGE, after the script's own on_fail (its logs, say), when
# it defines one.
fail() {
    echo "FAIL: $*" >&2
    if declare -F on_fail >/dev/null; then on_fail >&2; fi
    exit 1
}

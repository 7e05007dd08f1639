"""Runs the code blocks of README.md, examples/README.md and docs/*.md as written, so text and
test cannot drift.

    python3 TestReadmeExamples.py --source-dir DIR --plugin MaterialDeformation.so --pvpython PVPYTHON

Python blocks run in pvpython, each in a new empty directory, with only the plugin path
substituted (the README's build-tree path, or /path/to/MaterialDeformation.so). Shell blocks
run with bash in the source directory (their paths are relative to the clone's root), with the
same substitution; a block that installs or builds (apt, cmake, .ci/) is listed and skipped. A block fails on a non-zero exit, a Python traceback or a VTK error line; every block
ends by checking a visible property of its result (an assert or an exit code).
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile

PLUGIN_PATHS = ("build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MaterialDeformation/MaterialDeformation.so",
                "/path/to/MaterialDeformation.so")
ERROR = re.compile(r"Traceback|ERR\||^ERROR:|\bError:|Segmentation fault", re.MULTILINE)
SKIP = re.compile(r"(^|\s)\./\.ci/|apt(-get)? install|cmake ")


def blocks(path):
    """(language, first line number, text) of every fenced block."""
    found, language, start, lines = [], None, 0, []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            fence = re.match(r"^```(\S*)\s*$", line)
            if fence and language is None:
                language, start, lines = fence.group(1) or "text", number + 1, []
            elif fence:
                found.append((language, start, "".join(lines)))
                language = None
            elif language is not None:
                lines.append(line)
    return found


def substitute(text, plugin):
    for p in PLUGIN_PATHS:
        text = text.replace(p, plugin)
    return text


def run(command, cwd, timeout):
    try:
        done = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return False, f"timed out after {timeout} s"
    output = done.stdout + done.stderr
    if done.returncode != 0:
        return False, f"exit code {done.returncode}\n{output[-3000:]}"
    if ERROR.search(output):
        return False, f"an error line in the output\n{output[-3000:]}"
    return True, output


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--pvpython", required=True)
    parser.add_argument("--timeout", type=float, default=600)
    args = parser.parse_args()
    plugin = os.path.abspath(args.plugin)
    documents = [os.path.join(args.source_dir, "README.md"), os.path.join(args.source_dir, "examples", "README.md")] + \
        sorted(glob.glob(os.path.join(args.source_dir, "docs", "*.md")))
    failures, ran = [], 0
    for document in documents:
        for language, line, text in blocks(document):
            where = f"{os.path.relpath(document, args.source_dir)}:{line}"
            if language == "python":
                with tempfile.TemporaryDirectory() as empty:
                    script = os.path.join(empty, "example.py")
                    with open(script, "w") as f:
                        f.write(substitute(text, plugin))
                    ok, output = run([args.pvpython, "--force-offscreen-rendering", script], empty, args.timeout)
            elif language in ("sh", "bash"):
                if SKIP.search(text):
                    print(f"skip {where}: installs or builds (the quick start runs it)")
                    continue
                ok, output = run(["bash", "-euo", "pipefail", "-c", substitute(text, plugin)], args.source_dir,
                                 args.timeout)
            else:
                continue
            ran += 1
            print(("ok   " if ok else "FAIL ") + f"{where} ({language})")
            if not ok:
                failures.append(where)
                print("     " + output.replace("\n", "\n     "))
    print(f"{ran} blocks run, {len(failures)} failed")
    if ran == 0 or failures:
        sys.exit(1)


main()

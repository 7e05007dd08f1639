"""Runs every figure example and reports which passed. Usage (python3 or pvpython):

    python3 examples/run_all.py \
        --plugin build/lib/x86_64-linux-gnu/paraview-5.11/plugins/MaterialDeformation/MaterialDeformation.so

Prints each example's measured numbers; exits non-zero if any example fails.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = ["fig01_tentacle", "fig02_pipeline", "fig04_bar", "fig10_anisotropic", "fig14_head", "fig15_limb",
            "fig16_cloth_letters", "real_meshes"]

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--plugin", help="MaterialDeformation.so (default: loaded through PV_PLUGIN_PATH)")
parser.add_argument("--output", default=os.path.join(HERE, "output"), help="directory for .vtp and .png")
parser.add_argument("--pvpython", default=shutil.which("pvpython") or "pvpython")
args = parser.parse_args()

failed = []
for name in EXAMPLES:
    command = [args.pvpython, "--force-offscreen-rendering", os.path.join(HERE, name + ".py"), "--output", args.output]
    if args.plugin:
        command += ["--plugin", os.path.abspath(args.plugin)]
    start = time.time()
    run = subprocess.run(command, capture_output=True, text=True)
    ok = run.returncode == 0 and "Traceback" not in run.stderr
    print(f"{'ok  ' if ok else 'FAIL'} {name} ({time.time() - start:.1f} s)")
    # The measured numbers (the lines that are not check results) of every example.
    for line in run.stdout.splitlines():
        if not line.startswith(("ok ", "wrote ", "all checks")):
            print("     " + line)
    if not ok:
        failed.append(name)
        print(run.stderr[-2000:])
print(f"{len(EXAMPLES) - len(failed)} of {len(EXAMPLES)} examples passed")
sys.exit(1 if failed else 0)

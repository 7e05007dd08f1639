"""Client/server GUI run (MaterialDeform.GUI.DragClientServer): starts a `pvserver` that loads
the plugin (PV_PLUGIN_PATH), then the `paraview` GUI connected to it (--url) running the given
GUI script, and passes the GUI's output through (ctest matches GUI-DRAG-OK). The behaviour then
reads AnchorCentroids from the server and pushes TargetPosition to it.
Usage: pvpython RunGUIClientServer.py <pvserver> <paraview> <plugin dir> <script.py>"""
import os
import socket
import subprocess
import sys
import time

pvserver, paraview, plugin_dir, script = sys.argv[1:5]
s = socket.socket()
s.bind(("127.0.0.1", 0))  # not "localhost": a minimal system may have no /etc/hosts
port = s.getsockname()[1]
s.close()
env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_", "PMI_"))}
env["PV_PLUGIN_PATH"] = plugin_dir
server = subprocess.Popen([pvserver, f"--server-port={port}", "--force-offscreen-rendering"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
try:
    line, start = "", time.time()
    while "Accepting connection" not in line:
        line = server.stdout.readline()
        if not line and server.poll() is not None or time.time() - start > 120:
            raise RuntimeError("pvserver did not start")
    client_env = dict(env)
    del client_env["PV_PLUGIN_PATH"]  # the client loads it by name below, like a user would
    gui = subprocess.run([paraview, "--dr", f"--url=cs://127.0.0.1:{port}", f"--plugin-search-paths={plugin_dir}",
                          "--plugins=MaterialDeformation", f"--script={script}", "--exit"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=client_env, timeout=240)
    print(gui.stdout)
    print("paraview exit code", gui.returncode)
finally:
    server.kill()
    server.wait()

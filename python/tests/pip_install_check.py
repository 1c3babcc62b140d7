"""`pip install .` into a fresh virtual environment, then the README's
Python example run by that environment's interpreter (python/CMakeLists.txt
runs it as a ctest labelled slow): argv[1] the source tree, argv[2] where
the environment goes."""
import os
import shutil
import subprocess
import sys

source, venv = sys.argv[1], sys.argv[2]
shutil.rmtree(venv, ignore_errors=True)
subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv], check=True)
python = os.path.join(venv, "bin", "python3")
subprocess.run([python, "-m", "pip", "install", "-q", "--no-build-isolation", source], check=True)

readme = open(os.path.join(source, "README.md"), encoding="utf-8").read()
section = readme[readme.index("\n## Python\n"):]
code = section[section.index("```python\n") + len("```python\n"):section.index("\n```\n")]
env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # the installed package, not the build tree's
where = subprocess.run([python, "-c", "import abcd; print(abcd.__file__)"], env=env, cwd=source, check=True,
                       capture_output=True, text=True).stdout
assert where.startswith(os.path.abspath(venv)), where
out = subprocess.run([python, "-c", code], env=env, cwd=source, check=True, capture_output=True, text=True).stdout
print(out, end="")
assert out.startswith("987 pairs; the first [   1 3546] meets along [["), out

"""The build step pyproject.toml leaves to code: the extension abcd._abcd
is CMake's target abcd_python (python/CMakeLists.txt), with its generated
stub, and the version is the one in CMakeLists.txt's project()."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
# Not setuptools' default build/: that is the CMake build tree of the README.
BUILD = ROOT / "build-pip"


def project_version():
    found = re.search(r"^project\(abcd VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text(), re.M)
    if not found:
        raise RuntimeError("no `project(abcd VERSION ...)` in CMakeLists.txt")
    return found.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        tree = BUILD / "cmake"
        # Only the library and the module; the interpreter pip runs is the
        # one the module is built for (a virtual environment's included).
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(tree), "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython3_EXECUTABLE={sys.executable}", "-DABCD_BUILD_PYTHON=ON", "-DABCD_BUILD_APPS=OFF",
                        "-DABCD_BUILD_BENCH=OFF", "-DABCD_BUILD_TESTS=OFF", "-DABCD_INSTALL=OFF"], check=True)
        subprocess.run(["cmake", "--build", str(tree), "--target", "abcd_python", "-j", str(os.cpu_count() or 1)],
                       check=True)
        built = tree / "python" / "abcd"
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built / target.name, target)
        if (built / "_abcd.pyi").exists():  # stubgen ran (mypy is there)
            shutil.copy2(built / "_abcd.pyi", target.parent / "_abcd.pyi")


BUILD.mkdir(exist_ok=True)
setup(version=project_version(),
      ext_modules=[Extension("abcd._abcd", sources=[])],
      cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": str(BUILD)}, "egg_info": {"egg_base": str(BUILD)}})

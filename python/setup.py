"""Builds warpkit's compiled module by driving CMake on the repository (python/ is inside it):
configure a private build tree with the tests and benchmarks off, build the `_warpkit` target,
put the module into the package. Everything comes from Debian's packages; nothing is downloaded.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
REPO = HERE.parent


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        build = Path(self.build_temp).resolve() / "cmake"
        build.mkdir(parents=True, exist_ok=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run([
            "cmake", "-S", str(REPO), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DWARPKIT_TESTS=OFF", "-DWARPKIT_BENCH=OFF", "-DWARPKIT_PYTHON=ON",
            # The interpreter running this build: the module loads only into it.
            f"-DPython3_EXECUTABLE={sys.executable}",
        ], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "_warpkit", "-j", jobs],
                       check=True)
        built = next((build / "python" / "warpkit").glob("_warpkit*.so"))
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


setup(ext_modules=[CMakeExtension("warpkit._warpkit")], cmdclass={"build_ext": CMakeBuild})

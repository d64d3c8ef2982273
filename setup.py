"""Builds the `stinr` extension with CMake (the library, the Vulkan plugin, the shaders) and puts
the module and its libraries (stinr.libs/, found by relative RUNPATH) into the wheel.

STINR_BUILD_DIR: an existing CMake build folder, built, to install from (default: build/pip/cmake,
configured and built here).
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("STINR_BUILD_DIR")
        build = given or os.path.join(ROOT, "build", "pip", "cmake")
        staging = os.path.join(self.build_temp, "stinr-install")
        shutil.rmtree(staging, ignore_errors=True)
        if not given:  # a folder given is installed from as it was built (scripts/setup.sh's)
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DPython3_EXECUTABLE=" + sys.executable])
            subprocess.check_call(["cmake", "--build", build, "-j", str(os.cpu_count() or 1), "--target", "stinr_python"])
        subprocess.check_call(["cmake", "--install", build, "--prefix", staging, "--component", "python"])
        target = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(staging):
            src, dst = os.path.join(staging, name), os.path.join(target, name)
            if os.path.isdir(src):
                shutil.rmtree(dst, ignore_errors=True)
                shutil.copytree(src, dst)
            else:
                shutil.copy2(src, dst)


os.makedirs(os.path.join(ROOT, "build", "pip"), exist_ok=True)  # setuptools' work and egg-info, out of the tree
setup(ext_modules=[Extension("stinr", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": os.path.join("build", "pip")}, "egg_info": {"egg_base": os.path.join("build", "pip")}})
